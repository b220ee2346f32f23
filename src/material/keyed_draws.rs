//! Keyed layers once per view × draw. For a key source constant over a draw (`LightInView`,
//! `ViewInWorld`, `ViewInObject`), ω is the same for every pixel of a draw in one view, so the
//! keyed layers (Eq. 9) are blended here, on the CPU, once per frame for each view and each
//! entity with such keys — its own ([`BadfKeys`](super::BadfKeys)) or its material's — by the
//! f64 reference's own blend ([`Keys::blend`]) at the weights of ω ([`KeyWeights::eval`]) and,
//! for a `Time` or `Value` axis, at the axis' weights of this frame's s, and the fragment reads
//! the blended values from the entity's keyed slot in the scene table instead of blending per
//! pixel. For [`KeySource::Proximity`] ω is the direction to the entity's target
//! ([`crate::keys::proximity`]), found here each frame.
//!
//! An entity's slot holds a header (how many views, and which values of each layer its keys
//! change) and one entry per view ([`KEYED_VIEWS`]): the view's rotation (as the view uniform
//! holds it, bit for bit, which is how the vertex stage finds its entry) and the prepared
//! values of each layer — or, for a material with a `Depth` axis and per-draw key directions,
//! those directions' weights, which the fragment's per-pixel blend along the axis takes
//! (`keyed_texels.rs`). An entry is written only when its ω, s or look changed. A material's
//! per-pixel keys keep the per-fragment blend.

use std::sync::Arc;

use bevy::math::{DQuat, DVec3};
use bevy::mesh::MeshTag;
use bevy::platform::collections::{HashMap, HashSet};
use bevy::prelude::*;

