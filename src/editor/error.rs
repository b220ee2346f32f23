//! Why an editor action was refused.

use crate::preset::{FieldError, PresetError};

/// Why an edit was refused; the document is unchanged.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EditError {
    /// The edit would make the preset invalid: the field path in file terms (`layers[1].cut_off`)
    /// and what is allowed.
    #[error(transparent)]
    Invalid(FieldError),
    /// A layer or key index past the end.
    #[error("there is no {what} {index} (the document has {count})")]
    NoSuch {
        /// `"layer"` or `"key"`.
        what: &'static str,
        /// The index asked for.
        index: usize,
        /// How many there are.
        count: usize,
    },
    /// The preset already has the most layers or keys the format allows.
    #[error("at most {max} {what} are allowed")]
    Full {
        /// `"layers"` or `"keys"`.
        what: &'static str,
        /// The limit.
        max: usize,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The system's message.
        message: String,
    },
    /// The file is not a valid preset (file, line:column, field and message).
    #[error("{0}")]
    Preset(PresetError),
    /// Save was asked for with no file name and the document never had one.
    #[error("the document has no file yet: save it under a name")]
    NoPath,
}
