//! Shape features of a layer (Section 3.3, Eqs. 7–8): colour and shading extent that follow
//! the surface's curvature κ.
//!
//! ```text
//! λ(κ) = ½ + ½ tanh(κ s)                        (Eq. 7, concave 0 → convex 1)
//! c(κ) = λ(κ) ĉ + (1 − λ(κ)) č                  (Eq. 7)
//! ρ(n, v, κ) = α(u(n, v) − T(κ)),  T = (2λ − 1) t (Eq. 8)
//! ```
//!
//! κ is the view-centred mean curvature the curvature pass measures (convex positive; see
//! `crate::curvature` for its units). A positive shape offset t moves the lit region into
//! convexities and out of concavities: on a convex point u is lowered, so the layer's light
//! is attracted towards d.

use core::f64::consts::PI;

use bevy::reflect::Reflect;
use serde::{Deserialize, Serialize};

use super::color::Rgba;
use super::error::{BadfError, Range, Unit, check};

/// Largest shape slope s accepted: κ s beyond ±20 is already λ ∈ {0, 1} to f64 precision.
pub const MAX_SLOPE: f64 = 1e6;

/// The shape features of one layer (Table 1: shape slope, shape offset, convex and concave
/// colours). A layer with shape features uses `c(κ)` of Eq. 7 instead of its plain colour.
#[derive(Clone, Copy, Debug, PartialEq, Reflect, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shape {
    /// Slope s of the concave-to-convex transition λ (units of 1/κ, `[0, MAX_SLOPE]`): 0 makes
    /// λ ≡ ½ (no shape dependence); large values make a hard switch at κ = 0.
    pub slope: f64,
    /// Shape offset t (rad, `[−π, π]`): how far the profile moves along u at full convexity
    /// (λ = 1, towards the lit side for t > 0) and full concavity (λ = 0, the other way).
    pub offset: f64,
    /// Convex colour ĉ (display-referred sRGB, straight alpha, each channel in `[0, 1]`).
    pub convex: Rgba,
    /// Concave colour č (display-referred sRGB, straight alpha, each channel in `[0, 1]`).
    pub concave: Rgba,
}

impl Shape {
    /// No shape dependence: slope 0, offset 0, both colours `color`. A layer with these shape
    /// features looks exactly like the layer without them.
    pub fn flat(color: Rgba) -> Self {
        Self {
            slope: 0.0,
            offset: 0.0,
            convex: color,
            concave: color,
        }
    }

    /// Checks the slope (`[0, MAX_SLOPE]`), the offset (`[−π, π]` rad) and both colours;
    /// paths `slope`, `offset`, `convex.r`, ….
    pub fn validate(&self) -> Result<(), BadfError> {
        check(
            "slope",
            self.slope,
            Range::new(0.0, MAX_SLOPE, Unit::InverseCurvature),
        )?;
        check("offset", self.offset, Range::new(-PI, PI, Unit::Radian))?;
        self.convex.validate().map_err(|e| e.within("convex"))?;
        self.concave.validate().map_err(|e| e.within("concave"))?;
        Ok(())
    }

    /// `tanh(κ s)` ∈ [−1, 1] = 2λ − 1, defined for every κ (±∞ included): 0 when `s = 0` or
    /// κ is NaN.
    pub fn transition(&self, kappa: f64) -> f64 {
        if self.slope == 0.0 || kappa == 0.0 || kappa.is_nan() {
            return 0.0;
        }
        (kappa * self.slope).tanh()
    }

    /// λ(κ) = ½ + ½ tanh(κ s) ∈ [0, 1] (Eq. 7).
    pub fn lambda(&self, kappa: f64) -> f64 {
        0.5 + 0.5 * self.transition(kappa)
    }

    /// c(κ) = λ ĉ + (1 − λ) č (Eq. 7).
    pub fn color(&self, kappa: f64) -> Rgba {
        let l = self.lambda(kappa);
        let (a, b) = (self.concave.to_array(), self.convex.to_array());
        let c: [f64; 4] = core::array::from_fn(|k| a[k] + (b[k] - a[k]) * l);
        Rgba::new(c[0], c[1], c[2], c[3])
    }

    /// T(κ) = (2λ − 1) t (rad, Eq. 8): the shift subtracted from u.
    pub fn warp(&self, kappa: f64) -> f64 {
        self.transition(kappa) * self.offset
    }
}
