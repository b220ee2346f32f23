//! The key table of a keyed material: each layer's values at each key direction, ready for the
//! GPU, in a uniform buffer the render world makes when it prepares a keyed material whose
//! weights are solved (`material/bind_group.rs`; materials without keys, and keyed ones until
//! their weights are ready, all bind the same zeroed [`NO_KEY_TABLE`], whose zero
//! `keyed_layers` makes the shader draw the base values). A uniform buffer, not a
//! storage buffer or a texture: it binds under WebGL2-class limits (10 KB, within their
//! 16 KB), and a uniform read is the cheapest read a fragment has — the keyed layers are
//! blended (Eq. 9) per fragment; on lavapipe the same table read from a texture made a
//! 4-layer keyed BADF 3.4× slower than the unkeyed one.

use bevy::asset::{RenderAssetUsages, uuid_handle};
use bevy::math::{UVec4, Vec4};
use bevy::prelude::*;
use bevy::render::render_resource::{BufferUsages, ShaderType};
use bevy::render::storage::ShaderBuffer;

use super::uniform::{eval_space_light, rgba, sanitize_profile, sanitize_shape};
use crate::model::{
    AxisSource, Badf, FrameSpace, IlluminationFrame, Keys, Layer, MAX_KEYS, MAX_LAYERS,
};

/// One layer's values at one key on the GPU (80 bytes): the light in the layer's evaluation
/// space (the frame applied, as for the base layer) and the raw (τ, f, c), from which the
/// shader derives the profile constants after blending (Eq. 9 blends τ, f, c, not β, γ).
#[derive(Clone, Copy, Debug, Default, PartialEq, ShaderType)]
pub(crate) struct KeyLayerUniform {
    /// xyz: unit light direction in the layer's evaluation space.
    pub light: Vec4,
    /// (offset τ, fall-off f, cut-off c, 0), rad.
    pub profile: Vec4,
    /// Convex colour (the colour without shape features), display-referred sRGB.
    pub color: Vec4,
    /// Concave colour (the colour without shape features).
    pub concave: Vec4,
    /// (shape slope s, shape offset t (rad), 0, 0).
    pub shape: Vec4,
}

/// [`BadfKeyTable::fields`]: a key changes the layer's light.
pub(crate) const KEY_FIELD_LIGHT: u32 = 1;
/// [`BadfKeyTable::fields`]: a key changes the layer's offset, fall-off or cut-off.
pub(crate) const KEY_FIELD_PROFILE: u32 = 2;
/// [`BadfKeyTable::fields`]: a key changes the layer's (convex) colour.
pub(crate) const KEY_FIELD_COLOR: u32 = 4;
/// [`BadfKeyTable::fields`]: a key changes the layer's concave colour.
pub(crate) const KEY_FIELD_CONCAVE: u32 = 8;
/// [`BadfKeyTable::fields`]: a key changes the layer's shape slope or offset.
pub(crate) const KEY_FIELD_SHAPE: u32 = 16;

const _: () = assert!(
    MAX_LAYERS.is_multiple_of(4),
    "fields packs four layers a vec4"
);

/// The uniform buffer bound at `@binding(1)` by materials without keys: a zeroed
/// [`BadfKeyTable`], never read.
pub(crate) const NO_KEY_TABLE: Handle<ShaderBuffer> =
    uuid_handle!("9a3c52d0-1f1e-4c55-8d0e-5b8f2a7c6e31");

/// A keyed material's key table at `@binding(1)` (`BadfKeyTable` in `keys.wgsl`): a uniform
/// of fixed size, 10 272 bytes.
#[derive(Clone, Debug, PartialEq, ShaderType)]
pub(crate) struct BadfKeyTable {
    /// xyz: the frame's main light (+Z of the frame) in its space; w: 1 if that is view space.
    pub main_light: Vec4,
    /// Number of keys, `≤ MAX_KEYS`.
    pub count: u32,
    /// The key source's code (its discriminant).
    pub source: u32,
    /// Bit i set when some key gives layer i a value of its own.
    pub keyed_layers: u32,
    /// Per layer (layer i at `fields[i / 4][i % 4]`), which of its values some key changes:
    /// [`KEY_FIELD_LIGHT`], [`KEY_FIELD_PROFILE`], [`KEY_FIELD_COLOR`],
    /// [`KEY_FIELD_CONCAVE`], [`KEY_FIELD_SHAPE`]. The shader blends only those (the others
    /// are the base layer's, exactly what blending equal values would give).
    pub fields: [UVec4; MAX_LAYERS / 4],
    /// Layer i at entry e is `layers[e * MAX_LAYERS + i]` (the first `count * MAX_LAYERS`
    /// entries; the rest are zero). Entry e is key direction e, or, with a `Depth` axis, key
    /// direction e % K at axis key e / K (K the number of key directions, at least 1:
    /// [`Keys::grid_layer`]).
    pub layers: [KeyLayerUniform; MAX_KEYS * MAX_LAYERS],
    /// A `Depth` axis: (1, its number of keys M, the number of key directions K (0: none), 0);
    /// zero without one (the others are blended per draw, not from this table).
    pub axis: UVec4,
    /// A `Depth` axis: (near, far, 1 / ln(far / near), 0), world units.
    pub axis_range: Vec4,
    /// A `Depth` axis: its keys' positions s_m ∈ [0, 1], key m at `axis_at[m / 4][m % 4]`.
    pub axis_at: [Vec4; 2],
}

