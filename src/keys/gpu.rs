//! The GPU side of directional control: the layout of a key set's weights for
//! `shaders/keys.wgsl` (a data texture, four values a texel), and that library's registration.

use super::KeyWeights;

/// Registers `shaders/keys.wgsl` (`bevy_badf::keys`: ω, its O(1) location and the weights, as
/// `sphere.rs` and `weights.rs`; Eq. 9 as `model/keys.rs`) as an embedded shader library, and
/// the module's components for reflection ([`super::BadfValue`]); the material plugin calls
/// it.
pub(crate) fn register_shader(app: &mut bevy::app::App) {
    bevy::shader::load_shader_library!(app, "shaders/keys.wgsl");
    app.register_type::<super::BadfValue>();
}

/// Packs `weights` as `f32`s: `[n, K, points per face, vertex count]`, then the grid table
/// (20 × points per face vertex indices), then the V × K raw weights. The integers are below
/// 2²⁴ (655 362 vertices at the finest level), so each is exact as an `f32`.
pub(crate) fn pack_weights(weights: &KeyWeights) -> Vec<f32> {
    let sphere = weights.sphere();
    let n = sphere.subdivisions();
    let per_face = (n + 1) * (n + 2) / 2;
    let raw = weights.raw();
    let mut out = Vec::with_capacity(4 + sphere.grid().len() + raw.values.len());
    out.extend_from_slice(&[
        n as f32,
        raw.keys as f32,
        per_face as f32,
        sphere.vertices.len() as f32,
    ]);
    out.extend(sphere.grid().iter().map(|&i| i as f32));
    out.extend(raw.values.iter().map(|w| *w as f32));
    out
}
