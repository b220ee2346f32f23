//! Validation errors of the BADF model: every error names the field (a path such as
//! `layers[2].profile.cut_off`), what was found and what is allowed.

use core::fmt;

/// What is wrong with one field of a BADF.
#[derive(Clone, Debug, PartialEq)]
pub enum ErrorKind {
    /// A number is NaN or infinite.
    NotFinite {
        /// The value found.
        value: f64,
    },
    /// A number lies outside its valid range.
    OutOfRange {
        /// The value found.
        value: f64,
        /// The valid range, in words (e.g. `"offset ≤ fall_off ≤ cut_off ≤ π rad"`).
        allowed: String,
    },
    /// A direction has (near) zero length and so points nowhere.
    ZeroVector {
        /// The vector found.
        value: [f64; 3],
    },
    /// More layers than the GPU layout holds.
    TooManyLayers {
        /// The number of layers found.
        count: usize,
        /// [`crate::model::MAX_LAYERS`].
        max: usize,
    },
}

/// A validation error of the BADF model: the field path and what is wrong with it.
///
/// `Display` reads like `layers[2].profile.cut_off: 3.5 is out of range (allowed: …)`.
#[derive(Clone, Debug, PartialEq)]
pub struct BadfError {
    /// Path of the offending field, e.g. `layers[2].profile.cut_off` (empty for the whole BADF).
    pub path: String,
    /// What is wrong.
    pub kind: ErrorKind,
}

impl BadfError {
    /// An error at `path`.
    pub fn new(path: impl Into<String>, kind: ErrorKind) -> Self {
        Self {
            path: path.into(),
            kind,
        }
    }

    /// The same error with `prefix` put in front of its path (`layers[2]` + `profile.cut_off`).
    pub fn within(mut self, prefix: &str) -> Self {
        self.path = if self.path.is_empty() {
            prefix.to_string()
        } else if self.path.starts_with('[') {
            format!("{prefix}{}", self.path)
        } else {
            format!("{prefix}.{}", self.path)
        };
        self
    }
}

impl fmt::Display for BadfError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let path = if self.path.is_empty() {
            "badf"
        } else {
            &self.path
        };
        match &self.kind {
            ErrorKind::NotFinite { value } => {
                write!(f, "{path}: {value} is not a finite number")
            }
            ErrorKind::OutOfRange { value, allowed } => {
                write!(f, "{path}: {value} is out of range (allowed: {allowed})")
            }
            ErrorKind::ZeroVector { value } => write!(
                f,
                "{path}: ({}, {}, {}) has zero length; a direction must be a non-zero vector",
                value[0], value[1], value[2]
            ),
            ErrorKind::TooManyLayers { count, max } => {
                write!(f, "{path}: {count} layers, at most {max} are supported")
            }
        }
    }
}

impl std::error::Error for BadfError {}

/// Checks that `value` is finite and within `[lo, hi]`; `allowed` describes the range.
pub(crate) fn check_range(
    path: &str,
    value: f64,
    lo: f64,
    hi: f64,
    allowed: impl FnOnce() -> String,
) -> Result<(), BadfError> {
    if !value.is_finite() {
        return Err(BadfError::new(path, ErrorKind::NotFinite { value }));
    }
    if value < lo || value > hi {
        return Err(BadfError::new(
            path,
            ErrorKind::OutOfRange {
                value,
                allowed: allowed(),
            },
        ));
    }
    Ok(())
}
