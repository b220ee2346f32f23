//! Validation errors of the BADF model, as typed values: every error names the field (a path
//! such as `layers[2].profile.cut_off`), what was found and what is allowed, with the range
//! and its unit kept as data so that the preset format can say the same thing in degrees.

use core::f64::consts::PI;
use core::fmt;

/// The unit a value and its allowed range are expressed in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    /// A plain number (colour channels, scales).
    Number,
    /// A whole number (counts, levels), shown as `min ..= max`.
    Count,
    /// Radians: the model's angles.
    Radian,
    /// Degrees: the preset file's angles.
    Degree,
    /// Whole pixels, shown as `min ..= max pixels`.
    Pixel,
    /// Units of 1/κ (the shape slope).
    InverseCurvature,
    /// Lux (an illuminance).
    Lux,
}

impl Unit {
    /// `value` written in this unit: `100°`, `π rad` is written by [`Range`], illuminances of
    /// 10⁶ lux and more in exponent form (`1e12`), plain numbers as Rust prints them.
    pub fn show(self, value: f64) -> String {
        match self {
            Unit::Degree => format!("{}°", round(value)),
            // Illuminances span many decades: 1e12 rather than 1000000000000.
            Unit::Lux if value.abs() >= 1e6 => format!("{value:e}"),
            _ => format!("{value}"),
        }
    }
}

/// Rounds away the last bits of a degree ↔ radian round trip (`100.00000000000001` → `100`).
fn round(x: f64) -> f64 {
    if x.is_finite() && x.abs() < 1e9 {
        (x * 1e9).round() / 1e9
    } else {
        x
    }
}

/// What a value must lie in: `[min, max]` (or `(min, max]`), where `min` may be another field's
/// current value (the fall-off is the lower bound of the cut-off).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Smallest allowed value.
    pub min: f64,
    /// Largest allowed value.
    pub max: f64,
    /// The field whose value `min` is (`Some("fall_off")` for the cut-off), if any.
    pub min_field: Option<&'static str>,
    /// Whether `min` itself is excluded.
    pub min_open: bool,
    /// The unit of the bounds (and of the value checked against them).
    pub unit: Unit,
}

impl Range {
    /// `[min, max]` in `unit`.
    pub const fn new(min: f64, max: f64, unit: Unit) -> Self {
        Self {
            min,
            max,
            min_field: None,
            min_open: false,
            unit,
        }
    }

    /// `(min, max]` in `unit`.
    pub const fn open_min(min: f64, max: f64, unit: Unit) -> Self {
        Self {
            min_open: true,
            ..Self::new(min, max, unit)
        }
    }

    /// `[value of field, max]` in `unit`.
    pub const fn after(field: &'static str, min: f64, max: f64, unit: Unit) -> Self {
        Self {
            min_field: Some(field),
            ..Self::new(min, max, unit)
        }
    }

    /// Whether `value` lies in the range (false for NaN).
    pub fn contains(&self, value: f64) -> bool {
        let above = if self.min_open {
            value > self.min
        } else {
            value >= self.min
        };
        above && value <= self.max
    }

    /// The same range with radian bounds turned into degrees (other units unchanged).
    pub fn in_degrees(self) -> Self {
        if self.unit != Unit::Radian {
            return self;
        }
        Self {
            min: self.min.to_degrees(),
            max: self.max.to_degrees(),
            unit: Unit::Degree,
            ..self
        }
    }

