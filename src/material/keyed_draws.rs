//! Keyed layers once per view × draw. For a key source constant over a draw (`LightInView`,
//! `ViewInWorld`, `ViewInObject`), ω is the same for every pixel of a draw in one view, so the
//! keyed layers (Eq. 9) are blended here, on the CPU, once per frame for each view and each
//! entity with such a material — the f64 reference's own blend ([`Keys::interpolate`]) at the
//! weights of ω ([`KeyWeights::eval`]) — and the fragment reads the blended values from the
//! entity's keyed slot in the scene table instead of blending per pixel.
//!
//! An entity's slot holds one entry per view ([`KEYED_VIEWS`]): the view's rotation (as the
//! view uniform holds it, bit for bit, which is how the vertex stage finds its entry) and the
//! prepared values of each layer. An entry is written only when its ω changed. Per-pixel sources
//! keep the per-fragment blend.

use std::sync::Arc;

use bevy::math::{DQuat, DVec3};
use bevy::mesh::MeshTag;
use bevy::platform::collections::{HashMap, HashSet};
use bevy::prelude::*;

use super::BadfMaterial;
use super::keyed::KeySetId;
use super::uniform::prepare_layer;
use crate::keys::{KeyWeights, key_direction};
use crate::model::{EvalContext, FrameSpace, IlluminationFrame, MAX_LAYERS};
use crate::scene_table::{
    DRAW_TAG, DrawSlots, ENTITY_FRAME_TEXELS, EntityFrameTexels, KEYED_CAPACITY,
    KEYED_ENTRY_TEXELS, KEYED_LAYER_TEXELS, KEYED_TEXELS, KEYED_VIEWS, KeyedDrawTexels,
    SharedSlots,
};

/// The solved key sets' weights in f64, for the CPU blend of per-draw keys (the same solves
/// as [`super::KeyWeightImages`]).
#[derive(Resource, Clone, Debug, Default)]
pub struct SolvedKeyWeights(pub HashMap<KeySetId, Arc<KeyWeights>>);

/// The materials whose keys have a source constant over a draw (kept from the asset events),
/// each with a count of its changes: the entities drawn with them get keyed slots, whose
/// entries are written again when the count moves.
#[derive(Resource, Clone, Debug, Default)]
pub struct PerDrawKeyedMaterials(pub HashMap<AssetId<BadfMaterial>, u64>);

impl PerDrawKeyedMaterials {
    /// Notes that `id` was added or changed, and whether it now has per-draw keys.
    pub(crate) fn update(&mut self, id: AssetId<BadfMaterial>, keyed_per_draw: bool) {
        if keyed_per_draw {
            *self.0.entry(id).or_default() += 1;
        } else {
            self.0.remove(&id);
        }
    }
}

/// A view the keyed layers are blended for: its rotation (f64, for ω) and the up and back axes
/// of its `world_from_view` (f32, bit for bit as the vertex stage compares them).
#[derive(Clone, Copy, Debug)]
struct KeyView {
    rotation: DQuat,
    up: Vec3,
    back: Vec3,
}

/// Which entity holds which keyed slot, and what each entry was last written for (a resource
/// of [`BadfMaterialPlugin`](super::BadfMaterialPlugin)).
#[derive(Resource, Debug)]
pub struct KeyedSlots {
    slots: SharedSlots<Entity, ()>,
    /// Entity → its slot and, per entry, the (view axes, ω, material) bit patterns it holds.
    entities: HashMap<Entity, (u32, [Option<EntryKey>; KEYED_VIEWS])>,
    warned: HashSet<Entity>,
    warned_views: bool,
}

/// What an entry was written for: the view's axes, ω (bit patterns), and the material with its
/// change count.
type EntryKey = ([u32; 6], [u64; 3], (AssetId<BadfMaterial>, u64));

impl Default for KeyedSlots {
    fn default() -> Self {
        Self {
            slots: SharedSlots::new(KEYED_CAPACITY, KEYED_TEXELS),
            entities: HashMap::default(),
            warned: HashSet::default(),
            warned_views: false,
        }
    }
}

impl KeyedSlots {
    /// The keyed slot `entity` draws with, if any (`0 ..` [`KEYED_CAPACITY`]).
    pub fn slot(&self, entity: Entity) -> Option<u32> {
        self.entities.get(&entity).map(|e| e.0)
    }

    /// How many entities have a keyed slot.
    pub fn len(&self) -> usize {
        self.entities.len()
    }

    /// Whether no entity has a keyed slot.
    pub fn is_empty(&self) -> bool {
        self.entities.is_empty()
    }

