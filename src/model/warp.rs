//! Shaped and anisotropic layers: a warp of the spherical parametrization around a layer's
//! shading direction d, in the surface's tangent frame (the paper's §5, "simple
//! transformations of the spherical parametrization" that reproduce the stylized highlights
//! of Anjyo & Hiramitsu 2003).
//!
//! u = angle(d, l) is the polar angle of the light l about d. With the azimuth φ of l about d,
//! measured from the surface's tangent t carried to d, the point `q = u (cos φ, sin φ)` is the
//! light's place on the sphere's azimuthal-equidistant map around d (|q| = u). A warp moves
//! that map and reads the layer's parameter back as a distance:
//!
//! ```text
//! q ← q + translation                      (the shape's centre moves by it along t, b)
//! q ← R(−rotation) q                       (the shape turns about its centre)
//! q_x ← q_x − split_x sgn(q_x), likewise y  (two halves, their centres split_x apart from it)
//! q ← (scale_x q_x, scale_y q_y)           (1/scale its size along each axis; 0: a band)
//! u' = (1 − σ) |q| + σ max(|q_x|, |q_y|)   (σ = squareness: round 0 … square 1)
//! ```
//!
//! and clamps u' to `[0, π]` before the profile (and the shadow and shape warps) take it. With
//! every parameter at its default u' = u. Anjyo & Hiramitsu warp the half vector about n; this
//! is their list of operations on the BADF's own parametrization, so one warp acts the same on
//! diffuse, specular and screen layers, and every parameter keeps the unit of u (rad).

use core::f64::consts::PI;

use bevy::math::{DVec2, DVec3, DVec4};
use bevy::reflect::Reflect;
use serde::{Deserialize, Serialize};

use super::error::{BadfError, Range, Unit, check};

/// Largest per-axis [`Warp::scale`]: a shape 1/100 of its size is below a pixel on any
/// screen.
pub const MAX_WARP_SCALE: f64 = 100.0;

/// Squared length below which a tangent (after removing its normal component) counts as
/// none: the layer is then drawn unwarped (the shader uses the same threshold).
pub const MIN_TANGENT_SQUARED: f64 = 1e-12;

/// The warp of one layer's parametrization; see the [module docs](self). Every field's default
/// leaves the layer as it is.
#[derive(Clone, Copy, Debug, PartialEq, Reflect, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Warp {
    /// Moves the shape's centre along the tangent t and bitangent b, rad (each `[−π, π]`):
    /// the centre is where d is turned this far from the light, along t and b.
    pub translation: DVec2,
    /// Turns the shape about its centre, from t towards b, rad (`[−π, π]`). A half turn is the
    /// identity (every later step is symmetric); a quarter turn swaps the roles of t and b.
    pub rotation: f64,
    /// Splits the shape in two along each axis, rad (each `[0, π]`): the halves' centres lie
    /// this far either side of the centre, with the layer's edge between them. π puts them
    /// on the far side of the sphere (the layer leaves the lit side).
    pub split: DVec2,
    /// Multiplies the distance from the centre along each axis (each `[0, MAX_WARP_SCALE]`):
    /// 2 halves the shape along that axis, ½ doubles it, 0 stretches it into a band along
    /// that axis (the hair sheen's anisotropic stretch); both 0: the layer's value at u = 0
    /// everywhere.
    pub scale: DVec2,
    /// Squareness σ (`[0, 1]`): 0 keeps round isocurves, 1 makes them squares of the same
    /// half-width (the distance read as max(|q_x|, |q_y|)); between, a mix of the two.
    pub squareness: f64,
}

impl Default for Warp {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Warp {
    /// The warp that changes nothing.
    pub const IDENTITY: Self = Self {
        translation: DVec2::ZERO,
        rotation: 0.0,
        split: DVec2::ZERO,
        scale: DVec2::ONE,
        squareness: 0.0,
    };

