//! The f32 mirror of the shader: [`eval_prepared_with_curvature`] evaluates a [`BadfUniform`]
//! exactly as `badf.wgsl`, `layer.wgsl` and `profile.wgsl` do, operation for operation, so the
//! precision of the GPU path is measured against the f64 reference ([`Badf::eval`]) on the
//! CPU. The blends are the model's own ([`Blend::apply_in`]) in f32. The layer textures
//! (`layer_textures.wgsl`) are not mirrored: they need the texels and the GPU's filtering,
//! so they are compared on the GPU (`tests/suite/gpu_layer_textures.rs`); a layer's texture
//! rows are read here as absent.
//!
//! [`Badf::eval`]: crate::model::Badf::eval

use bevy::math::{Quat, Vec3};

use super::uniform::{BadfLayerUniform, BadfUniform, MAX_TRANSITION_ARGUMENT};
use crate::model::{Blend, FrameSpace, LightSource, ShadingType};

/// The composite for world-space `n`, `v` seen by a camera of rotation `world_from_view`, at
/// κ = 0; see [`eval_prepared_with_curvature`].
pub fn eval_prepared(p: &BadfUniform, n: Vec3, v: Vec3, world_from_view: Quat) -> [f32; 4] {
    eval_prepared_with_curvature(p, n, v, 0.0, world_from_view)
}

/// The shader's composite (display-referred sRGB, straight alpha) at view-centred mean
/// curvature `kappa` (what the shader reads from the curvature pass: always finite there; ±∞
/// is handled here too). A zero `v` falls back to the camera's backward axis and a zero `n` to
/// `v`, as in the shader.
pub fn eval_prepared_with_curvature(
    p: &BadfUniform,
    n: Vec3,
    v: Vec3,
    kappa: f32,
    world_from_view: Quat,
) -> [f32; 4] {
    let v = v.normalize_or(world_from_view * Vec3::Z);
    let n = n.normalize_or(v);
    let view_from_world = world_from_view.inverse();
    let n_view = view_from_world * n;
    let mut c = p.background.to_array();
    for layer in p.active_layers() {
        let (color, warp) = shape_at(layer, kappa);
        // Without a scene (as in `Badf::eval`): a per-light layer is applied for no light,
        // so not at all; a sun or channel layer is unlit (ρ = 0).
        let source = LightSource::ALL
            .into_iter()
            .find(|s| s.code() == layer.scene.x);
        if source.is_some_and(LightSource::per_light) {
            continue;
        }
        let rho = if layer.scene.x == LightSource::Frame.code() {
            profile(
                layer_angle(layer, n, v, n_view, view_from_world) - warp,
                layer,
            )
        } else {
            0.0
        };
        c = blend_of(layer.mode.y).apply_in(c, color, rho);
    }
    c
}

/// The blend of a blend code: `Blend::ALL` is in discriminant order (alpha for a code no
/// blend has, which `prepare` never writes).
fn blend_of(code: u32) -> Blend {
    Blend::ALL
        .get(code as usize)
        .copied()
        .unwrap_or(Blend::Alpha)
}

/// Mirror of `shape_at` in `layer.wgsl`: the colour c(κ) and the warp T(κ) of Eqs. 7–8, with
/// λ = 1/(1 + e^(−2x)) (= ½ + ½ tanh x) for x = κ s clamped to ±[`MAX_TRANSITION_ARGUMENT`].
fn shape_at(l: &BadfLayerUniform, kappa: f32) -> ([f32; 4], f32) {
    let [slope, offset, ..] = l.shape.to_array();
    let x = if slope == 0.0 {
        0.0
    } else {
        (kappa * slope).clamp(-MAX_TRANSITION_ARGUMENT, MAX_TRANSITION_ARGUMENT)
    };
    let lambda = 1.0 / (1.0 + (-2.0 * x).exp());
    let color = (l.concave + (l.color - l.concave) * lambda).to_array();
    (color, (2.0 * lambda - 1.0) * offset)
}

