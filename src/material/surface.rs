//! The surface a BADF shades on a textured model (glTF's core material inputs): the base colour
//! (factor × texture × vertex colour), the emissive colour (factor × texture), the normal map,
//! the UV transform and the alpha cut-off; [`BadfSurfaceUniform`], their GPU layout at `@binding(5)` (mirrored
//! by `shaders/surface.wgsl`); and [`BadfSurface::reference`], the f64 value the shader's is
//! compared with.
//!
//! How they enter the BADF: the base colour, sRGB-encoded, multiplies the colour of every layer
//! whose [`ColorSource`](crate::model::ColorSource) is `TimesBase`, and its alpha the
//! composite's ([`Badf::eval_surface`](crate::model::Badf::eval_surface)); with
//! `AlphaMode::Mask(cut_off)` a fragment whose base alpha is below the cut-off is discarded (in
//! the main pass, the prepass and the shadow passes alike, so the mask is view-independent, as
//! glTF defines it); the emissive colour is added to the composite in linear light, unclamped,
//! so an HDR camera's bloom sees it.

use bevy::math::{Affine2, DVec3, Mat3, Vec4};
use bevy::prelude::*;
use bevy::render::render_resource::ShaderType;

use crate::model::{BadfError, ErrorKind, Range, Unit, check, linear_to_srgb, srgb_to_linear};

/// The largest emissive channel handed to the GPU: the largest finite half float (HDR targets
/// are `Rgba16Float`), in linear light.
pub const MAX_EMISSIVE: f32 = 65504.0;

/// A textured model's material inputs, as glTF defines them (and Bevy's `StandardMaterial`
/// imports them). All are optional: the default is a white, untextured, non-emissive surface,
/// on which a BADF draws exactly as without one.
#[derive(Clone, Debug, PartialEq, Reflect)]
#[reflect(Debug, Clone, Default)]
pub struct BadfSurface {
    /// Base colour factor: linear RGBA (as glTF's `baseColorFactor`), each channel in
    /// `[0, 1]`; white by default.
    pub base_color: Color,
    /// Base colour texture (sRGB, straight alpha), multiplied into the factor; sampled with
    /// the image's own sampler (as imported: filters, address modes). Needs the mesh's first
    /// UV set; without one the factor alone is used.
    pub base_color_texture: Option<Handle<Image>>,
    /// Emissive colour factor: linear RGB radiance, each channel finite and `≥ 0` (HDR: above
    /// 1 blooms); its alpha is not used. Black (none) by default.
    pub emissive: LinearRgba,
    /// Emissive texture (sRGB), multiplied into the factor (only read when the factor is not
    /// black).
    pub emissive_texture: Option<Handle<Image>>,
    /// Tangent-space normal map (linear RGB, glTF's convention: +Y (green) up; mikktspace
    /// tangents, which Bevy's glTF loader generates when a mesh lacks them). The mapped normal
    /// drives u for every layer, and κ where [`BadfSurface::curvature_from_normal_map`]. Needs
    /// the mesh's first UV set and tangents; without them the geometric normal is used.
    pub normal_map_texture: Option<Handle<Image>>,
    /// With a normal map: the prepass writes the mapped normal, so the curvature pass (and the
    /// shape features) see the surface's detail (default true); false keeps κ on the
    /// geometric normal.
    pub curvature_from_normal_map: bool,
    /// Flip the normal map's green channel (maps authored for DirectX, +Y down), as
    /// `StandardMaterial::flip_normal_map_y`.
    pub flip_normal_map_y: bool,
    /// The UV transform of every texture (glTF `KHR_texture_transform`, as Bevy imports it):
    /// `uv' = uv_transform · uv`. Finite; identity by default.
    pub uv_transform: Affine2,
}

impl Default for BadfSurface {
    fn default() -> Self {
        Self {
            base_color: Color::WHITE,
            base_color_texture: None,
            emissive: LinearRgba::BLACK,
            emissive_texture: None,
            normal_map_texture: None,
            curvature_from_normal_map: true,
            flip_normal_map_y: false,
            uv_transform: Affine2::IDENTITY,
        }
    }
}