    /// Checks every field against its range; paths `translation.x`, `rotation`, `split.y`,
    /// `scale.x`, `squareness`.
    pub fn validate(&self) -> Result<(), BadfError> {
        let angle = Range::new(-PI, PI, Unit::Radian);
        check("translation.x", self.translation.x, angle)?;
        check("translation.y", self.translation.y, angle)?;
        check("rotation", self.rotation, angle)?;
        let split = Range::new(0.0, PI, Unit::Radian);
        check("split.x", self.split.x, split)?;
        check("split.y", self.split.y, split)?;
        let scale = Range::new(0.0, MAX_WARP_SCALE, Unit::Number);
        check("scale.x", self.scale.x, scale)?;
        check("scale.y", self.scale.y, scale)?;
        check(
            "squareness",
            self.squareness,
            Range::new(0.0, 1.0, Unit::Number),
        )
    }

    /// u' for the light's place `q` (rad) on the map around d; see the [module docs](self).
    pub fn warp_point(&self, q: DVec2) -> f64 {
        let q = q + self.translation;
        let (s, c) = self.rotation.sin_cos();
        let q = DVec2::new(c * q.x + s * q.y, c * q.y - s * q.x);
        let sgn = |x: f64| if x < 0.0 { -1.0 } else { 1.0 };
        let q = DVec2::new(q.x - self.split.x * sgn(q.x), q.y - self.split.y * sgn(q.y));
        let q = q * self.scale;
        let round = q.length();
        let square = q.x.abs().max(q.y.abs());
        (round + (square - round) * self.squareness).clamp(0.0, PI)
    }

    /// The warped parameter u' ∈ [0, π] for unit shading direction `d` and unit light `l`, on a
    /// surface of unit normal `n` with tangent frame `(t, b)` (unit, orthogonal to `n`). The
    /// frame is carried from n to d by the shortest rotation (see [`carry`]); `q` is l's place
    /// on the map around d.
    pub fn warped_angle(&self, d: DVec3, l: DVec3, n: DVec3, frame: (DVec3, DVec3)) -> f64 {
        let (t, b) = carry(n, d, frame);
        let (x, y, z) = (l.dot(t), l.dot(b), l.dot(d));
        let rho = x.hypot(y);
        let u = rho.atan2(z);
        let q = if rho > 1e-30 {
            DVec2::new(x, y) * (u / rho)
        } else {
            DVec2::new(u, 0.0)
        };
        self.warp_point(q)
    }
}

/// `(t, b)` carried from unit `n` to unit `d` by the shortest rotation taking n to d:
/// `R x = c x + k × x + k (k·x) / (1 + c)` with `k = n × d`, `c = n · d` (Rodrigues). Defined
/// for every d but −n (a reflected view straight into the surface), where it is a half turn
/// about t: `(t, −b)`. For a diffuse or screen layer d = n and the frame is `(t, b)` itself;
/// for a specular one it is smooth up to the grazing view (c = n · v → 0).
pub fn carry(n: DVec3, d: DVec3, (t, b): (DVec3, DVec3)) -> (DVec3, DVec3) {
    let c = n.dot(d);
    if 1.0 + c <= 1e-6 {
        return (t, -b);
    }
    let k = n.cross(d);
    let r = |x: DVec3| c * x + k.cross(x) + k * (k.dot(x) / (1.0 + c));
    (r(t), r(b))
}

/// The tangent frame `(t, b)` a warp uses at a point of unit normal `n` (as shaded: flipped on
/// back faces) with the mesh's interpolated world tangent `tangent` (xyz, handedness w): t is
/// the tangent made orthogonal to n and normalized, `b = w · n × t`. `None` when the tangent
/// is (nearly) parallel to n or zero, [`MIN_TANGENT_SQUARED`]: the layer is drawn unwarped.
pub fn tangent_frame(n: DVec3, tangent: DVec4) -> Option<(DVec3, DVec3)> {
    let raw = tangent.truncate();
    let t = raw - raw.dot(n) * n;
    let len2 = t.length_squared();
    if !(len2 >= MIN_TANGENT_SQUARED && len2.is_finite()) {
        return None;
    }
    let t = t / len2.sqrt();
    let w = if tangent.w < 0.0 { -1.0 } else { 1.0 };
    Some((t, w * n.cross(t)))
}
