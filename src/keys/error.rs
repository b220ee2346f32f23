//! Errors of key directions.

/// Why a key set cannot be used.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum KeyError {
    /// No keys.
    #[error("keys: at least one key direction is needed")]
    Empty,
    /// More keys than the documented maximum.
    #[error("keys: {count} key directions, at most {max} are supported")]
    TooMany {
        /// Keys found.
        count: usize,
        /// [`super::MAX_KEYS`].
        max: usize,
    },
    /// A direction is zero or not finite.
    #[error(
        "keys[{index}].direction: ({x}, {y}, {z}) is not a usable direction (it must be finite and non-zero)"
    )]
    BadDirection {
        /// Key index.
        index: usize,
        /// Components found.
        x: f64,
        /// y.
        y: f64,
        /// z.
        z: f64,
    },
    /// Two keys coincide or are closer than the sphere's resolution.
    #[error(
        "keys[{a}] and keys[{b}] are {angle_deg:.3}° apart, closer than the sphere's resolution \
         ({resolution_deg:.3}° at level {level}); move them apart or raise the level"
    )]
    TooClose {
        /// First key.
        a: usize,
        /// Second key.
        b: usize,
        /// Angle between them (degrees).
        angle_deg: f64,
        /// The resolution (degrees).
        resolution_deg: f64,
        /// The sphere level.
        level: u32,
    },
    /// The sphere level is out of range.
    #[error("level: {level} is out of range (allowed: 0..={max})")]
    Level {
        /// Level found.
        level: u32,
        /// [`super::sphere::MAX_LEVEL`].
        max: u32,
    },
    /// The sparse solver failed.
    #[error("biharmonic solve: {0}")]
    Solver(String),
}
