//! The key table of a keyed material: each layer's values at each key direction, ready for the
//! GPU, in a data texture made only for materials with keys (a material without keys has none:
//! its slot binds Bevy's 1×1 fallback texture, which its shader never reads).

use bevy::math::Vec4;
use bevy::prelude::*;

use super::BadfMaterial;
use super::data_texture::{data_image, texel_values};
use super::uniform::{eval_space_light, rgba, sanitize_profile, sanitize_shape};
use crate::model::{Badf, FrameSpace, IlluminationFrame, Keys, LayerKey, MAX_KEYS, MAX_LAYERS};

/// One layer's values at one key on the GPU (80 bytes): the light in the layer's evaluation
/// space (the frame applied, as for the base layer) and the raw (τ, f, c), from which the
/// shader derives the profile constants after blending (Eq. 9 blends τ, f, c, not β, γ).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KeyLayerUniform {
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

/// A keyed material's key table at `@binding(1)` (read by `keys.wgsl`), as texels
/// ([`BadfKeyTable::texels`]): 0 the main light, 1 (count, source, keyed layers, 0), then
/// five texels per layer per key.
#[derive(Clone, Debug, PartialEq)]
pub struct BadfKeyTable {
    /// xyz: the frame's main light (+Z of the frame) in its space; w: 1 if that is view space.
    pub main_light: Vec4,
    /// Number of keys, `≤ MAX_KEYS`.
    pub count: u32,
    /// The key source's code (its discriminant).
    pub source: u32,
    /// Bit i set when some key gives layer i a value of its own.
    pub keyed_layers: u32,
    /// Layer i at key k is `layers[k * MAX_LAYERS + i]` (`count * MAX_LAYERS` entries).
    pub layers: Vec<KeyLayerUniform>,
}

impl BadfKeyTable {
    /// The table's texels: the main light; (count, source, keyed layers, 0) as whole numbers
    /// (exact in `f32`: the mask is below 2¹⁶); then layer i at key k at texels
    /// `2 + 5 (k · MAX_LAYERS + i) ..`: light, profile, colour, concave colour, shape.
    pub fn texels(&self) -> Vec<Vec4> {
        let mut out = vec![
            self.main_light,
            Vec4::new(
                self.count as f32,
                self.source as f32,
                self.keyed_layers as f32,
                0.0,
            ),
        ];
        for l in &self.layers {
            out.extend([l.light, l.profile, l.color, l.concave, l.shape]);
        }
        out
    }
}

/// Prepares `keys` of `badf` under `frame` for the GPU; like [`super::prepare`], sanitises
/// instead of trusting (at most `MAX_KEYS` keys and `MAX_LAYERS` layers).
pub fn prepare_keys(badf: &Badf, keys: &Keys, frame: &IlluminationFrame) -> BadfKeyTable {
    let count = keys.keys.len().min(MAX_KEYS);
    let main = frame.to_space(bevy::math::DVec3::Z).as_vec3();
    let mut table = BadfKeyTable {
        main_light: main.extend(f32::from(u8::from(frame.space == FrameSpace::View))),
        count: count as u32,
        source: keys.source as u32,
        keyed_layers: 0,
        layers: vec![KeyLayerUniform::default(); count * MAX_LAYERS],
    };
    for (k, key) in keys.keys.iter().take(count).enumerate() {
        for (i, base) in badf.layers.iter().take(MAX_LAYERS).enumerate() {
            if key.layers.get(i).is_some_and(|l| *l != LayerKey::default()) {
                table.keyed_layers |= 1 << i;
            }
            let at = key.layer(i, base);
            let (light, _) = eval_space_light(&at, frame);
            let p = sanitize_profile(at.profile);
            let shape = sanitize_shape(at.effective_shape());
            table.layers[k * MAX_LAYERS + i] = KeyLayerUniform {
                light: light.as_vec3().extend(0.0),
                profile: Vec4::new(p.offset as f32, p.fall_off as f32, p.cut_off as f32, 0.0),
                color: rgba(shape.convex.to_array()),
                concave: rgba(shape.concave.to_array()),
                shape: Vec4::new(shape.slope as f32, shape.offset as f32, 0.0, 0.0),
            };
        }
    }
    table
}

/// Gives every added or changed keyed material the key table of its BADF, keys and frame, and
/// none to the others. A table of the same size is rewritten in place (the GPU texture stays;
/// nothing is written when the values are the same); a new size gets a new texture. Reads only this frame's material asset events. A
/// [`BadfMaterialPlugin`](super::BadfMaterialPlugin) system, public for custom schedules.
pub fn update_key_tables(
    mut events: MessageReader<AssetEvent<BadfMaterial>>,
    mut materials: ResMut<Assets<BadfMaterial>>,
    mut images: ResMut<Assets<Image>>,
) {
    for event in events.read() {
        let (AssetEvent::Added { id } | AssetEvent::Modified { id }) = *event else {
            continue;
        };
        let Some(m) = materials.get(id) else {
            continue;
        };
        if m.keys.is_empty() {
            if m.key_table.is_some()
                && let Some(mut m) = materials.get_mut(id)
            {
                m.key_table = None;
            }
            continue;
        }
        let values = texel_values(&prepare_keys(&m.badf, &m.keys, &m.frame).texels());
        let mut table = data_image(&values, true);
        let current = m
            .key_table
            .as_ref()
            .and_then(|h| images.get(h))
            .and_then(|i| i.data.as_ref());
        match current {
            Some(data) if Some(data) == table.data.as_ref() => {}
            Some(data) if data.len() == table.data.as_ref().map_or(0, Vec::len) => {
                let handle = m.key_table.clone().expect("a current table");
                if let Some(mut image) = images.get_mut(&handle) {
                    image.data = table.data.take();
                }
            }
            _ => {
                let handle = images.add(table);
                if let Some(mut m) = materials.get_mut(id) {
                    m.key_table = Some(handle);
                }
            }
        }
    }
}
