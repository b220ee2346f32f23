//! The profile α(u) of one layer (Section 3.2, Eq. 5, Appendix A, Eqs. 10–11).
//!
//! # Reading of the offset
//! Offset τ, fall-off f and cut-off c are *positions on the u axis* (angles in radians,
//! `0 ≤ τ ≤ f ≤ c ≤ π`): where the isocurve widgets of Figure 3 sit on the surface. The bias β
//! and exponent γ of Eq. 10/11 take the *widths* measured from the offset:
//! `β = β(c − τ)`, `γ = γ(f − τ, c − τ)`, and
//!
//! ```text
//! α(u) = η(ζ(u − τ)),   η(x) = (|β + (1 − β) cos x|₊)^γ,   ζ clamps to [0, π].
//! ```
//!
//! With this reading the paper's special cases all hold: Lambert (τ = 0, f = c = π/2),
//! half-Lambert (τ = 0, f = π/2, c = π), Phong specular (τ = 0, c = π/2, γ = 1/sin² f),
//! cartoon (τ = f = c: a hard step at τ) and ambient fill (τ = π: α ≡ 1).
//!
//! # Numerics
//! * `β + (1 − β) cos x = (cos x − cos C)/(1 − cos C) = sin((C + x)/2) sin((C − x)/2) / sin²(C/2)`
//!   (C = c − τ), which keeps full precision for small widths.
//! * `γ = (1 − cos C cos F)/sin² F = (sin²((C − F)/2) + sin²((C + F)/2)) / sin² F`
//!   (F = f − τ). γ ∈ [½, ∞); γ → ∞ as F → 0, whose limit is a step at τ.
//! * At the single point F = C = π (τ = 0, f = c = π) the formula is 0/0; we take the limit
//!   along c = π (the half-Lambert family), γ = 1/(2 sin²(F/2)) → ½.

use core::f64::consts::PI;

use bevy::reflect::Reflect;
use serde::{Deserialize, Serialize};

use super::error::{BadfError, Range, Unit, check};

/// Offset τ, fall-off f and cut-off c of a layer's profile, in radians on the u axis.
///
/// Valid when `0 ≤ offset ≤ fall_off ≤ cut_off ≤ π` and all are finite.
#[derive(Clone, Copy, Debug, PartialEq, Reflect, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Profile {
    /// Offset τ (rad, `[0, π]`): the profile is 1 for `u ≤ τ`.
    pub offset: f64,
    /// Fall-off f (rad, `[τ, c]`): where the profile has its inflection point.
    pub fall_off: f64,
    /// Cut-off c (rad, `[f, π]`): where the profile reaches 0.
    pub cut_off: f64,
}

/// The per-layer constants of a profile, computed once (on the CPU) from offset, fall-off and
/// cut-off. Widths are measured from the offset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProfileConstants {
    /// Offset τ (rad).
    pub offset: f64,
    /// Cut-off width C = c − τ (rad, `[0, π]`).
    pub cut_width: f64,
    /// Fall-off width F = f − τ (rad, `[0, C]`).
    pub fall_width: f64,
    /// Bias β(C) of Eq. 10 (−∞ when C = 0).
    pub bias: f64,
    /// Exponent γ(F, C) of Eq. 11, in `[½, ∞]` (∞ when F = 0).
    pub exponent: f64,
}

impl Profile {
    /// Lambert's diffuse term: τ = 0, f = c = π/2, α(u) = max(cos u, 0).
    pub const LAMBERT: Profile = Profile {
        offset: 0.0,
        fall_off: PI / 2.0,
        cut_off: PI / 2.0,
    };
    /// Half-Lambert (Gooch 1998, Mitchell 2007): τ = 0, f = π/2, c = π, α(u) = (1 + cos u)/2.
    pub const HALF_LAMBERT: Profile = Profile {
        offset: 0.0,
        fall_off: PI / 2.0,
        cut_off: PI,
    };
    /// Ambient fill: τ = π, α ≡ 1 (a fill-in layer).
    pub const FILL: Profile = Profile {
        offset: PI,
        fall_off: PI,
        cut_off: PI,
    };

