//! The GPU layout of a BADF and its f32 preparation: per-layer constants (β, γ, widths, the
//! light in its evaluation space) computed once on the CPU into [`BadfUniform`], the
//! `ShaderType` the material binds at `@binding(0)` (mirrored by `BadfUniform` / `BadfLayer` in
//! `shaders/badf.wgsl` and `shaders/layer.wgsl`). [`super::mirror`] evaluates the same uniform
//! on the CPU, operation for operation, so f32 precision is tested against the f64 reference
//! without a GPU.

use core::f64::consts::PI;

use bevy::math::{DVec3, UVec4, Vec4};
use bevy::render::render_resource::ShaderType;

use super::layer_textures::{TextureSlots, texture_rows};
use crate::model::{Badf, FrameSpace, IlluminationFrame, Layer, MAX_LAYERS, MAX_SLOPE, Profile};
use crate::model::{LightSource, MAX_CHANNELS, SceneLight, ShadingType, Shape};

/// Widths (rad) below which a profile is evaluated as its limit, a hard step at the offset:
/// below it `sin²(C/2)` and γ leave f32's useful range. The f64 reference has no such
/// threshold; the difference is confined to an angular band of this width.
pub const STEP_WIDTH: f64 = 1e-6;

/// Largest exponent handed to the GPU; finite, so `exp2(γ · log2 b)` never forms `∞ · 0`.
pub const MAX_EXPONENT: f64 = 1e30;

/// The largest |κ s| the GPU evaluates; λ is 0 or 1 to f32 precision well before it, and
/// `exp(2 · 40)` stays finite in f32.
pub const MAX_TRANSITION_ARGUMENT: f32 = 40.0;

/// One layer on the GPU (twelve 16-byte rows).
#[derive(Clone, Copy, Debug, Default, PartialEq, ShaderType)]
pub struct BadfLayerUniform {
    /// xyz: unit direction towards the light in the layer's evaluation space (`mode.z`).
    pub light: Vec4,
    /// (offset τ, cut-off width C, 1/sin²(C/2), exponent γ); τ and C in rad.
    pub profile: Vec4,
    /// Convex colour ĉ (display-referred sRGB, straight alpha): the layer colour when it has
    /// no shape features.
    pub color: Vec4,
    /// (shading code, blend code, space code, 1 if the profile is a hard step): the codes are
    /// the model enums' discriminants (`bevy_badf::codes` in WGSL).
    pub mode: UVec4,
    /// Concave colour č (the layer colour when it has no shape features).
    pub concave: Vec4,
    /// (shape slope s, shape offset t (rad), largest illuminance a scene light gives the layer
    /// (lux, `SceneLight::max_intensity`; `f32::MAX` without a limit), 0); s and t zero
    /// without shape features.
    pub shape: Vec4,
    /// Where the light and colour come from: (light source code, channel, response flags
    /// `SCENE_TINT | SCENE_INTENSITY | SCENE_SHADOWS` with the `LightCombine` code at
    /// `SCENE_COMBINE_SHIFT`, colour source code).
    pub scene: UVec4,
    /// The warp ([`Layer::warp`]): (translation along t, b (rad), cos, sin of the rotation).
    pub warp_move: Vec4,
    /// (split along t, b (rad), scale along t, b).
    pub warp_shape: Vec4,
    /// (squareness σ, 1 for a warped layer (0: u unwarped), 0, 0).
    pub warp_square: Vec4,
    /// The layer's textures (`material::layer_textures`): (ramp slot + 1 with its target and
    /// axis codes, MatCap slot + 1, shift map slot + 1, mask map slot + 1); 0: none.
    pub textures: UVec4,
    /// (depth axis near (world units), 1 / ln(far / near), orientation exponent r, shift
    /// amount s (rad)).
    pub texture_params: Vec4,
}