impl BadfSurface {
    /// The inputs a `StandardMaterial` has (what Bevy's glTF loader made of a glTF material).
    pub fn from_standard(m: &StandardMaterial) -> Self {
        Self {
            base_color: m.base_color,
            base_color_texture: m.base_color_texture.clone(),
            emissive: m.emissive,
            emissive_texture: m.emissive_texture.clone(),
            normal_map_texture: m.normal_map_texture.clone(),
            curvature_from_normal_map: true,
            flip_normal_map_y: m.flip_normal_map_y,
            uv_transform: m.uv_transform,
        }
    }

    /// Whether the emissive colour is not black (so the shader adds it).
    pub fn is_emissive(&self) -> bool {
        let e = self.emissive;
        [e.red, e.green, e.blue].iter().any(|&x| x > 0.0)
    }

    /// Checks the factors: base colour channels finite in `[0, 1]`, emissive channels finite
    /// and `≥ 0`, the UV transform finite. Paths read `surface.base_color.g`,
    /// `surface.emissive.r`, `surface.uv_transform[4]` (column-major, translation last).
    pub fn validate(&self) -> Result<(), BadfError> {
        let unit = Range::new(0.0, 1.0, Unit::Number);
        let base = self.base_color.to_linear();
        for (name, x) in [
            ("r", base.red),
            ("g", base.green),
            ("b", base.blue),
            ("a", base.alpha),
        ] {
            check(&format!("surface.base_color.{name}"), f64::from(x), unit)?;
        }
        let emissive = Range::new(0.0, f64::from(MAX_EMISSIVE), Unit::Number);
        for (name, x) in [
            ("r", self.emissive.red),
            ("g", self.emissive.green),
            ("b", self.emissive.blue),
        ] {
            check(&format!("surface.emissive.{name}"), f64::from(x), emissive)?;
        }
        for (i, x) in self.uv_transform.to_cols_array().into_iter().enumerate() {
            if !x.is_finite() {
                return Err(BadfError::new(
                    format!("surface.uv_transform[{i}]"),
                    ErrorKind::NotFinite {
                        value: f64::from(x),
                    },
                ));
            }
        }
        Ok(())
    }

    /// The reference surface at a shading point, in f64: `texel` is the base colour texture's
    /// decoded (linear) RGBA there, `vertex` the mesh's interpolated vertex colour (linear),
    /// `emissive_texel` the emissive texture's (linear); `None` for an input the surface or
    /// mesh does not have.
    pub fn reference(
        &self,
        texel: Option<[f64; 4]>,
        vertex: Option<[f64; 4]>,
        emissive_texel: Option<[f64; 4]>,
    ) -> SurfaceSample {
        let factor = self.base_color.to_linear().to_f32_array().map(f64::from);
        let mut linear = factor;
        for input in [texel, vertex].into_iter().flatten() {
            (0..4).for_each(|k| linear[k] *= input[k]);
        }
        let e = self.emissive;
        let mut emissive = [e.red, e.green, e.blue].map(|x| f64::from(x.max(0.0)));
        if let Some(t) = emissive_texel.filter(|_| self.is_emissive()) {
            (0..3).for_each(|k| emissive[k] *= t[k]);
        }
        SurfaceSample {
            base_linear: linear,
            emissive,
        }
    }
}

/// The surface at one shading point (see [`BadfSurface::reference`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceSample {
    /// Base colour, linear RGBA.
    pub base_linear: [f64; 4],
    /// Emissive radiance, linear RGB.
    pub emissive: [f64; 3],
}

impl SurfaceSample {
    /// A white, non-emissive surface: the BADF alone.
    pub const PLAIN: Self = Self {
        base_linear: [1.0; 4],
        emissive: [0.0; 3],
    };

    /// The base colour as the BADF takes it: display-referred sRGB, straight alpha.
    pub fn base_srgb(&self) -> crate::model::Rgba {
        let [r, g, b, a] = self.base_linear.map(|x| x.clamp(0.0, 1.0));
        crate::model::Rgba::new(linear_to_srgb(r), linear_to_srgb(g), linear_to_srgb(b), a)
    }

    /// What the shader writes for composite `c` (sRGB, straight alpha): linear RGB + the
    /// emissive radiance, and the composite's alpha.
    pub fn output_linear(&self, c: [f64; 4]) -> [f64; 4] {
        let mut out = [0.0; 4];
        (0..3).for_each(|k| out[k] = srgb_to_linear(c[k]) + self.emissive[k]);
        out[3] = c[3];
        out
    }
}

