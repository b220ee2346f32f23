//! Preset errors: file, line:column, field path, what was found and what is allowed.

use core::fmt;

/// An error in a preset file.
#[derive(Clone, Debug, PartialEq)]
pub struct PresetError {
    /// The file (as given to the loader).
    pub file: String,
    /// 1-based line and column, when the text has them.
    pub line: usize,
    /// Column.
    pub col: usize,
    /// Field path, e.g. `layers[2].cut_off` (empty for the whole document).
    pub path: String,
    /// What was found and what is allowed.
    pub message: String,
}

impl fmt::Display for PresetError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let path = if self.path.is_empty() {
            "(document)"
        } else {
            &self.path
        };
        write!(
            f,
            "{}:{}:{}: {}: {}",
            self.file, self.line, self.col, path, self.message
        )
    }
}

impl std::error::Error for PresetError {}
