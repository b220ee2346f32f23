//! The f32 preparation the GPU consumes: per-layer constants (β, γ, widths, the light in its
//! evaluation space) computed once on the CPU, and [`eval_prepared`], an f32 evaluator that
//! mirrors the WGSL library operation for operation (`profile.wgsl`, `layer.wgsl`,
//! `badf.wgsl`), so f32 precision is tested against the f64 reference without a GPU.

use bevy::math::{Quat, Vec3};

use super::MAX_LAYERS;
use super::badf::Badf;
use super::frame::{FrameSpace, IlluminationFrame};
use super::layer::{Blend, ShadingType};

/// Widths (rad) below which a profile is evaluated as its limit, a hard step at the offset:
/// below it `sin²(C/2)` and γ leave f32's useful range. The f64 reference has no such
/// threshold; the difference is confined to an angular band of this width.
pub const STEP_WIDTH: f64 = 1e-6;

/// Largest exponent handed to the GPU; finite, so `exp2(γ · log2 b)` never forms `∞ · 0`.
pub const MAX_EXPONENT: f64 = 1e30;

/// `PreparedLayer::mode[1]` values: the blend.
pub mod blend_code {
    /// Additive.
    pub const ADD: u32 = 0;
    /// Multiplicative.
    pub const MULTIPLY: u32 = 1;
    /// Subtractive.
    pub const SUBTRACT: u32 = 2;
    /// Alpha.
    pub const ALPHA: u32 = 3;
}

/// `PreparedLayer::mode[0]` values: the shading type.
pub mod shading_code {
    /// d = n.
    pub const DIFFUSE: u32 = 0;
    /// d = r.
    pub const SPECULAR: u32 = 1;
    /// d = n̄ (view space).
    pub const SCREEN: u32 = 2;
}

/// One layer, ready for the GPU (six 16-byte rows).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PreparedLayer {
    /// xyz: unit direction towards the light in the layer's evaluation space (`mode[2]`).
    pub light: [f32; 4],
    /// (offset τ, cut-off width C, 1/sin²(C/2), exponent γ).
    pub profile: [f32; 4],
    /// Convex colour ĉ (display-referred sRGB, straight alpha): the layer colour when it has
    /// no shape features.
    pub color: [f32; 4],
    /// (shading code, blend code, space: 0 world / 1 view, 1 if the profile is a hard step).
    pub mode: [u32; 4],
    /// Concave colour č (the layer colour when it has no shape features).
    pub concave: [f32; 4],
    /// (shape slope s, shape offset t (rad), 0, 0); zero without shape features.
    pub shape: [f32; 4],
}

/// The largest |κ s| the GPU evaluates; λ is 0 or 1 to f32 precision well before it, and
/// `exp(2 · 40)` stays finite in f32.
pub const MAX_TRANSITION_ARGUMENT: f32 = 40.0;

/// A whole BADF, ready for the GPU.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreparedBadf {
    /// Background colour C_0.
    pub background: [f32; 4],
    /// Number of layers in use, `≤ MAX_LAYERS`.
    pub layer_count: u32,
    /// Layers, bottom first; entries past `layer_count` are zero.
    pub layers: [PreparedLayer; MAX_LAYERS],
}

/// Prepares `badf` under `frame` for the GPU. An invalid BADF (see [`Badf::validate`]) is
/// sanitised rather than trusted: ranges are clamped, a zero light becomes +Z, and only the
/// first [`MAX_LAYERS`] layers are kept, so no NaN ever reaches a shader.
pub fn prepare(badf: &Badf, frame: &IlluminationFrame) -> PreparedBadf {
    let mut layers = [PreparedLayer::default(); MAX_LAYERS];
    let count = badf.layers.len().min(MAX_LAYERS);
    for (out, layer) in layers.iter_mut().zip(&badf.layers) {
        let (light, space) = eval_space_light(layer, frame);
        let shape = sanitize_shape(layer.effective_shape());
        let p = sanitize_profile(layer.profile).constants();
        let step = p.cut_width < STEP_WIDTH || p.fall_width < STEP_WIDTH;
        let half = (p.cut_width * 0.5).sin();
        let inv_sin2 = if step { 0.0 } else { 1.0 / (half * half) };
        *out = PreparedLayer {
            light: [light.x as f32, light.y as f32, light.z as f32, 0.0],
            profile: [
                p.offset as f32,
                p.cut_width as f32,
                inv_sin2 as f32,
                if step {
                    0.0
                } else {
                    p.exponent.min(MAX_EXPONENT) as f32
                },
            ],
            color: shape.convex.to_array().map(clamp01),
            concave: shape.concave.to_array().map(clamp01),
            shape: [shape.slope as f32, shape.offset as f32, 0.0, 0.0],
            mode: [
                match layer.shading {
                    ShadingType::Diffuse => shading_code::DIFFUSE,
                    ShadingType::Specular => shading_code::SPECULAR,
                    ShadingType::Screen => shading_code::SCREEN,
                },
                match layer.blend {
                    Blend::Add => blend_code::ADD,
                    Blend::Multiply => blend_code::MULTIPLY,
                    Blend::Subtract => blend_code::SUBTRACT,
                    Blend::Alpha => blend_code::ALPHA,
                },
                (space == FrameSpace::View) as u32,
                step as u32,
            ],
        };
    }
    PreparedBadf {
        background: badf.background.to_array().map(clamp01),
        layer_count: count as u32,
        layers,
    }
}