    fn bound(&self, x: f64) -> String {
        match self.unit {
            Unit::Radian if x == PI => "π".into(),
            Unit::Radian if x == -PI => "−π".into(),
            Unit::Radian if x == PI / 2.0 => "π/2".into(),
            Unit::Degree if round(x) < 0.0 => format!("−{}°", -round(x)),
            u => u.show(x),
        }
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (lo, hi) = (self.bound(self.min), self.bound(self.max));
        match (self.unit, self.min_field) {
            (Unit::Count, _) => write!(f, "{lo} ..= {hi}"),
            (Unit::Pixel, _) => write!(f, "{lo} ..= {hi} pixels"),
            (Unit::Radian | Unit::Degree, _) | (_, Some(_)) => {
                let lo = match self.min_field {
                    Some(field) => format!("{field} ({lo})"),
                    None => lo,
                };
                let op = if self.min_open { "<" } else { "≤" };
                let rad = if self.unit == Unit::Radian {
                    " rad"
                } else {
                    ""
                };
                write!(f, "{lo} {op} value ≤ {hi}{rad}")
            }
            (unit, None) => {
                let open = if self.min_open { "(" } else { "[" };
                let suffix = match unit {
                    Unit::InverseCurvature => " (units of 1/κ)",
                    Unit::Lux => " lux",
                    _ => "",
                };
                write!(f, "{open}{lo}, {hi}]{suffix}")
            }
        }
    }
}

/// What is wrong with one field of a BADF, its keys or a camera's settings.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ErrorKind {
    /// A number is NaN or infinite.
    #[error("{value} is not a finite number")]
    NotFinite {
        /// The value found.
        value: f64,
    },
    /// A number lies outside its valid range.
    #[error("{} is out of range (allowed: {range})", range.unit.show(*value))]
    OutOfRange {
        /// The value found, in the range's unit.
        value: f64,
        /// What is allowed.
        range: Range,
    },
    /// A direction has (near) zero length and so points nowhere.
    #[error(
        "({}, {}, {}) has zero length; a direction must be a non-zero vector",
        value[0],
        value[1],
        value[2]
    )]
    ZeroVector {
        /// The vector found.
        value: [f64; 3],
    },
    /// A list is longer than the GPU layout holds.
    #[error("{count} {what}, at most {max} are supported")]
    TooMany {
        /// What is counted (`"layers"`, `"key directions"`, `"entries (one per layer)"`).
        what: &'static str,
        /// How many were found.
        count: usize,
        /// The most allowed.
        max: usize,
    },
    /// A key set without keys where one is needed (solving weights).
    #[error("at least one key direction is needed")]
    NoKeys,
    /// A scalar key axis without keys.
    #[error("a key axis needs at least one key")]
    NoAxisKeys,
    /// Two kinds of keys that cannot be combined.
    #[error("{0}")]
    Unsupported(&'static str),
    /// Two key directions coincide or are closer than the key sphere resolves.
    #[error(
        "keys[{a}] and keys[{b}] are {angle_deg:.3}° apart, closer than the sphere's resolution \
         ({resolution_deg:.3}° at level {level}); move them apart or raise the level"
    )]
    KeysTooClose {
        /// The first key.
        a: usize,
        /// The second key (the error's path names its direction).
        b: usize,
        /// The angle between them, degrees.
        angle_deg: f64,
        /// The sphere's resolution at `level`, degrees.
        resolution_deg: f64,
        /// The key sphere's level.
        level: u32,
    },
}

impl ErrorKind {
    /// The same error with radian values and ranges in degrees (the preset file's unit).
    pub fn in_degrees(self) -> Self {
        match self {
            ErrorKind::OutOfRange { value, range } if range.unit == Unit::Radian => {
                ErrorKind::OutOfRange {
                    value: value.to_degrees(),
                    range: range.in_degrees(),
                }
            }
            other => other,
        }
    }
}

/// A validation error of the BADF model: the field path and what is wrong with it.
///
/// `Display` reads like `layers[2].profile.cut_off: 3.5 is out of range (allowed: fall_off
/// (1.2) ≤ value ≤ π rad)`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}: {kind}", if path.is_empty() { "badf" } else { path })]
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

/// Checks that `value` is finite and within `range`; the error's path is `path`.
pub fn check(path: &str, value: f64, range: Range) -> Result<(), BadfError> {
    if !value.is_finite() {
        return Err(BadfError::new(path, ErrorKind::NotFinite { value }));
    }
    if !range.contains(value) {
        return Err(BadfError::new(path, ErrorKind::OutOfRange { value, range }));
    }
    Ok(())
}

/// Checks that `value` is finite (any size).
pub(crate) fn check_finite(path: &str, value: f64) -> Result<(), BadfError> {
    check(path, value, Range::new(f64::MIN, f64::MAX, Unit::Number))
}
