//! Per-entity variations of a BADF's layers (issue 24): what a game changes per character, team
//! or state without a new material — a layer's colour multiplier, its α scale and a shift of
//! its profile along u. The f64 reference of `crate::overrides`: a BADF with overrides is
//! [`LayerOverride::apply`] on each layer, after keys (Eq. 9) blended its parameters.

use core::f64::consts::PI;

use bevy::math::DVec3;
use bevy::reflect::Reflect;
use serde::{Deserialize, Serialize};

use super::error::{BadfError, ErrorKind, Range, Unit, check};
use super::{Badf, Layer, MAX_LAYERS, Rgba, Shape};

/// The largest colour multiplier: past it every non-zero channel is clamped to 1 anyway
/// (channels are 8-bit on screen, 1/255 × 255 = 1).
pub const MAX_COLOR_SCALE: f64 = 255.0;

/// How one layer of an entity's BADF differs from its material's.
///
/// Applied to the layer's authored values (after keys, before shape features and scene
/// lights take them): the layer's colour — convex and concave with shape features, the keyed
/// colour with keys — is `min(c.rgb × color, 1)` and its alpha `c.a × alpha`; its profile is
/// moved along u by `offset`, α'(u) = α(u − offset) with u clamped to `[0, π]` first, as a
/// shape warp moves it. [`LayerOverride::IDENTITY`] changes nothing.
#[derive(Clone, Copy, Debug, PartialEq, Reflect, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LayerOverride {
    /// Multiplier of the colour's RGB (display-referred sRGB), each in `[0, MAX_COLOR_SCALE]`;
    /// the product is clamped to 1.
    pub color: DVec3,
    /// Multiplier of the colour's alpha (the layer's coverage), `[0, 1]`.
    pub alpha: f64,
    /// Shift of the profile along u (rad, `[−π, π]`): positive moves offset, fall-off and
    /// cut-off towards π (the lit part grows), negative towards 0 (past 0, even u = 0 is
    /// partly fallen off).
    pub offset: f64,
}

impl Default for LayerOverride {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl LayerOverride {
    /// No change: colour × 1, alpha × 1, no shift.
    pub const IDENTITY: LayerOverride = LayerOverride {
        color: DVec3::ONE,
        alpha: 1.0,
        offset: 0.0,
    };

    /// A tint: the colour's RGB × `color`.
    pub fn tint(color: DVec3) -> Self {
        Self {
            color,
            ..Self::IDENTITY
        }
    }

    /// Checks every field is finite and in its range; errors name the field (`color.x`,
    /// `alpha`, `offset`) and the range.
    pub fn validate(&self) -> Result<(), BadfError> {
        let scale = Range::new(0.0, MAX_COLOR_SCALE, Unit::Number);
        for (name, value) in [
            ("x", self.color.x),
            ("y", self.color.y),
            ("z", self.color.z),
        ] {
            check(&format!("color.{name}"), value, scale)?;
        }
        check("alpha", self.alpha, Range::new(0.0, 1.0, Unit::Number))?;
        check("offset", self.offset, Range::new(-PI, PI, Unit::Radian))
    }

    /// Whether this override changes nothing.
    pub fn is_identity(&self) -> bool {
        *self == Self::IDENTITY
    }

    /// `color` as this override makes it.
    pub fn color_of(&self, color: Rgba) -> Rgba {
        Rgba::new(
            (color.r * self.color.x).min(1.0),
            (color.g * self.color.y).min(1.0),
            (color.b * self.color.z).min(1.0),
            color.a * self.alpha,
        )
    }

    /// `layer` as this override makes it. Its profile's positions are moved by `offset` (so
    /// its widths, β and γ are unchanged) and may leave `[0, π]`: the result is for
    /// evaluation, not [`Layer::validate`].
    pub fn apply(&self, layer: &Layer) -> Layer {
        let mut out = layer.clone();
        out.color = self.color_of(layer.color);
        out.shape = layer.shape.map(|s| Shape {
            convex: self.color_of(s.convex),
            concave: self.color_of(s.concave),
            ..s
        });
        out.profile.offset += self.offset;
        out.profile.fall_off += self.offset;
        out.profile.cut_off += self.offset;
        out
    }
}

/// Checks a list of per-layer overrides (at most [`MAX_LAYERS`]); errors read
/// `layers[2].alpha`, ….
pub fn validate_overrides(layers: &[LayerOverride]) -> Result<(), BadfError> {
    if layers.len() > MAX_LAYERS {
        return Err(BadfError::new(
            "layers",
            ErrorKind::TooMany {
                what: "layer overrides",
                count: layers.len(),
                max: MAX_LAYERS,
            },
        ));
    }
    for (i, o) in layers.iter().enumerate() {
        o.validate()
            .map_err(|e| e.within(&format!("layers[{i}]")))?;
    }
    Ok(())
}

impl Badf {
    /// This BADF with `overrides[i]` applied to layer `i` (layers without one, and overrides
    /// without a layer, are left alone). For a keyed look, apply it to the BADF the keys give
    /// (`Keys::interpolate`), as the shader does.
    pub fn with_overrides(&self, overrides: &[LayerOverride]) -> Badf {
        let mut out = self.clone();
        for (layer, o) in out.layers.iter_mut().zip(overrides) {
            *layer = o.apply(layer);
        }
        out
    }
}