/// The surface inputs on the GPU (`@binding(5)` of the material bind group; `BadfSurface` in
/// `shaders/surface.wgsl`).
#[derive(Clone, Copy, Debug, PartialEq, ShaderType)]
pub(crate) struct BadfSurfaceUniform {
    /// Base colour factor, linear RGBA, each channel in `[0, 1]`.
    pub base_color: Vec4,
    /// Emissive factor, linear RGB in `[0, MAX_EMISSIVE]`; w unused.
    pub emissive: Vec4,
    /// The UV transform (`uv' = (M · (uv, 1)).xy`).
    pub uv_transform: Mat3,
    /// Alpha cut-off of `AlphaMode::Mask`, in `[0, 1]` (0.5 otherwise, unused).
    pub alpha_cutoff: f32,
    /// [`SURFACE_FOG`]: the camera's distance fog applies; [`SURFACE_FLIP_NORMAL_MAP_Y`]: the
    /// normal map's green channel is flipped; [`SURFACE_CURVATURE_FROM_NORMAL_MAP`]: the
    /// prepass writes the mapped normal.
    pub flags: u32,
}

/// `BadfSurfaceUniform::flags`: the camera's distance fog applies to the material.
pub(crate) const SURFACE_FOG: u32 = 1;
/// `BadfSurfaceUniform::flags`: the normal map's green channel is flipped.
pub(crate) const SURFACE_FLIP_NORMAL_MAP_Y: u32 = 2;
/// `BadfSurfaceUniform::flags`: the prepass writes the mapped normal (κ sees the normal map).
pub(crate) const SURFACE_CURVATURE_FROM_NORMAL_MAP: u32 = 4;

/// The mapped normal of a tangent-space normal map, in f64, as the shader (and Bevy's
/// `apply_normal_mapping`) computes it: the texel `texel` (`[0, 1]` per channel) to `Nt = 2 ·
/// texel − 1` (green flipped when `flip_y`), then `normalize(Nt.x T + Nt.y B + Nt.z N)` with
/// the interpolated, not renormalized, world normal `n`, tangent `t.xyz` and bitangent `B =
/// t.w (N × T)` (mikktspace). Zero when the result is.
pub fn mapped_normal(n: DVec3, t: [f64; 4], texel: [f64; 3], flip_y: bool) -> DVec3 {
    let tangent = DVec3::new(t[0], t[1], t[2]);
    let bitangent = t[3] * n.cross(tangent);
    let mut nt = DVec3::from_array(texel) * 2.0 - DVec3::ONE;
    if flip_y {
        nt.y = -nt.y;
    }
    (nt.x * tangent + nt.y * bitangent + nt.z * n).normalize_or_zero()
}

impl BadfSurfaceUniform {
    /// The uniform of `surface` under `alpha_mode`, fogged when `fog`. Sanitised rather than trusted (an invalid
    /// surface is logged by validation): NaN becomes 0 (the cut-off 0.5, the transform the
    /// identity) and ranges are clamped, so no NaN reaches a shader.
    pub fn new(surface: &BadfSurface, alpha_mode: AlphaMode, fog: bool) -> Self {
        let unit = |x: f32| if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
        let emissive = |x: f32| {
            if x.is_nan() {
                0.0
            } else {
                x.clamp(0.0, MAX_EMISSIVE)
            }
        };
        let base = surface.base_color.to_linear().to_f32_array().map(unit);
        let e = surface.emissive;
        let transform = if surface
            .uv_transform
            .to_cols_array()
            .iter()
            .all(|x| x.is_finite())
        {
            surface.uv_transform
        } else {
            Affine2::IDENTITY
        };
        let alpha_cutoff = match alpha_mode {
            AlphaMode::Mask(c) if !c.is_nan() => c.clamp(0.0, 1.0),
            _ => 0.5,
        };
        Self {
            base_color: Vec4::from_array(base),
            emissive: Vec4::new(emissive(e.red), emissive(e.green), emissive(e.blue), 0.0),
            uv_transform: Mat3::from(transform),
            alpha_cutoff,
            flags: if fog { SURFACE_FOG } else { 0 }
                | if surface.flip_normal_map_y {
                    SURFACE_FLIP_NORMAL_MAP_Y
                } else {
                    0
                }
                | if surface.curvature_from_normal_map {
                    SURFACE_CURVATURE_FROM_NORMAL_MAP
                } else {
                    0
                },
        }
    }
}