/// `BadfLayerUniform::scene.z`: multiply the colour by the light's.
pub(crate) const SCENE_TINT: u32 = 1;
/// `BadfLayerUniform::scene.z`: scale α by the light's illuminance over the reference.
pub(crate) const SCENE_INTENSITY: u32 = 2;
/// `BadfLayerUniform::scene.z`: receive the light's shadows.
pub(crate) const SCENE_SHADOWS: u32 = 4;
/// `BadfLayerUniform::scene.z`: the first of the two bits that hold the `LightCombine` code.
pub(crate) const SCENE_COMBINE_SHIFT: u32 = 8;

/// The material's uniform at `@binding(0)` of the material bind group: a whole BADF, ready
/// for the GPU.
#[derive(Clone, Copy, Debug, PartialEq, ShaderType)]
pub struct BadfUniform {
    /// Background colour C_0.
    pub background: Vec4,
    /// The material frame's rotation (a unit quaternion, xyzw): frame coordinates into the
    /// space of its prepared lights. The vertex stage composes it with a draw's own frame
    /// (`scene_table` `entity_frame.wgsl`).
    pub frame_rotation: Vec4,
    /// Number of layers in use, `≤ MAX_LAYERS`.
    pub layer_count: u32,
    /// The space the frame's layers are evaluated in (`FrameSpace` code): the space their
    /// prepared lights are in.
    pub frame_space: u32,
    /// Layers, bottom first; entries past `layer_count` are zero.
    pub layers: [BadfLayerUniform; MAX_LAYERS],
}

impl BadfUniform {
    /// The layers in use.
    pub fn active_layers(&self) -> &[BadfLayerUniform] {
        &self.layers[..(self.layer_count as usize).min(MAX_LAYERS)]
    }
}

/// `rotation` as a unit quaternion; the identity for one that is zero or not finite.
fn sanitize_rotation(rotation: bevy::math::DQuat) -> bevy::math::DQuat {
    let q = rotation.normalize();
    if q.is_finite() {
        q
    } else {
        bevy::math::DQuat::IDENTITY
    }
}

/// Prepares `badf` under `frame` for the GPU. An invalid BADF (see [`Badf::validate`]) is
/// sanitised rather than trusted: ranges are clamped, a zero light becomes +Z, and only the
/// first [`MAX_LAYERS`] layers are kept, so no NaN ever reaches a shader.
///
/// Every layer texture reads as bound; see [`prepare_bound`].
pub fn prepare(badf: &Badf, frame: &IlluminationFrame) -> BadfUniform {
    let slots = TextureSlots::new(badf, crate::model::MAX_LAYER_TEXTURES, |_| true);
    prepare_bound(badf, frame, &slots)
}

/// [`prepare`] with the layer textures bound as `slots` says (one that is not reads as
/// absent: the layer is drawn without it).
pub(crate) fn prepare_bound(
    badf: &Badf,
    frame: &IlluminationFrame,
    slots: &TextureSlots,
) -> BadfUniform {
    let mut layers = [BadfLayerUniform::default(); MAX_LAYERS];
    for (out, layer) in layers.iter_mut().zip(&badf.layers) {
        let rows = texture_rows(layer, slots);
        *out = BadfLayerUniform {
            textures: rows.textures,
            texture_params: rows.texture_params,
            ..prepare_layer(layer, frame)
        };
    }
    BadfUniform {
        background: rgba(badf.background.to_array()),
        frame_rotation: Vec4::from(sanitize_rotation(frame.rotation).as_quat()),
        layer_count: badf.layers.len().min(MAX_LAYERS) as u32,
        frame_space: frame.space as u32,
        layers,
    }
}

