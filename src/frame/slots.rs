//! The frame sources' slots in the scene table, and the system that publishes them.
//!
//! A slot holds one source's frame (`row.rs`), shared by every entity with that source: a
//! thousand entities following one sun are one slot, written once a frame when the sun turns.
//! Entities are visited only when their source, material or tag changed.

use bevy::mesh::MeshTag;
use bevy::platform::collections::{HashMap, HashSet};
use bevy::prelude::*;

use super::{IlluminationFrameSource, entity_frame_row};
use crate::material::BadfMaterial;
use crate::scene_table::{
    DRAW_TAG, DrawSlots, ENTITY_FRAME_CAPACITY, ENTITY_FRAME_TEXELS, EntityFrameTexels, SharedSlots,
};

/// A source as a slot's key: its variant, light and rotation (bit patterns).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum SourceKey {
    World([u32; 4]),
    Camera([u32; 4]),
    Light(Entity, [u32; 4]),
}

impl SourceKey {
    fn of(source: &IlluminationFrameSource) -> Self {
        let bits = |q: Quat| q.to_array().map(f32::to_bits);
        match *source {
            IlluminationFrameSource::World(q) => Self::World(bits(q)),
            IlluminationFrameSource::Camera(q) => Self::Camera(bits(q)),
            IlluminationFrameSource::Light { light, offset } => Self::Light(light, bits(offset)),
        }
    }
}

/// Which source holds which slot of the scene table's entity frames, and which slot each
/// entity draws with (a resource of [`IlluminationFramePlugin`](super::IlluminationFramePlugin));
/// the slots' texels are in [`EntityFrameTexels`].
#[derive(Resource, Debug)]
pub struct FrameSlots {
    /// Entity → the slot it draws with.
    entities: HashMap<Entity, u32>,
    /// Source → its slot, each with its source.
    slots: SharedSlots<SourceKey, IlluminationFrameSource>,
    /// The slots of light-following sources (written every frame the light turns).
    lights: Vec<u32>,
    warned: HashSet<(Entity, Warning)>,
}

impl Default for FrameSlots {
    fn default() -> Self {
        Self {
            entities: HashMap::default(),
            slots: SharedSlots::new(ENTITY_FRAME_CAPACITY, ENTITY_FRAME_TEXELS),
            lights: Vec::new(),
            warned: HashSet::default(),
        }
    }
}

/// What an entity (or a light) was warned about once.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Warning {
    OwnTag,
    Full,
    NoTransform,
    NotFinite,
}

impl FrameSlots {
    /// The slot `entity` draws with, if any (`0 ..` [`ENTITY_FRAME_CAPACITY`]).
    pub fn slot(&self, entity: Entity) -> Option<u32> {
        self.entities.get(&entity).copied()
    }

    /// How many slots are in use (one per distinct source).
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    /// Whether no slot is in use.
    pub fn is_empty(&self) -> bool {
        self.slots.len() == 0
    }

    /// How many entities draw with a slot.
    pub fn entity_count(&self) -> usize {
        self.entities.len()
    }

    /// The slot of `source` for one more entity: its own if it has one, else a new one (grown
    /// by one when none is free), whose texels are written here when the source resolves.
    /// `None` when every slot is taken.
    fn acquire(
        &mut self,
        source: &IlluminationFrameSource,
        texels: &mut Vec<Vec4>,
        transforms: &Query<&GlobalTransform>,
    ) -> Option<u32> {
        let key = SourceKey::of(source);
        let (slot, new) = self.slots.acquire(key, || *source, texels)?;
        if !new {
            return Some(slot);
        }
        if matches!(key, SourceKey::Light(..)) {
            self.lights.push(slot);
        }
        if let Some(frame) = source.resolve_by(|l| transforms.get(l).ok().map(|t| t.rotation())) {
            texels[self.slots.texel_range(slot)].copy_from_slice(&entity_frame_row(&frame));
        }
        Some(slot)
    }

    /// One entity fewer on `slot`; the slot is freed (its texels zeroed, so no draw reads them
    /// as a frame) when it was the last.
    fn unuse(&mut self, slot: u32, texels: &mut [Vec4]) {
        if self.slots.unuse(slot) {
            self.lights.retain(|&l| l != slot);
            texels[self.slots.texel_range(slot)].fill(Vec4::ZERO);
        }
    }

    /// `entity` no longer draws with a slot; returns the one it had.
    fn release(&mut self, entity: Entity, texels: &mut [Vec4]) -> Option<u32> {
        let slot = self.entities.remove(&entity)?;
        self.unuse(slot, texels);
        Some(slot)
    }

    fn warn_once(&mut self, entity: Entity, warning: Warning, message: impl FnOnce() -> String) {
        if self.warned.insert((entity, warning)) {
            warn!("{entity}: {}", message());
        }
    }
}

/// Entities whose frame source, material or tag changed (or that are new).
type SourceChanged = Or<(
    Changed<IlluminationFrameSource>,
    Changed<MeshMaterial3d<BadfMaterial>>,
    Changed<MeshTag>,
)>;