/// A layer's unit light direction in the space it is evaluated in: view space for screen
/// layers (the frame is ignored), the frame's space otherwise, with the frame applied.
fn eval_space_light(
    layer: &super::layer::Layer,
    frame: &IlluminationFrame,
) -> (bevy::math::DVec3, FrameSpace) {
    let (light, space) = match layer.shading {
        ShadingType::Screen => (layer.light_dir(), FrameSpace::View),
        _ => (frame.to_space(layer.light_dir()), frame.space),
    };
    (
        super::frame::normalize_or(light, bevy::math::DVec3::Z),
        space,
    )
}

fn clamp01(x: f64) -> f32 {
    if x.is_nan() {
        0.0
    } else {
        x.clamp(0.0, 1.0) as f32
    }
}

fn sanitize_shape(s: super::Shape) -> super::Shape {
    let fin = |x: f64| if x.is_finite() { x } else { 0.0 };
    super::Shape {
        slope: fin(s.slope).clamp(0.0, super::MAX_SLOPE),
        offset: fin(s.offset).clamp(-core::f64::consts::PI, core::f64::consts::PI),
        ..s
    }
}

fn sanitize_profile(p: super::profile::Profile) -> super::profile::Profile {
    let fin = |x: f64| if x.is_finite() { x } else { 0.0 };
    let offset = fin(p.offset).clamp(0.0, core::f64::consts::PI);
    let fall_off = fin(p.fall_off).clamp(offset, core::f64::consts::PI);
    let cut_off = fin(p.cut_off).clamp(fall_off, core::f64::consts::PI);
    super::profile::Profile {
        offset,
        fall_off,
        cut_off,
    }
}

/// The f32 mirror of `badf.wgsl`: the composite for world-space `n`, `v` seen by a camera of
/// rotation `world_from_view`, computed with exactly the shader's operations, at κ = 0.
pub fn eval_prepared(p: &PreparedBadf, n: Vec3, v: Vec3, world_from_view: Quat) -> [f32; 4] {
    eval_prepared_with_curvature(p, n, v, 0.0, world_from_view)
}

/// [`eval_prepared`] at view-centred mean curvature `kappa` (what the shader reads from the
/// curvature pass: always finite there; ±∞ is handled here too).
pub fn eval_prepared_with_curvature(
    p: &PreparedBadf,
    n: Vec3,
    v: Vec3,
    kappa: f32,
    world_from_view: Quat,
) -> [f32; 4] {
    let v = safe_normalize(v, world_from_view * Vec3::Z);
    let n = safe_normalize(n, v);
    let view_from_world = world_from_view.inverse();
    let n_view = view_from_world * n;
    let mut c = p.background;
    for layer in &p.layers[..p.layer_count as usize] {
        let (color, warp) = shape_at(layer, kappa);
        let u = layer_angle(layer, n, v, n_view, view_from_world) - warp;
        c = blend(c, color, layer.mode[1], profile(u, layer));
    }
    c
}

/// Mirror of `shape_at` in `layer.wgsl`: the colour c(κ) and the warp T(κ) of Eqs. 7–8, with
/// λ = 1/(1 + e^(−2x)) (= ½ + ½ tanh x) for x = κ s clamped to ±[`MAX_TRANSITION_ARGUMENT`].
fn shape_at(l: &PreparedLayer, kappa: f32) -> ([f32; 4], f32) {
    let [slope, offset, ..] = l.shape;
    let x = if slope == 0.0 {
        0.0
    } else {
        (kappa * slope).clamp(-MAX_TRANSITION_ARGUMENT, MAX_TRANSITION_ARGUMENT)
    };
    let lambda = 1.0 / (1.0 + (-2.0 * x).exp());
    let color = core::array::from_fn(|k| l.concave[k] + (l.color[k] - l.concave[k]) * lambda);
    (color, (2.0 * lambda - 1.0) * offset)
}

/// Mirror of `safe_normalize` in `badf.wgsl`.
pub fn safe_normalize(v: Vec3, fallback: Vec3) -> Vec3 {
    let len2 = v.dot(v);
    if len2 > 1e-20 && len2.is_finite() {
        v * (1.0 / len2.sqrt())
    } else {
        fallback
    }
}

/// Mirror of `layer_angle` in `layer.wgsl`.
fn layer_angle(l: &PreparedLayer, n: Vec3, v: Vec3, n_view: Vec3, view_from_world: Quat) -> f32 {
    let d = match l.mode[0] {
        shading_code::SPECULAR => {
            let r = 2.0 * n.dot(v) * n - v;
            if l.mode[2] == 1 {
                view_from_world * r
            } else {
                r
            }
        }
        shading_code::SCREEN => n_view,
        _ => {
            if l.mode[2] == 1 {
                n_view
            } else {
                n
            }
        }
    };
    let light = Vec3::from_slice(&l.light[..3]);
    d.cross(light).length().atan2(d.dot(light))
}

