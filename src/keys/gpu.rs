//! The storage layout of a key set's weights for `keys.wgsl`.

use super::KeyWeights;

/// Packs `weights` as `u32`s: `[n, K, points per face, vertex count]`, then the grid table
/// (20 × points per face vertex indices), then the V × K raw weights as f32 bits.
pub fn pack_weights(weights: &KeyWeights) -> Vec<u32> {
    let sphere = weights.sphere();
    let n = sphere.subdivisions();
    let per_face = (n + 1) * (n + 2) / 2;
    let raw = weights.raw();
    let mut out = Vec::with_capacity(4 + sphere.grid().len() + raw.values.len());
    out.extend_from_slice(&[
        n as u32,
        raw.keys as u32,
        per_face as u32,
        sphere.vertices.len() as u32,
    ]);
    out.extend_from_slice(sphere.grid());
    out.extend(raw.values.iter().map(|w| (*w as f32).to_bits()));
    out
}
