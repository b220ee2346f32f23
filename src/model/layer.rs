//! One layer of a BADF (Section 3.1–3.2): a light direction, a shading type (the
//! parametrization d of Eq. 4), a profile (Eq. 5), a colour and a blend (Eq. 2), and optional
//! shape features (Eqs. 7–8).

use bevy::math::DVec3;
use bevy::reflect::Reflect;
use serde::{Deserialize, Serialize};

use super::color::Rgba;
use super::error::{BadfError, ErrorKind, check_finite};
use super::light::SceneLight;
use super::profile::Profile;
use super::shape::Shape;
use super::texture::LayerTextures;
use super::warp::Warp;

/// The parametrization d of Eq. 4: which direction is compared with the layer's light.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Reflect, Serialize, Deserialize)]
#[repr(u32)]
pub enum ShadingType {
    /// d = n, the surface normal: shading stays fixed on the surface (diffuse behaviour).
    #[default]
    Diffuse = 0,
    /// d = r, the view direction mirrored about n: shading slides with the view (highlights).
    Specular = 1,
    /// d = n̄, the normal in view (screen) space; the light is given in view space and the
    /// illumination frame is ignored (the LitSphere case: rim and contour effects).
    Screen = 2,
}

impl ShadingType {
    /// Every shading type, in declaration order (the discriminant is the shader's code).
    pub const ALL: [ShadingType; 3] = [Self::Diffuse, Self::Specular, Self::Screen];
}

/// The blending function ⊙ of Eq. 2 that puts a layer over the layers below it.
///
/// With the layer's colour `c` (straight, not premultiplied), its profile value `ρ` and the
/// composite below `C'`, and `w = ρ · c.a`:
/// * `Add`: `C.rgb = C'.rgb + w c.rgb`
/// * `Subtract`: `C.rgb = C'.rgb − w c.rgb`
/// * `Multiply`: `C.rgb = C'.rgb · mix(1, ρ c.rgb, c.a)` (Eq. 2 literally when `c.a = 1`)
/// * `Alpha`: `C.rgb = mix(C'.rgb, c.rgb, w)`, `C.a = w + C'.a (1 − w)`
///
/// The other blends keep `C'.a`. Every result is clamped to `[0, 1]`, as an image editor does
/// after each layer.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Reflect, Serialize, Deserialize)]
#[repr(u32)]
pub enum Blend {
    /// Additive.
    #[default]
    Add = 0,
    /// Multiplicative.
    Multiply = 1,
    /// Subtractive.
    Subtract = 2,
    /// Alpha ("normal") blending: the layer's colour over the composite, with coverage ρ·a.
    Alpha = 3,
}

impl Blend {
    /// Every blend, in declaration order (the discriminant is the shader's code).
    pub const ALL: [Blend; 4] = [Self::Add, Self::Multiply, Self::Subtract, Self::Alpha];

    /// `C_i = (ρ c) ⊙ C_{i−1}` for profile value `rho` ∈ [0, 1]; see [`Blend`].
    pub fn apply(self, below: [f64; 4], color: Rgba, rho: f64) -> [f64; 4] {
        self.apply_in(below, color.to_array(), rho)
    }

    /// [`Blend::apply`] in any precision: the f64 reference and the f32 mirror of the shader
    /// (`material::eval_prepared`) share this one formula. `color` is straight RGBA.
    pub fn apply_in<T: Channel>(self, below: [T; 4], c: [T; 4], rho: T) -> [T; 4] {
        let w = rho * c[3];
        let mut out = below;
        match self {
            Blend::Add => (0..3).for_each(|k| out[k] = below[k] + w * c[k]),
            Blend::Subtract => (0..3).for_each(|k| out[k] = below[k] - w * c[k]),
            Blend::Multiply => {
                (0..3).for_each(|k| out[k] = below[k] * (T::ONE + (rho * c[k] - T::ONE) * c[3]))
            }
            Blend::Alpha => {
                (0..3).for_each(|k| out[k] = below[k] + (c[k] - below[k]) * w);
                out[3] = w + below[3] * (T::ONE - w);
            }
        }
        out.map(Channel::saturate)
    }
}