/// Publishes the frame sources to the scene table ([`EntityFrameTexels`], marked changed only
/// when some texel changed):
///
/// - each entity with an [`IlluminationFrameSource`] and a [`BadfMaterial`] draws with its
///   source's slot (one per distinct source), which its `MeshTag` carries ([`DrawSlots`]
///   composes the tag); it is visited
///   only in a frame where its source, material or tag changed, or it lost one of them;
/// - each light-following slot is resolved every frame (one light lookup and one rotation a
///   slot); the others when they are made.
///
/// A source that cannot be resolved (a light without a transform, a rotation that is not
/// finite) keeps the last frame, with one warning.
#[allow(clippy::too_many_arguments)]
pub(super) fn publish_entity_frames(
    changed: Query<(Entity, &IlluminationFrameSource, Option<&MeshTag>), SourceChanged>,
    framed: Query<
        (),
        (
            With<IlluminationFrameSource>,
            With<MeshMaterial3d<BadfMaterial>>,
        ),
    >,
    transforms: Query<&GlobalTransform>,
    mut lost_source: RemovedComponents<IlluminationFrameSource>,
    mut lost_material: RemovedComponents<MeshMaterial3d<BadfMaterial>>,
    mut slots: ResMut<FrameSlots>,
    mut draws: ResMut<DrawSlots>,
    mut published: ResMut<EntityFrameTexels>,
) {
    let slots = &mut *slots;
    let texels = &mut published.bypass_change_detection().0;
    let mut changed_texels = false;
    for entity in lost_source.read().chain(lost_material.read()) {
        if slots.release(entity, texels).is_some() {
            changed_texels = true;
            draws.set_frame(entity, None);
        }
    }
    for (entity, source, tag) in &changed {
        if framed.contains(entity) {
            changed_texels |= slots.follow(entity, source, tag, texels, &transforms);
            draws.set_frame(entity, slots.slot(entity));
        }
    }
    changed_texels |= resolve_light_slots(slots, texels, &transforms);
    if changed_texels {
        published.set_changed();
    }
}

impl FrameSlots {
    /// Gives `entity` the slot of its `source` (acquiring one for a new source, releasing the
    /// one it had), unless the app tags it itself or the source cannot be resolved (one
    /// warning each); whether the published texels changed.
    fn follow(
        &mut self,
        entity: Entity,
        source: &IlluminationFrameSource,
        tag: Option<&MeshTag>,
        texels: &mut Vec<Vec4>,
        transforms: &Query<&GlobalTransform>,
    ) -> bool {
        let mut changed = false;
        let current = self.slot(entity);
        // A tag of the app's own (set since, or from the start): it keeps it, the entity its
        // material's frame.
        if tag.is_some_and(|t| t.0 & DRAW_TAG == 0) {
            changed |= self.release(entity, texels).is_some();
            self.warn_once(entity, Warning::OwnTag, own_tag_message);
            return changed;
        }
        let key = SourceKey::of(source);
        let same = current
            .and_then(|s| self.slots.get(s))
            .is_some_and(|(k, _)| *k == key);
        if !same {
            if let Some(rotation) = fixed_rotation(source)
                && !rotation.is_finite()
            {
                self.warn_once(entity, Warning::NotFinite, || {
                    format!(
                        "IlluminationFrameSource gives a rotation that is not finite \
                     ({rotation:?}); keeping the last frame"
                    )
                });
                return changed;
            }
            let Some(slot) = self.acquire(source, texels, transforms) else {
                self.warn_once(entity, Warning::Full, || {
                    format!(
                        "more than {ENTITY_FRAME_CAPACITY} distinct IlluminationFrameSources; \
                     this entity draws with its material's frame"
                    )
                });
                return changed;
            };
            if let Some(old) = current {
                self.unuse(old, texels);
            }
            self.entities.insert(entity, slot);
            changed = true;
        }
        changed
    }
}

/// The rotation of a source that follows no light.
fn fixed_rotation(source: &IlluminationFrameSource) -> Option<Quat> {
    match *source {
        IlluminationFrameSource::World(q) | IlluminationFrameSource::Camera(q) => Some(q),
        IlluminationFrameSource::Light { .. } => None,
    }
}

/// Writes each light-following slot's frame from its light's rotation now; a light without a
/// transform, or a rotation that is not finite, keeps the slot's last frame (one warning per
/// light). Whether a texel changed.
fn resolve_light_slots(
    slots: &mut FrameSlots,
    texels: &mut [Vec4],
    transforms: &Query<&GlobalTransform>,
) -> bool {
    let mut changed = false;
    for i in 0..slots.lights.len() {
        let slot = slots.lights[i];
        let Some(source) = slots.slots.get(slot).map(|(_, s)| *s) else {
            continue;
        };
        let IlluminationFrameSource::Light { light, .. } = source else {
            continue;
        };
        let Some(frame) = source.resolve_by(|l| transforms.get(l).ok().map(|t| t.rotation()))
        else {
            slots.warn_once(light, Warning::NoTransform, || {
                "an IlluminationFrameSource follows this entity, which has no transform; the \
                 entities following it keep their last frame"
                    .into()
            });
            continue;
        };
        if !frame.rotation.is_finite() {
            slots.warn_once(light, Warning::NotFinite, || {
                format!(
                    "an IlluminationFrameSource follows this entity, whose rotation is not \
                     finite ({:?}); the entities following it keep their last frame",
                    frame.rotation
                )
            });
            continue;
        }
        let row = entity_frame_row(&frame);
        let at = &mut texels[slots.slots.texel_range(slot)];
        if at != row {
            at.copy_from_slice(&row);
            changed = true;
        }
    }
    changed
}

fn own_tag_message() -> String {
    "has a MeshTag of the app's own, and an IlluminationFrameSource needs the entity's tag to \
     carry its frame; it draws with its material's frame"
        .into()
}
