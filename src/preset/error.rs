//! Preset errors as typed values: file, line:column, field path, and what is wrong in the
//! file's own units (degrees for angles).

use crate::model::ErrorKind;

/// What is wrong with a preset (without its position).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PresetProblem {
    /// The text is not RON of the preset's shape (a missing bracket, an unknown field, a
    /// string where a number belongs, …).
    #[error("{0}")]
    Syntax(Box<ron::error::Error>),
    /// A value is invalid: out of its range, not finite, a zero direction, too many layers or
    /// keys, keys too close together. Angles are in degrees, as in the file.
    #[error(transparent)]
    Invalid(ErrorKind),
    /// The file's format version is not the one this build reads.
    #[error("{found} is not a supported format version (this build reads version {supported})")]
    Version {
        /// The version in the file.
        found: u32,
        /// [`super::FORMAT_VERSION`].
        supported: u32,
    },
    /// The file could not be read, or is not UTF-8.
    #[error("{0}")]
    Io(String),
}

/// A problem at one field of a preset, before it is given a position in a text.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{path}: {problem}")]
pub struct FieldError {
    /// Field path in the file, e.g. `layers[2].cut_off`.
    pub path: String,
    /// What is wrong.
    pub problem: PresetProblem,
}

/// An error in a preset file: `FILE:LINE:COL: PATH: MESSAGE`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}:{line}:{col}: {}: {problem}", if path.is_empty() { "(document)" } else { path })]
pub struct PresetError {
    /// The file (as given to the loader).
    pub file: String,
    /// 1-based line of the offending text.
    pub line: usize,
    /// 1-based column (characters) of the offending text.
    pub col: usize,
    /// Field path, e.g. `layers[2].cut_off` (empty for the whole document).
    pub path: String,
    /// What is wrong.
    pub problem: PresetProblem,
}

impl PresetError {
    /// What is wrong, in words (the part after the path).
    pub fn message(&self) -> String {
        self.problem.to_string()
    }
}