    /// A validated profile; see [`Profile::validate`].
    pub fn new(offset: f64, fall_off: f64, cut_off: f64) -> Result<Self, BadfError> {
        let p = Self {
            offset,
            fall_off,
            cut_off,
        };
        p.validate()?;
        Ok(p)
    }

    /// Phong's specular lobe of fall-off `fall_off` ∈ [0, π/2]: τ = 0, c = π/2, γ = 1/sin² f.
    pub fn phong(fall_off: f64) -> Result<Self, BadfError> {
        check(
            "fall_off",
            fall_off,
            Range::new(0.0, PI / 2.0, Unit::Radian),
        )?;
        Self::new(0.0, fall_off, PI / 2.0)
    }

    /// Cartoon shading: a hard step at `offset` (τ = f = c).
    pub fn cartoon(offset: f64) -> Result<Self, BadfError> {
        Self::new(offset, offset, offset)
    }

    /// Checks `0 ≤ offset ≤ fall_off ≤ cut_off ≤ π`, all finite. Errors name the field
    /// (`offset`, `fall_off` or `cut_off`) and the allowed range.
    pub fn validate(&self) -> Result<(), BadfError> {
        check("offset", self.offset, Range::new(0.0, PI, Unit::Radian))?;
        let after = |field, min| Range::after(field, min, PI, Unit::Radian);
        check("fall_off", self.fall_off, after("offset", self.offset))?;
        check("cut_off", self.cut_off, after("fall_off", self.fall_off))?;
        Ok(())
    }

    /// The constants β, γ and the widths (Eq. 10, 11 under the offset reading).
    pub fn constants(&self) -> ProfileConstants {
        let cut_width = (self.cut_off - self.offset).clamp(0.0, PI);
        let fall_width = (self.fall_off - self.offset).clamp(0.0, cut_width);
        ProfileConstants {
            offset: self.offset,
            cut_width,
            fall_width,
            bias: bias(cut_width),
            exponent: exponent(fall_width, cut_width),
        }
    }

    /// The profile α(u) ∈ [0, 1] at angle `u` (rad; values outside `[0, π]` are clamped), in
    /// f64: the reference every other evaluation is tested against.
    pub fn eval(&self, u: f64) -> f64 {
        self.constants().eval(u)
    }
}

impl ProfileConstants {
    /// α(u) from the constants; see [`Profile::eval`].
    pub fn eval(&self, u: f64) -> f64 {
        let u = if u.is_nan() { 0.0 } else { u.clamp(0.0, PI) };
        // ζ(u − τ): the profile is flat (1) before the offset.
        let x = u - self.offset;
        if x <= 0.0 {
            return 1.0;
        }
        if x >= self.cut_width || self.fall_width <= 0.0 {
            // Past the cut-off, or the γ → ∞ limit (a step at the offset).
            return 0.0;
        }
        let c = self.cut_width;
        let base = ((c + x) * 0.5).sin() * ((c - x) * 0.5).sin() / sin2(c * 0.5);
        if base <= 0.0 {
            return 0.0;
        }
        base.min(1.0).powf(self.exponent)
    }
}

/// `sin²(x)`.
fn sin2(x: f64) -> f64 {
    let s = x.sin();
    s * s
}

/// The bias β(C) = −cos C / (1 − cos C) of Eq. 10 for the cut-off width `c` (rad).
/// `−∞` for `c = 0`.
pub fn bias(c: f64) -> f64 {
    if c <= 0.0 {
        return f64::NEG_INFINITY;
    }
    -c.cos() / (2.0 * sin2(c * 0.5))
}

/// The exponent γ(F, C) = (1 − cos C cos F)/sin² F of Eq. 11 for fall-off width `f` and
/// cut-off width `c` (rad, `0 ≤ f ≤ c ≤ π`), in `[½, ∞]`; `∞` for `f = 0`.
pub fn exponent(f: f64, c: f64) -> f64 {
    if f <= 0.0 {
        return f64::INFINITY;
    }
    if PI - f < 1e-9 {
        // F = C = π: the limit along c = π, γ = 1/(2 sin²(F/2)).
        return 1.0 / (2.0 * sin2(f * 0.5));
    }
    (sin2((c - f) * 0.5) + sin2((c + f) * 0.5)) / sin2(f)
}