    /// `entity`'s slot, a new one if it has none (its draw row then carries it); `None` when
    /// every slot is taken (one warning).
    fn take(
        &mut self,
        entity: Entity,
        texels: &mut Vec<Vec4>,
        draw_slots: &mut DrawSlots,
    ) -> Option<u32> {
        if let Some(slot) = self.slot(entity) {
            return Some(slot);
        }
        let Some((slot, _)) = self.slots.acquire(entity, || (), texels) else {
            if self.warned.insert(entity) {
                warn!(
                    "{entity}: more than {KEYED_CAPACITY} entities with per-draw keys; it draws \
                     its material's base layers"
                );
            }
            return None;
        };
        self.entities.insert(entity, (slot, [None; KEYED_VIEWS]));
        draw_slots.set_keyed(entity, Some(slot));
        Some(slot)
    }

    /// Frees the slots of the entities not in `seen` (despawned, or no longer on a per-draw
    /// keyed material), zeroing their texels; whether one was freed.
    fn release_unseen(
        &mut self,
        seen: &HashSet<Entity>,
        texels: &mut [Vec4],
        draw_slots: &mut DrawSlots,
    ) -> bool {
        let gone: Vec<Entity> = self
            .entities
            .keys()
            .filter(|e| !seen.contains(*e))
            .copied()
            .collect();
        for entity in &gone {
            if let Some((slot, _)) = self.entities.remove(entity) {
                texels[self.slots.texel_range(slot)].fill(Vec4::ZERO);
                self.slots.unuse(slot);
                draw_slots.set_keyed(*entity, None);
            }
        }
        !gone.is_empty()
    }
}

/// The texels of one entry: the view's axes (w = 1: written), then per layer its light,
/// profile constants (γ = −1 for the hard step), colours and shape.
fn entry_texels(
    view: &KeyView,
    layers: &[crate::model::Layer],
    material: &BadfMaterial,
) -> Vec<Vec4> {
    let mut texels = vec![Vec4::ZERO; KEYED_ENTRY_TEXELS];
    texels[0] = view.back.extend(1.0);
    texels[1] = view.up.extend(0.0);
    for (i, layer) in layers.iter().take(MAX_LAYERS).enumerate() {
        let u = prepare_layer(layer, &material.frame);
        let at = 2 + i * KEYED_LAYER_TEXELS;
        let gamma = if u.mode.w != 0 { -1.0 } else { u.profile.w };
        texels[at] = u.light;
        texels[at + 1] = u.profile.truncate().extend(gamma);
        texels[at + 2] = u.color;
        texels[at + 3] = u.concave;
        texels[at + 4] = u.shape;
    }
    texels
}

/// The frame in entity frame slot `slot` of the published texels (`frame::entity_frame_row`,
/// as the GPU reads it), if it is written.
fn entity_frame(texels: &[Vec4], slot: u32) -> Option<IlluminationFrame> {
    let at = slot as usize * ENTITY_FRAME_TEXELS;
    let row = texels.get(at..at + ENTITY_FRAME_TEXELS)?;
    if row[1].y != 1.0 {
        return None;
    }
    let q = Quat::from_vec4(row[0]).as_dquat();
    Some(if row[1].x == FrameSpace::View as u32 as f32 {
        IlluminationFrame::view(q)
    } else {
        IlluminationFrame::world(q)
    })
}

/// The views keyed layers are blended for: the active 3D cameras, by their order.
fn key_views(cameras: &Query<(Entity, &Camera, &GlobalTransform), With<Camera3d>>) -> Vec<KeyView> {
    let mut list: Vec<_> = cameras
        .iter()
        .filter(|(_, c, _)| c.is_active)
        .map(|(e, c, t)| (c.order, e, t))
        .collect();
    list.sort_by_key(|(order, e, _)| (*order, *e));
    list.into_iter()
        .map(|(_, _, t)| {
            let m = t.to_matrix();
            KeyView {
                rotation: t.rotation().as_dquat(),
                up: m.y_axis.truncate(),
                back: m.z_axis.truncate(),
            }
        })
        .collect()
}

/// One entity's keyed draw: its material, its key weights, the frame its keys read and its
/// rotation.
struct KeyedDraw<'a> {
    /// The material, its change count, and it.
    material: (AssetId<BadfMaterial>, u64, &'a BadfMaterial),
    weights: &'a KeyWeights,
    frame: IlluminationFrame,
    object: DQuat,
}