/// Mirror of `profile` in `profile.wgsl`.
fn profile(u: f32, l: &PreparedLayer) -> f32 {
    let [offset, cut_width, inv_sin2, exponent] = l.profile;
    let x = u - offset;
    if x <= 0.0 {
        return 1.0;
    }
    if x >= cut_width || l.mode[3] != 0 {
        return 0.0;
    }
    let base = ((cut_width + x) * 0.5).sin() * ((cut_width - x) * 0.5).sin() * inv_sin2;
    if base <= 0.0 {
        return 0.0;
    }
    (exponent * base.min(1.0).log2()).exp2()
}

/// Mirror of `blend` in `layer.wgsl`.
fn blend(below: [f32; 4], c: [f32; 4], mode: u32, rho: f32) -> [f32; 4] {
    let w = rho * c[3];
    let mut out = below;
    match mode {
        blend_code::ADD => (0..3).for_each(|k| out[k] = below[k] + w * c[k]),
        blend_code::SUBTRACT => (0..3).for_each(|k| out[k] = below[k] - w * c[k]),
        blend_code::MULTIPLY => {
            (0..3).for_each(|k| out[k] = below[k] * (1.0 + (rho * c[k] - 1.0) * c[3]))
        }
        _ => {
            (0..3).for_each(|k| out[k] = below[k] + (c[k] - below[k]) * w);
            out[3] = w + below[3] * (1.0 - w);
        }
    }
    out.map(|x| x.clamp(0.0, 1.0))
}

/// One layer's values at one key, ready for the GPU: the light in the layer's evaluation
/// space (the frame applied, as for the base layer) and the raw (τ, f, c), from which the
/// shader derives the profile constants after blending (Eq. 9 blends τ, f, c, not β, γ).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PreparedKeyLayer {
    /// xyz: unit light direction in the layer's evaluation space.
    pub light: [f32; 4],
    /// (offset τ, fall-off f, cut-off c, 0), radians.
    pub profile: [f32; 4],
    /// Convex colour (the colour without shape features), display-referred sRGB.
    pub color: [f32; 4],
    /// Concave colour (the colour without shape features).
    pub concave: [f32; 4],
    /// (shape slope s, shape offset t (rad), 0, 0).
    pub shape: [f32; 4],
}

/// Key values of a whole BADF for the GPU: `layers[k * MAX_LAYERS + i]` is layer i at key k.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreparedKeys {
    /// xyz: the frame's main light (+Z of the frame) in its space; w: 1 if that is view space.
    pub main_light: [f32; 4],
    /// Number of keys (0: no directional control).
    pub count: u32,
    /// The key source: 0 light in view, 1 view in world, 2 view in object.
    pub source: u32,
    /// Bit i set when some key gives layer i a value of its own.
    pub keyed_layers: u32,
    /// Layer values per key.
    pub layers: [PreparedKeyLayer; super::MAX_KEYS * MAX_LAYERS],
}

/// Prepares `keys` of `badf` under `frame` for the GPU; like [`prepare`], sanitises instead
/// of trusting (at most `MAX_KEYS` keys and `MAX_LAYERS` layers).
pub fn prepare_keys(badf: &Badf, keys: &super::Keys, frame: &IlluminationFrame) -> PreparedKeys {
    let main = frame.to_space(bevy::math::DVec3::Z);
    let mut out = PreparedKeys {
        main_light: [
            main.x as f32,
            main.y as f32,
            main.z as f32,
            (frame.space == FrameSpace::View) as u32 as f32,
        ],
        count: keys.keys.len().min(super::MAX_KEYS) as u32,
        source: match keys.source {
            super::KeySource::LightInView => 0,
            super::KeySource::ViewInWorld => 1,
            super::KeySource::ViewInObject => 2,
        },
        keyed_layers: 0,
        layers: [PreparedKeyLayer::default(); super::MAX_KEYS * MAX_LAYERS],
    };
    for (k, key) in keys.keys.iter().take(super::MAX_KEYS).enumerate() {
        for (i, base) in badf.layers.iter().take(MAX_LAYERS).enumerate() {
            if key
                .layers
                .get(i)
                .is_some_and(|l| *l != super::LayerKey::default())
            {
                out.keyed_layers |= 1 << i;
            }
            let at = key.layer(i, base);
            let (light, _) = eval_space_light(&at, frame);
            let p = sanitize_profile(at.profile);
            let shape = sanitize_shape(at.effective_shape());
            out.layers[k * MAX_LAYERS + i] = PreparedKeyLayer {
                light: [light.x as f32, light.y as f32, light.z as f32, 0.0],
                profile: [p.offset as f32, p.fall_off as f32, p.cut_off as f32, 0.0],
                color: shape.convex.to_array().map(clamp01),
                concave: shape.concave.to_array().map(clamp01),
                shape: [shape.slope as f32, shape.offset as f32, 0.0, 0.0],
            };
        }
    }
    out
}