use super::BadfMaterial;
use super::entity_keys::{BadfEntityKeysCompiled, EntityKeySets};
use super::key_table::key_fields;
use super::keyed::KeySetId;
use super::keyed_slots::{KeyedEntity, KeyedSlots, LookKey};
use super::keyed_texels::{entry_texels, weight_texels};
use crate::keys::proximity::proximity_vector;
use crate::keys::{
    BadfProximity, BadfProximityTarget, BadfValue, KeyObject, KeyWeights, key_direction,
};
use crate::model::{
    AxisSource, Badf, EvalContext, FrameSpace, IlluminationFrame, KeySource, Keys, axis_weights,
};
use crate::scene_table::{
    DRAW_TAG, DrawSlots, ENTITY_FRAME_TEXELS, EntityFrameTexels, KEYED_ENTRY_TEXELS, KEYED_VIEWS,
    KeyedDrawTexels,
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
pub(super) struct KeyView {
    pub(super) rotation: DQuat,
    pub(super) up: Vec3,
    pub(super) back: Vec3,
}

/// A slot header's fields: which values of each layer `keys` change ([`key_fields`]), 5 bits a
/// layer, four layers a component — (views + 8 × layers 0–3, layers 4–7, 8–11, 12–15), views
/// added by the caller. Each component is below 2²³, so exact as an `f32`.
fn header_fields(badf: &Badf, keys: &Keys, frame: &IlluminationFrame) -> [f32; 4] {
    let fields = key_fields(badf, keys, frame);
    std::array::from_fn(|c| {
        let packed = (0..4).fold(0u32, |acc, j| acc | fields[c * 4 + j] << (5 * j));
        (if c == 0 { packed << 3 } else { packed }) as f32
    })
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

/// The views keyed layers are blended for: the active 3D cameras, by their order, at most
/// [`KEYED_VIEWS`] (one warning when there are more).
fn key_views(
    cameras: &Query<(Entity, &Camera, &GlobalTransform), With<Camera3d>>,
    slots: &mut KeyedSlots,
) -> Vec<KeyView> {
    let mut list: Vec<_> = cameras
        .iter()
        .filter(|(_, c, _)| c.is_active)
        .map(|(e, c, t)| (c.order, e, t))
        .collect();
    if list.len() > KEYED_VIEWS && !slots.warned_views {
        slots.warned_views = true;
        warn!(
            "{} active 3D cameras: keyed layers are blended for the first {KEYED_VIEWS} (by \
             order); the others draw keyed looks with their base layers",
            list.len()
        );
    }
    list.sort_by_key(|(order, e, _)| (*order, *e));
    list.into_iter()
        .take(KEYED_VIEWS)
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

/// One entity's keyed draw: its material, its keys (its own or the material's) and their
/// weights, the frame its keys read and its rotation.
struct KeyedDraw<'a> {
    material: &'a BadfMaterial,
    keys: &'a Keys,
    look: LookKey,
    weights: &'a KeyWeights,
    frame: IlluminationFrame,
    object: KeyObject,
    /// s on the keys' axis (NaN without one, or without an input: the first key).
    s: f64,
}

impl KeyedDraw<'_> {
    /// Writes the slot's header (how many views, which values the keys change) and the
    /// entries of `views` into the slot's `texels` where their ω (or view, or look) changed
    /// since `slot` says they were written, and zeroes the entries past the views; whether a
    /// texel was written.
    fn write_entries(
        &self,
        views: &[KeyView],
        slot: &mut KeyedEntity,
        texels: &mut [Vec4],
    ) -> bool {
        let m = self.material;
        let fields = match slot.fields {
            Some((look, fields)) if look == self.look => fields,
            _ => {
                let fields = header_fields(&m.badf, self.keys, &m.frame);
                slot.fields = Some((self.look, fields));
                fields
            }
        };
        let mut header = Vec4::from_array(fields);
        header.x += views.len().min(KEYED_VIEWS) as f32;
        let mut written = texels[0] != header;
        texels[0] = header;
        for (e, held) in slot.held.iter_mut().enumerate() {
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
            let omega = key_direction(self.keys.source, DVec3::Z, &ctx, self.object);
            let [up, back] = [view.up, view.back].map(|a| a.to_array().map(f32::to_bits));
            let key = (
                [up[0], up[1], up[2], back[0], back[1], back[2]],
                omega.to_array().map(f64::to_bits),
                self.s.to_bits(),
                self.look,
            );
            if *held == Some(key) {
                continue;
            }
            let w = self.weights.eval(omega);
            match &self.keys.axis {
                // Per pixel along the axis: the entry holds the directions' weights, and the
                // fragment blends the material's key table with them (keys.wgsl).
                Some(axis) if axis.source.per_pixel() => {
                    entry.copy_from_slice(&weight_texels(view, &w));
                }
                axis => {
                    let a = axis
                        .as_ref()
                        .map_or_else(Vec::new, |a| axis_weights(&a.positions(), self.s));
                    let blended = self.keys.blend(&m.badf, &w, &a);
                    entry.copy_from_slice(&entry_texels(view, &blended.layers, m));
                }
            }
            *held = Some(key);
            written = true;
        }
        written
    }
}

/// What a BADF draw is read with: its entity, material, transform, draw tag, named
/// proximity target and value for a `Value` axis.
type DrawItem = (
    Entity,
    &'static MeshMaterial3d<BadfMaterial>,
    &'static GlobalTransform,
    Option<&'static MeshTag>,
    (
        Option<&'static BadfProximityTarget>,
        Option<&'static BadfValue>,
    ),
);

/// s on the per-draw axis of `keys` for `entity` (NaN without an axis or an input: the first
/// key): the clock for `Time` (`seconds`), its [`BadfValue`] for `Value` (one warning, through
/// `warned`, the first time an entity has none or a value that is not finite).
fn axis_s(
    keys: &Keys,
    entity: Entity,
    (seconds, value): (f64, Option<&BadfValue>),
    warned: &mut HashSet<Entity>,
) -> f64 {
    let Some(axis) = &keys.axis else {
        return f64::NAN;
    };
    let input = match axis.source {
        AxisSource::Time { .. } => Some(seconds),
        AxisSource::Value => {
            let v = value.map(|v| f64::from(v.0)).filter(|v| v.is_finite());
            if v.is_none() && warned.insert(entity) {
                warn!(
                    "{entity}'s look is keyed along a Value axis, and it has no finite BadfValue \
                     ({value:?}): it draws the axis' first key until it has one"
                );
            }
            v
        }
        // Per pixel: not blended here.
        AxisSource::Depth { .. } => None,
    };
    input.and_then(|x| axis.source.s(x)).unwrap_or(f64::NAN)
}

/// The entities marked as proximity targets, with their transforms.
type ProximityTargets<'w, 's> =
    Query<'w, 's, (Entity, &'static GlobalTransform), With<BadfProximity>>;

/// Entity `entity` (with its transform and named target) as keys of `source` read it: its
/// rotation and, for [`KeySource::Proximity`], the vector to its target (one warning, through
/// `warned`, the first time an object has none).
fn key_object(
    (entity, transform, named): (Entity, &GlobalTransform, Option<&BadfProximityTarget>),
    source: KeySource,
    (marked, positions): (&ProximityTargets, &Query<&GlobalTransform>),
    warned: &mut bool,
) -> KeyObject {
    let mut object = KeyObject::from(transform.rotation().as_dquat());
    if source != KeySource::Proximity {
        return object;
    }
    object.to_target = proximity_vector(
        entity,
        transform.translation().as_dvec3(),
        named.map(|t| t.0),
        |e| positions.get(e).ok().map(|t| t.translation().as_dvec3()),
        marked.iter().map(|(e, t)| (e, t.translation().as_dvec3())),
    );
    if object.to_target.is_none() && !*warned {
        *warned = true;
        warn!(
            "{entity}'s keys follow its proximity target, and it has none (no entity marked \
             BadfProximity, or its BadfProximityTarget is gone): its key direction is its front \
             (+Z) until one appears"
        );
    }
    object
}

/// Blends the keyed layers of every entity with per-draw keys — its own valid
/// [`BadfKeys`](super::BadfKeys) ([`EntityKeySets`]), else its material's where they have a
/// per-draw source — once per view ([`KeyedDrawTexels`], marked changed when an entry was
/// written), and gives each such entity its keyed slot (which its draw row carries,
/// [`DrawSlots`]). Runs only while such keys or slots exist. An entity whose keys' weights are
/// not solved yet draws its material's base values; past [`KEYED_CAPACITY`] entities, or
/// [`KEYED_VIEWS`] views, the others draw their base values (one warning). The first entity
/// with keys of its own on a material without per-draw keys turns
/// [`BadfEntityKeysCompiled`] on.
#[allow(clippy::too_many_arguments)]
pub fn publish_keyed_draws(
    cameras: Query<(Entity, &Camera, &GlobalTransform), With<Camera3d>>,
    (draws, time): (Query<DrawItem>, Option<Res<Time>>),
    (marked, positions): (ProximityTargets, Query<&GlobalTransform>),
    (keyed, own): (Res<PerDrawKeyedMaterials>, Res<EntityKeySets>),
    materials: Res<Assets<BadfMaterial>>,
    weights: Res<SolvedKeyWeights>,
    frames: Res<EntityFrameTexels>,
    mut slots: ResMut<KeyedSlots>,
    (mut draw_slots, mut compiled): (ResMut<DrawSlots>, ResMut<BadfEntityKeysCompiled>),
    mut published: ResMut<KeyedDrawTexels>,
) {
    if keyed.0.is_empty() && own.is_empty() && slots.is_empty() {
        return;
    }
    let texels = &mut published.bypass_change_detection().0;
    let mut written = false;
    let views = key_views(&cameras, &mut slots);
    let mut seen = HashSet::new();
    // An app without Bevy's TimePlugin: the clock stays at 0 s.
    let seconds = time.map_or(0.0, |t| t.elapsed_secs_f64());
    for (entity, material, transform, tag, (named, value)) in &draws {
        let id = material.id();
        let checked = own.checked(entity);
        let generation = keyed.0.get(&id).copied();
        if (checked.is_none() && generation.is_none()) || tag.is_some_and(|t| t.0 & DRAW_TAG == 0) {
            continue;
        }
        let Some(m) = materials.get(id) else {
            continue;
        };
        let (keys, set, look) = match checked {
            Some(c) => (&c.keys, Some(c.set.clone()), (id, 0, c.generation)),
            None => (
                &m.keys,
                KeySetId::of(&m.keys),
                (id, generation.unwrap_or(0), 0),
            ),
        };
        let Some(w) = set.and_then(|set| weights.0.get(&set)) else {
            continue;
        };
        let Some(slot) = slots.take(entity, texels, &mut draw_slots) else {
            continue;
        };
        seen.insert(entity);
        if generation.is_none() && !compiled.0 {
            compiled.0 = true;
        }
        let frame = draw_slots
            .frame(entity)
            .and_then(|slot| entity_frame(&frames.0, slot))
            .unwrap_or(m.frame);
        let object = key_object(
            (entity, transform, named),
            keys.source,
            (&marked, &positions),
            &mut slots.warned_targets,
        );
        let s = axis_s(keys, entity, (seconds, value), &mut slots.warned_values);
        let draw = KeyedDraw {
            material: m,
            keys,
            look,
            weights: w,
            frame,
            object,
            s,
        };
        let range = slots.slots.texel_range(slot);
        let entry = slots.entities.get_mut(&entity).expect("slot taken above");
        written |= draw.write_entries(&views, entry, &mut texels[range]);
    }
    written |= slots.release_unseen(&seen, texels, &mut draw_slots);
    if written {
        published.set_changed();
    }
}
