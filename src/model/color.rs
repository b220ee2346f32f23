//! Colours of the model: display-referred sRGB with straight alpha.
//!
//! A BADF composites in the space artists author in (the encoded sRGB values of an image
//! editor). The paper does not say which space its layers blend in; this is our choice (see
//! `docs/model.md`): what the colour picker shows is what is blended. The material converts the
//! final composite to linear light once, so that on an sRGB target with `Tonemapping::None` the
//! stored bytes are the composite itself.

use bevy::color::{Color, Srgba};
use bevy::reflect::Reflect;
use serde::{Deserialize, Serialize};

use super::error::{BadfError, Range, Unit, check};

/// An RGBA colour, display-referred (sRGB-encoded) channels in [0, 1], straight alpha.
#[derive(Clone, Copy, Debug, PartialEq, Reflect, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rgba {
    /// Red, [0, 1].
    pub r: f64,
    /// Green, [0, 1].
    pub g: f64,
    /// Blue, [0, 1].
    pub b: f64,
    /// Alpha (opacity / coverage), [0, 1]. Defaults to 1.
    #[serde(default = "one")]
    pub a: f64,
}

fn one() -> f64 {
    1.0
}

impl Rgba {
    /// Opaque black.
    pub const BLACK: Rgba = Rgba::rgb(0.0, 0.0, 0.0);
    /// Opaque white.
    pub const WHITE: Rgba = Rgba::rgb(1.0, 1.0, 1.0);

    /// An opaque colour from sRGB-encoded channels in [0, 1].
    pub const fn rgb(r: f64, g: f64, b: f64) -> Self {
        Self { r, g, b, a: 1.0 }
    }

    /// A colour from sRGB-encoded channels and alpha in [0, 1].
    pub const fn new(r: f64, g: f64, b: f64, a: f64) -> Self {
        Self { r, g, b, a }
    }

    /// Applies `f` to every channel.
    pub fn map(self, f: impl Fn(f64) -> f64) -> Self {
        Self::new(f(self.r), f(self.g), f(self.b), f(self.a))
    }

    /// `[r, g, b, a]`.
    pub fn to_array(self) -> [f64; 4] {
        [self.r, self.g, self.b, self.a]
    }

    /// Checks every channel is finite and in [0, 1]; paths `r`, `g`, `b`, `a`.
    pub fn validate(&self) -> Result<(), BadfError> {
        for (name, v) in ["r", "g", "b", "a"].iter().zip(self.to_array()) {
            check(name, v, Range::new(0.0, 1.0, Unit::Number))?;
        }
        Ok(())
    }
}

impl From<Color> for Rgba {
    fn from(color: Color) -> Self {
        let c: Srgba = color.into();
        Self::new(c.red as f64, c.green as f64, c.blue as f64, c.alpha as f64)
    }
}

impl From<Rgba> for Color {
    fn from(c: Rgba) -> Self {
        Color::srgba(c.r as f32, c.g as f32, c.b as f32, c.a as f32)
    }
}

/// The sRGB transfer function: encoded value in [0, 1] → linear light.
pub fn srgb_to_linear(x: f64) -> f64 {
    if x <= 0.04045 {
        x / 12.92
    } else {
        ((x + 0.055) / 1.055).powf(2.4)
    }
}

/// The inverse sRGB transfer function: linear light in [0, 1] → encoded value.
pub fn linear_to_srgb(x: f64) -> f64 {
    if x <= 0.003_130_8 {
        x * 12.92
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}