pub(crate) fn prepare_layer(layer: &Layer, frame: &IlluminationFrame) -> BadfLayerUniform {
    let (light, space) = eval_space_light(layer, frame);
    let shape = sanitize_shape(layer.effective_shape());
    let p = sanitize_profile(layer.profile).constants();
    let step = p.cut_width < STEP_WIDTH || p.fall_width < STEP_WIDTH;
    let half = (p.cut_width * 0.5).sin();
    let inv_sin2 = if step { 0.0 } else { 1.0 / (half * half) };
    let exponent = if step {
        0.0
    } else {
        p.exponent.min(MAX_EXPONENT)
    };
    BadfLayerUniform {
        light: light.as_vec3().extend(0.0),
        profile: Vec4::new(
            p.offset as f32,
            p.cut_width as f32,
            inv_sin2 as f32,
            exponent as f32,
        ),
        color: rgba(shape.convex.to_array()),
        concave: rgba(shape.concave.to_array()),
        shape: Vec4::new(
            shape.slope as f32,
            shape.offset as f32,
            max_illuminance(&layer.scene),
            0.0,
        ),
        mode: UVec4::new(
            layer.shading as u32,
            layer.blend as u32,
            space as u32,
            step as u32,
        ),
        scene: scene_row(&layer.scene).with_w(layer.color_source as u32),
        ..super::warp::warp_rows(layer.warp.as_ref())
    }
}

/// The `scene` row of a layer: source code, channel, response flags.
fn scene_row(s: &SceneLight) -> UVec4 {
    let channel = match s.source {
        LightSource::Channel(n) => u32::from(n).min(MAX_CHANNELS as u32 - 1),
        _ => 0,
    };
    let flags = [
        (s.tint, SCENE_TINT),
        (s.intensity, SCENE_INTENSITY),
        (s.shadows, SCENE_SHADOWS),
    ]
    .into_iter()
    .filter_map(|(on, bit)| on.then_some(bit))
    .sum::<u32>()
        | s.combine.code() << SCENE_COMBINE_SHIFT;
    UVec4::new(s.source.code(), channel, flags, 0)
}

/// The largest illuminance (lux) the layer takes from a light, for `shape.z`: the layer's
/// [`SceneLight::max_intensity`] clamped to `[0, f32::MAX]`; `f32::MAX` without one, or for
/// NaN, as [`SceneLight::limited`] (`min`) ignores a NaN limit. Validation keeps it in
/// `(0, MAX_ILLUMINANCE]`; this only keeps an unvalidated one defined.
fn max_illuminance(s: &SceneLight) -> f32 {
    match s.max_intensity {
        Some(e) if !e.is_nan() => e.clamp(0.0, f64::from(f32::MAX)) as f32,
        _ => f32::MAX,
    }
}

/// A layer's unit light direction in the space it is evaluated in: view space for screen
/// layers (the frame is ignored), the frame's space otherwise, with the frame applied.
pub(crate) fn eval_space_light(layer: &Layer, frame: &IlluminationFrame) -> (DVec3, FrameSpace) {
    let (light, space) = match layer.shading {
        ShadingType::Screen => (layer.light_dir(), FrameSpace::View),
        _ => (frame.to_space(layer.light_dir()), frame.space),
    };
    (light.normalize_or(DVec3::Z), space)
}

/// A colour for the GPU: each channel clamped to [0, 1], NaN as 0.
pub(crate) fn rgba(c: [f64; 4]) -> Vec4 {
    Vec4::from_array(c.map(|x| {
        if x.is_nan() {
            0.0
        } else {
            x.clamp(0.0, 1.0) as f32
        }
    }))
}

/// Shape features with a finite slope in `[0, MAX_SLOPE]` and offset in `[−π, π]`.
pub(crate) fn sanitize_shape(s: Shape) -> Shape {
    let fin = |x: f64| if x.is_finite() { x } else { 0.0 };
    Shape {
        slope: fin(s.slope).clamp(0.0, MAX_SLOPE),
        offset: fin(s.offset).clamp(-PI, PI),
        ..s
    }
}

/// A profile with finite `0 ≤ τ ≤ f ≤ c ≤ π`.
pub(crate) fn sanitize_profile(p: Profile) -> Profile {
    let fin = |x: f64| if x.is_finite() { x } else { 0.0 };
    let offset = fin(p.offset).clamp(0.0, PI);
    let fall_off = fin(p.fall_off).clamp(offset, PI);
    let cut_off = fin(p.cut_off).clamp(fall_off, PI);
    Profile {
        offset,
        fall_off,
        cut_off,
    }
}