/// A colour channel's number type for [`Blend::apply_in`]: `f64` (the reference) or `f32`
/// (the shader's precision).
pub trait Channel:
    Copy
    + PartialOrd
    + core::ops::Add<Output = Self>
    + core::ops::Sub<Output = Self>
    + core::ops::Mul<Output = Self>
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;

    /// Clamped to `[0, 1]` (NaN stays NaN, as `f64::clamp` leaves it).
    fn saturate(self) -> Self {
        if self < Self::ZERO {
            Self::ZERO
        } else if self > Self::ONE {
            Self::ONE
        } else {
            self
        }
    }
}

impl Channel for f32 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
}

impl Channel for f64 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
}

/// Where a layer's colour comes from (issue 15: textured models).
///
/// A BADF decides how light and shape shade a surface; on a textured model the colour of the
/// object comes from its base colour (factor × texture × vertex colour). A layer whose source
/// is [`ColorSource::TimesBase`] multiplies its colour's RGB (the convex and concave colours
/// too, with shape features; the keyed colour, with keys) by the surface's base colour,
/// display-referred sRGB; its alpha (the layer's coverage) is its own.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Reflect, Serialize, Deserialize)]
#[repr(u32)]
pub enum ColorSource {
    /// The layer's own colour (the paper's layers).
    #[default]
    Own = 0,
    /// The layer's colour × the surface's base colour (RGB only).
    TimesBase = 1,
}

impl ColorSource {
    /// Both sources, in declaration order (the discriminant is the shader's code).
    pub const ALL: [ColorSource; 2] = [Self::Own, Self::TimesBase];

    /// `color` as this source makes it on a surface of base colour `base` (display-referred
    /// sRGB; its alpha is not used).
    pub fn apply(self, color: Rgba, base: Rgba) -> Rgba {
        match self {
            Self::Own => color,
            Self::TimesBase => Rgba::new(
                color.r * base.r,
                color.g * base.g,
                color.b * base.b,
                color.a,
            ),
        }
    }
}

/// One BADF layer: a directional light with its own shading function and colour.
#[derive(Clone, Debug, PartialEq, Reflect, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Layer {
    /// Direction *towards* the light l_i: in the illumination frame for diffuse and specular
    /// layers, in view space (+Z towards the viewer, +Y up) for screen layers. Any non-zero
    /// length; it is normalized when used.
    pub light: DVec3,
    /// Parametrization d (Eq. 4).
    pub shading: ShadingType,
    /// Offset, fall-off and cut-off (Eq. 5).
    pub profile: Profile,
    /// The layer's colour c_i, display-referred sRGB, straight alpha, each channel in [0, 1].
    pub color: Rgba,
    /// How the layer combines with the layers below (Eq. 2).
    pub blend: Blend,
    /// Shape features (Eqs. 7–8): with them the layer's colour is `shape.color(κ)` (and
    /// [`Layer::color`] is not used) and its profile is shifted by `shape.warp(κ)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape: Option<Shape>,
    /// Where the light comes from: the illumination frame ([`Layer::light`], the default) or
    /// a scene light, and how the layer responds to it (see [`SceneLight`](super::SceneLight)).
    #[serde(default)]
    pub scene: SceneLight,
    /// Where the colour comes from: the layer's own (default) or × the surface's base colour.
    #[serde(default, skip_serializing_if = "is_own")]
    pub color_source: ColorSource,
    /// A warp of the parametrization in the surface's tangent frame (shaped and anisotropic
    /// layers: a square or split highlight, a hair sheen; see [`Warp`]). It needs the mesh's
    /// tangents: on a mesh without them the layer is drawn unwarped (with one warning).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub warp: Option<Warp>,
    /// Textures the layer reads: a ramp, a MatCap, a shift or mask map (see
    /// [`LayerTextures`]); none by default.
    #[serde(default, skip_serializing_if = "LayerTextures::is_empty")]
    pub textures: LayerTextures,
}

fn is_own(source: &ColorSource) -> bool {
    *source == ColorSource::Own
}