/// Mirror of `layer_angle` in `layer.wgsl`.
fn layer_angle(l: &BadfLayerUniform, n: Vec3, v: Vec3, n_view: Vec3, view_from_world: Quat) -> f32 {
    let in_view = l.mode.z == FrameSpace::View as u32;
    let d = match l.mode.x {
        x if x == ShadingType::Specular as u32 => {
            let r = 2.0 * n.dot(v) * n - v;
            if in_view { view_from_world * r } else { r }
        }
        x if x == ShadingType::Screen as u32 => n_view,
        _ if in_view => n_view,
        _ => n,
    };
    let light = l.light.truncate();
    d.cross(light).length().atan2(d.dot(light))
}

/// Mirror of `profile` in `profile.wgsl` (u clamped to the profile's domain [0, π]).
fn profile(u: f32, l: &BadfLayerUniform) -> f32 {
    let [offset, cut_width, inv_sin2, exponent] = l.profile.to_array();
    let x = u.clamp(0.0, core::f32::consts::PI) - offset;
    if x <= 0.0 {
        return 1.0;
    }
    if x >= cut_width || l.mode.w != 0 {
        return 0.0;
    }
    let base = ((cut_width + x) * 0.5).sin() * ((cut_width - x) * 0.5).sin() * inv_sin2;
    if base <= 0.0 {
        return 0.0;
    }
    (exponent * base.min(1.0).log2()).exp2()
}

/// Mirror of `warped_angle` in `warp.wgsl` (with `tangent_frame` and `carry`), in f32: u' of a
/// warped layer for unit `d` and `l`, the shaded unit normal `n` and the interpolated world
/// tangent `tangent` (xyz, handedness w); `None` where the shader draws the layer unwarped
/// (not warped, or no usable tangent). What the warp's f32 precision is measured with.
pub fn warped_angle(
    l: &BadfLayerUniform,
    d: Vec3,
    light: Vec3,
    n: Vec3,
    tangent: bevy::math::Vec4,
) -> Option<f32> {
    if l.warp_square.y == 0.0 {
        return None;
    }
    let raw = tangent.truncate();
    let t = raw - raw.dot(n) * n;
    let len2 = t.dot(t);
    // As the shader's `len2 >= 1e-12` (false for NaN).
    if len2.partial_cmp(&1e-12).is_none_or(|o| o.is_lt()) {
        return None;
    }
    let t = t * len2.max(1e-30).sqrt().recip();
    let w = if tangent.w < 0.0 { -1.0 } else { 1.0 };
    let t = if 1.0 + n.dot(d) > 1e-6 {
        let (c, k) = (n.dot(d), n.cross(d));
        c * t + k.cross(t) + k * (k.dot(t) / (1.0 + c))
    } else {
        t
    };
    // The carried bitangent, w · d × t_d (as the shader finds it).
    let b = w * d.cross(t);
    let (x, y) = (light.dot(t), light.dot(b));
    let rho = bevy::math::Vec2::new(x, y).length();
    let u = rho.atan2(light.dot(d));
    let q = if rho > 1e-30 {
        bevy::math::Vec2::new(x, y) * (u / rho)
    } else {
        bevy::math::Vec2::new(u, 0.0)
    };
    let [tx, ty, cos, sin] = l.warp_move.to_array();
    let q1 = q + bevy::math::Vec2::new(tx, ty);
    let q2 = bevy::math::Vec2::new(cos * q1.x + sin * q1.y, cos * q1.y - sin * q1.x);
    let sgn = |x: f32| if x < 0.0 { -1.0 } else { 1.0 };
    let [sx, sy, mx, my] = l.warp_shape.to_array();
    let q3 = bevy::math::Vec2::new((q2.x - sx * sgn(q2.x)) * mx, (q2.y - sy * sgn(q2.y)) * my);
    let round = q3.length();
    let square = q3.x.abs().max(q3.y.abs());
    Some((round + (square - round) * l.warp_square.x).clamp(0.0, core::f32::consts::PI))
}