impl KeyedDraw<'_> {
    /// Writes the slot's header (how many views) and the entries of `views` into the slot's
    /// `texels` where their ω (or view, or material) changed since `held` says they were
    /// written, and zeroes the entries past the views; whether a texel was written.
    fn write_entries(
        &self,
        views: &[KeyView],
        held: &mut [Option<EntryKey>; KEYED_VIEWS],
        texels: &mut [Vec4],
    ) -> bool {
        let (id, generation, m) = self.material;
        let header = Vec4::new(views.len().min(KEYED_VIEWS) as f32, 0.0, 0.0, 0.0);
        let mut written = texels[0] != header;
        texels[0] = header;
        for (e, held) in held.iter_mut().enumerate() {
            let at = 1 + e * KEYED_ENTRY_TEXELS;
            let entry = &mut texels[at..at + KEYED_ENTRY_TEXELS];
            let Some(view) = views.get(e) else {
                if held.take().is_some() {
                    entry.fill(Vec4::ZERO);
                    written = true;
                }
                continue;
            };
            let ctx = EvalContext {
                frame: self.frame,
                world_from_view: view.rotation,
            };
            let omega = key_direction(m.keys.source, DVec3::Z, &ctx, self.object);
            let [up, back] = [view.up, view.back].map(|a| a.to_array().map(f32::to_bits));
            let key = (
                [up[0], up[1], up[2], back[0], back[1], back[2]],
                omega.to_array().map(f64::to_bits),
                (id, generation),
            );
            if *held == Some(key) {
                continue;
            }
            let blended = m.keys.interpolate(&m.badf, &self.weights.eval(omega));
            entry.copy_from_slice(&entry_texels(view, &blended.layers, m));
            *held = Some(key);
            written = true;
        }
        written
    }
}

/// Blends the keyed layers of every entity drawn with a per-draw keyed material, once per
/// view ([`KeyedDrawTexels`], marked changed when an entry was written), and gives each such
/// entity its keyed slot (which its draw row carries, [`DrawSlots`]). Runs only while such
/// materials or slots exist. An entity whose material's weights are not solved yet draws its
/// base values, as before; past [`KEYED_CAPACITY`] entities, or [`KEYED_VIEWS`] views, the
/// others draw their base values (one warning).
#[allow(clippy::too_many_arguments)]
pub fn publish_keyed_draws(
    cameras: Query<(Entity, &Camera, &GlobalTransform), With<Camera3d>>,
    draws: Query<(
        Entity,
        &MeshMaterial3d<BadfMaterial>,
        &GlobalTransform,
        Option<&MeshTag>,
    )>,
    keyed: Res<PerDrawKeyedMaterials>,
    materials: Res<Assets<BadfMaterial>>,
    weights: Res<SolvedKeyWeights>,
    frames: Res<EntityFrameTexels>,
    mut slots: ResMut<KeyedSlots>,
    mut draw_slots: ResMut<DrawSlots>,
    mut published: ResMut<KeyedDrawTexels>,
) {
    if keyed.0.is_empty() && slots.is_empty() {
        return;
    }
    let texels = &mut published.bypass_change_detection().0;
    let mut written = false;
    let mut views = key_views(&cameras);
    if views.len() > KEYED_VIEWS {
        if !slots.warned_views {
            slots.warned_views = true;
            warn!(
                "{} active 3D cameras: keyed layers are blended for the first {KEYED_VIEWS} (by \
                 order); the others draw keyed materials with their base layers",
                views.len()
            );
        }
        views.truncate(KEYED_VIEWS);
    }
    let mut seen = HashSet::new();
    for (entity, material, transform, tag) in &draws {
        let id = material.id();
        let Some(&generation) = keyed.0.get(&id) else {
            continue;
        };
        if tag.is_some_and(|t| t.0 & DRAW_TAG == 0) {
            continue;
        }
        let Some(m) = materials.get(id) else {
            continue;
        };
        let Some(w) = KeySetId::of(&m.keys).and_then(|set| weights.0.get(&set)) else {
            continue;
        };
        let Some(slot) = slots.take(entity, texels, &mut draw_slots) else {
            continue;
        };
        seen.insert(entity);
        let frame = draw_slots
            .frame(entity)
            .and_then(|slot| entity_frame(&frames.0, slot))
            .unwrap_or(m.frame);
        let draw = KeyedDraw {
            material: (id, generation, m),
            weights: w,
            frame,
            object: transform.rotation().as_dquat(),
        };
        let range = slots.slots.texel_range(slot);
        let held = &mut slots.entities.get_mut(&entity).expect("slot taken above").1;
        written |= draw.write_entries(&views, held, &mut texels[range]);
    }
    written |= slots.release_unseen(&seen, texels, &mut draw_slots);
    if written {
        published.set_changed();
    }
}