impl Layer {
    /// A validated layer; see [`Layer::validate`].
    pub fn new(
        light: DVec3,
        shading: ShadingType,
        profile: Profile,
        color: Rgba,
        blend: Blend,
    ) -> Result<Self, BadfError> {
        let layer = Self {
            light,
            shading,
            profile,
            color,
            blend,
            shape: None,
            scene: SceneLight::default(),
            color_source: ColorSource::Own,
            warp: None,
            textures: LayerTextures::default(),
        };
        layer.validate()?;
        Ok(layer)
    }

    /// A fill-in layer (τ = π): `color` everywhere, alpha-blended.
    pub fn fill(color: Rgba) -> Self {
        Self {
            light: DVec3::Z,
            shading: ShadingType::Diffuse,
            profile: Profile::FILL,
            color,
            blend: Blend::Alpha,
            shape: None,
            scene: SceneLight::default(),
            color_source: ColorSource::Own,
            warp: None,
            textures: LayerTextures::default(),
        }
    }

    /// The same layer with its light from the scene (`source`, with tint, intensity and
    /// shadows).
    pub fn lit_by(mut self, source: super::LightSource) -> Self {
        self.scene = SceneLight::from(source);
        self
    }

    /// The same layer with shape features.
    pub fn with_shape(mut self, shape: Shape) -> Self {
        self.shape = Some(shape);
        self
    }

    /// The shape features in effect: [`Layer::shape`], or [`Shape::flat`] of the colour.
    pub fn effective_shape(&self) -> Shape {
        self.shape.unwrap_or(Shape::flat(self.color))
    }

    /// The colour c_i(κ) at curvature `kappa` (Eq. 7); the plain colour without shape features.
    pub fn color_at(&self, kappa: f64) -> Rgba {
        self.shape.map_or(self.color, |s| s.color(kappa))
    }

    /// The same layer with its parametrization warped by `warp`.
    pub fn with_warp(mut self, warp: Warp) -> Self {
        self.warp = Some(warp);
        self
    }

    /// The same layer reading `textures`.
    pub fn with_textures(mut self, textures: LayerTextures) -> Self {
        self.textures = textures;
        self
    }

    /// The same layer taking its colour from `source`.
    pub fn with_color_source(mut self, source: ColorSource) -> Self {
        self.color_source = source;
        self
    }

    /// ρ_i = α_i(u − T_i(κ)) for the unwarped parametrization `u` (rad) (Eq. 8).
    pub fn rho(&self, u: f64, kappa: f64) -> f64 {
        let warp = self.shape.map_or(0.0, |s| s.warp(kappa));
        self.profile.eval(u - warp)
    }

    /// Checks the light direction (finite, non-zero), the profile and the colour. Error paths
    /// are relative to the layer (`light`, `profile.cut_off`, `color.g`, …).
    pub fn validate(&self) -> Result<(), BadfError> {
        let l = self.light;
        for (k, name) in ["light.x", "light.y", "light.z"].iter().enumerate() {
            check_finite(name, l[k])?;
        }
        if l.length_squared() < 1e-24 || !l.length_squared().is_finite() {
            return Err(BadfError::new(
                "light",
                ErrorKind::ZeroVector {
                    value: l.to_array(),
                },
            ));
        }
        self.profile.validate().map_err(|e| e.within("profile"))?;
        self.color.validate().map_err(|e| e.within("color"))?;
        if let Some(shape) = &self.shape {
            shape.validate().map_err(|e| e.within("shape"))?;
        }
        self.scene.validate().map_err(|e| e.within("scene"))?;
        if let Some(warp) = &self.warp {
            warp.validate().map_err(|e| e.within("warp"))?;
        }
        self.textures.validate()?;
        if self.textures.face_shadow.is_some() && self.shading == ShadingType::Screen {
            return Err(BadfError::new(
                "face_shadow",
                ErrorKind::Unsupported(
                    "a face shadow replaces u with the light's angle around the object's up \
                     axis: a diffuse or specular layer only, not a screen layer",
                ),
            ));
        }
        Ok(())
    }

    /// The unit light direction.
    pub fn light_dir(&self) -> DVec3 {
        self.light.normalize_or(DVec3::Z)
    }
}