impl Default for BadfKeyTable {
    fn default() -> Self {
        Self {
            main_light: Vec4::ZERO,
            count: 0,
            source: 0,
            keyed_layers: 0,
            fields: [UVec4::ZERO; MAX_LAYERS / 4],
            layers: [KeyLayerUniform::default(); MAX_KEYS * MAX_LAYERS],
            axis: UVec4::ZERO,
            axis_range: Vec4::ZERO,
            axis_at: [Vec4::ZERO; 2],
        }
    }
}

impl BadfKeyTable {
    /// The table as a uniform buffer asset (render world only; [`NO_KEY_TABLE`] is one).
    pub fn buffer(&self) -> ShaderBuffer {
        let mut buffer = ShaderBuffer::from(self.clone());
        buffer.buffer_description.usage = BufferUsages::UNIFORM | BufferUsages::COPY_DST;
        buffer.asset_usage = RenderAssetUsages::RENDER_WORLD;
        buffer
    }
}

/// One layer's values as a key holds them.
fn entry(at: &Layer, frame: &IlluminationFrame) -> KeyLayerUniform {
    let (light, _) = eval_space_light(at, frame);
    let p = sanitize_profile(at.profile);
    let shape = sanitize_shape(at.effective_shape());
    KeyLayerUniform {
        light: light.as_vec3().extend(0.0),
        profile: Vec4::new(p.offset as f32, p.fall_off as f32, p.cut_off as f32, 0.0),
        color: rgba(shape.convex.to_array()),
        concave: rgba(shape.concave.to_array()),
        shape: Vec4::new(shape.slope as f32, shape.offset as f32, 0.0, 0.0),
    }
}

/// Prepares `keys` of `badf` under `frame` for the GPU; like [`super::prepare`], sanitises
/// instead of trusting (at most `MAX_KEYS` keys and `MAX_LAYERS` layers).
pub(crate) fn prepare_keys(badf: &Badf, keys: &Keys, frame: &IlluminationFrame) -> BadfKeyTable {
    let depth = keys.depth_axis();
    let (k_count, m_count) = match depth {
        Some(axis) => (keys.keys.len().max(1), axis.keys.len()),
        None => (keys.keys.len(), 1),
    };
    let count = (k_count * m_count).min(MAX_KEYS);
    let main = frame.to_space(bevy::math::DVec3::Z).as_vec3();
    let mut table = BadfKeyTable {
        main_light: main.extend(f32::from(u8::from(frame.space == FrameSpace::View))),
        count: count as u32,
        source: keys.source as u32,
        ..Default::default()
    };
    if let Some(axis) = depth
        && let AxisSource::Depth { near, far } = axis.source
    {
        table.axis = UVec4::new(
            axis.source.code(),
            m_count.min(MAX_KEYS) as u32,
            keys.keys.len().min(MAX_KEYS) as u32,
            0,
        );
        table.axis_range = Vec4::new(
            near as f32,
            far as f32,
            (1.0 / (far / near).ln()) as f32,
            0.0,
        );
        for (m, key) in axis.keys.iter().take(MAX_KEYS).enumerate() {
            table.axis_at[m / 4][m % 4] = key.at as f32;
        }
    }
    let fields = key_fields(badf, keys, frame);
    for (i, base) in badf.layers.iter().take(MAX_LAYERS).enumerate() {
        for e in 0..count {
            let (k, m) = (e % k_count, e / k_count);
            table.layers[e * MAX_LAYERS + i] = entry(&keys.grid_layer(k, m, i, base), frame);
        }
        table.fields[i / 4][i % 4] = fields[i];
        if fields[i] != 0 {
            table.keyed_layers |= 1 << i;
        }
    }
    table
}

/// Per layer of `badf` (at most `MAX_LAYERS`), which of its values some key of `keys` changes
/// under `frame` ([`KEY_FIELD_LIGHT`] …, as [`BadfKeyTable::fields`] holds them): the values
/// a blend of the keys can move. The others are the base layer's at every ω.
pub(crate) fn key_fields(badf: &Badf, keys: &Keys, frame: &IlluminationFrame) -> [u32; MAX_LAYERS] {
    let mut out = [0; MAX_LAYERS];
    for (i, base) in badf.layers.iter().take(MAX_LAYERS).enumerate() {
        let unkeyed = entry(base, frame);
        let axis_keys = keys.axis.as_ref().map_or(1, |a| a.keys.len());
        let grid = (0..axis_keys).flat_map(|m| (0..keys.keys.len().max(1)).map(move |k| (k, m)));
        for (k, m) in grid {
            let e = entry(&keys.grid_layer(k, m, i, base), frame);
            for (bit, changed) in [
                (KEY_FIELD_LIGHT, e.light != unkeyed.light),
                (KEY_FIELD_PROFILE, e.profile != unkeyed.profile),
                (KEY_FIELD_COLOR, e.color != unkeyed.color),
                (KEY_FIELD_CONCAVE, e.concave != unkeyed.concave),
                (KEY_FIELD_SHAPE, e.shape != unkeyed.shape),
            ] {
                if changed {
                    out[i] |= bit;
                }
            }
        }
    }
    out
}
