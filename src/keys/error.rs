//! Errors of key directions.

use crate::model::BadfError;

/// Why a key set's weights cannot be solved.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum KeyError {
    /// The key set is invalid (count, level, a zero direction, keys too close together); see
    /// [`crate::model::key_directions`].
    #[error(transparent)]
    Invalid(#[from] BadfError),
    /// The sparse solver failed.
    #[error("biharmonic solve: {0}")]
    Solver(String),
}
