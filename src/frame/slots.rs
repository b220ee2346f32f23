//! The entity frames' slots in the scene table, and the system that publishes each entity's
//! frame there.

use bevy::mesh::MeshTag;
use bevy::platform::collections::{HashMap, HashSet};
use bevy::prelude::*;

use super::{IlluminationFrameSource, entity_frame_row};
use crate::material::BadfMaterial;
use crate::model::IlluminationFrame;
use crate::scene_table::{
    ENTITY_FRAME_CAPACITY, ENTITY_FRAME_TAG, ENTITY_FRAME_TEXELS, EntityFrameTexels,
};

/// Which entity holds which slot of the scene table's entity frames (a resource of
/// [`IlluminationFramePlugin`](super::IlluminationFramePlugin)); the slots' texels are in
/// [`EntityFrameTexels`].
#[derive(Resource, Default, Debug)]
pub struct FrameSlots {
    /// Entity → slot, to free the slot of an entity that is gone.
    slots: HashMap<Entity, u32>,
    /// Slot → entity (`Entity::PLACEHOLDER` when free), to check a tag in O(1).
    owners: Vec<Entity>,
    free: Vec<u32>,
    warned: HashSet<(Entity, Warning)>,
}

/// What an entity was warned about once.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Warning {
    OwnTag,
    Full,
    NoTransform,
    NotFinite,
}

impl FrameSlots {
    /// The slot `entity` holds, if any (`0 ..` [`ENTITY_FRAME_CAPACITY`]).
    pub fn slot(&self, entity: Entity) -> Option<u32> {
        self.slots.get(&entity).copied()
    }

    /// How many entities hold a slot.
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    /// Whether no entity holds a slot.
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    /// The `MeshTag` the plugin gives the entity in `slot`.
    pub fn tag(slot: u32) -> MeshTag {
        MeshTag(ENTITY_FRAME_TAG | slot)
    }

    /// A slot for `entity`, its texels zeroed (grown by one slot when none is free).
    fn take(&mut self, entity: Entity, texels: &mut Vec<Vec4>) -> Option<u32> {
        let slot = match self.free.pop() {
            Some(slot) => slot,
            None if self.owners.len() < ENTITY_FRAME_CAPACITY => {
                self.owners.push(Entity::PLACEHOLDER);
                texels.resize(self.owners.len() * ENTITY_FRAME_TEXELS, Vec4::ZERO);
                self.owners.len() as u32 - 1
            }
            None => return None,
        };
        self.owners[slot as usize] = entity;
        self.slots.insert(entity, slot);
        Some(slot)
    }

    /// Frees `entity`'s slot, its texels zeroed (so no draw reads them as a frame).
    fn release(&mut self, entity: Entity, texels: &mut [Vec4]) -> Option<u32> {
        let slot = self.slots.remove(&entity)?;
        self.owners[slot as usize] = Entity::PLACEHOLDER;
        texels[texel_range(slot)].fill(Vec4::ZERO);
        self.free.push(slot);
        Some(slot)
    }

    fn warn_once(&mut self, entity: Entity, warning: Warning, message: impl FnOnce() -> String) {
        if self.warned.insert((entity, warning)) {
            warn!("{entity}: {}", message());
        }
    }
}

/// The texels of `slot` in [`EntityFrameTexels`].
fn texel_range(slot: u32) -> core::ops::Range<usize> {
    let at = slot as usize * ENTITY_FRAME_TEXELS;
    at..at + ENTITY_FRAME_TEXELS
}

/// Gives each entity with an [`IlluminationFrameSource`] and a [`BadfMaterial`] a slot (and
/// its `MeshTag`), resolves its frame and writes the slot's texels
/// ([`EntityFrameTexels`], marked changed only when some texel changed); frees the slot (and
/// the tag) of an entity that lost its source, its material or its life. A source that cannot
/// be resolved (a light without a transform, a rotation that is not finite) keeps the entity's
/// last frame, with one warning. Per entity and frame: a query item, two lookups and one
/// rotation; no allocation once the slots exist.
#[allow(clippy::too_many_arguments)]
pub(super) fn publish_entity_frames(
    mut commands: Commands,
    sources: Query<(
        Entity,
        &IlluminationFrameSource,
        &MeshMaterial3d<BadfMaterial>,
        Option<&MeshTag>,
    )>,
    transforms: Query<&GlobalTransform>,
    materials: Res<Assets<BadfMaterial>>,
    mut lost_source: RemovedComponents<IlluminationFrameSource>,
    mut lost_material: RemovedComponents<MeshMaterial3d<BadfMaterial>>,
    mut slots: ResMut<FrameSlots>,
    mut published: ResMut<EntityFrameTexels>,
) {
    let slots = &mut *slots;
    let texels = &mut published.bypass_change_detection().0;
    let mut changed = false;
    // Most sources follow one of a few lights, and most entities share a few materials: the
    // last light's rotation and the last material's frame are kept for the next entity.
    let mut last_light: Option<(Entity, Option<Quat>)> = None;
    let mut last_material: Option<(AssetId<BadfMaterial>, Option<IlluminationFrame>)> = None;
    for entity in lost_source.read().chain(lost_material.read()) {
        let Some(slot) = slots.release(entity, texels) else {
            continue;
        };
        changed = true;
        let ours = FrameSlots::tag(slot);
        if let Ok(mut e) = commands.get_entity(entity) {
            e.queue_silenced(move |mut e: EntityWorldMut| {
                if e.get::<MeshTag>() == Some(&ours) {
                    e.remove::<MeshTag>();
                }
            });
        }
    }
    for (entity, source, material, tag) in &sources {
        let slot = match tag.map(|t| t.0) {
            // The plugin's tag, on the entity that holds the slot.
            Some(t)
                if t & ENTITY_FRAME_TAG != 0
                    && slots.owners.get((t & !ENTITY_FRAME_TAG) as usize) == Some(&entity) =>
            {
                t & !ENTITY_FRAME_TAG
            }
            // The app's own tag (set since, or from the start): it keeps it, the entity its
            // material's frame.
            Some(_) => {
                changed |= slots.release(entity, texels).is_some();
                slots.warn_once(entity, Warning::OwnTag, own_tag_message);
                continue;
            }
            None => {
                let slot = match slots.slot(entity) {
                    Some(slot) => slot,
                    None => match slots.take(entity, texels) {
                        Some(slot) => slot,
                        None => {
                            slots.warn_once(entity, Warning::Full, || {
                                format!(
                                    "more than {ENTITY_FRAME_CAPACITY} entities have an \
                                     IlluminationFrameSource; this one draws with its \
                                     material's frame"
                                )
                            });
                            continue;
                        }
                    },
                };
                // A new slot, or the app removed the plugin's tag: (re)tag the entity.
                commands.entity(entity).insert(FrameSlots::tag(slot));
                slot
            }
        };
        let light_rotation = |light: Entity| match last_light {
            Some((e, rotation)) if e == light => rotation,
            _ => {
                let rotation = transforms.get(light).ok().map(GlobalTransform::rotation);
                last_light = Some((light, rotation));
                rotation
            }
        };
        let Some(frame) = source.resolve_by(light_rotation) else {
            slots.warn_once(entity, Warning::NoTransform, || {
                "IlluminationFrameSource names a light without a transform; keeping the last \
                 frame"
                    .into()
            });
            continue;
        };
        if !frame.rotation.is_finite() {
            slots.warn_once(entity, Warning::NotFinite, || {
                format!(
                    "IlluminationFrameSource gives a rotation that is not finite ({:?}); keeping \
                     the last frame",
                    frame.rotation
                )
            });
            continue;
        }
        let own = match last_material {
            Some((id, own)) if id == material.id() => own,
            _ => {
                let own = materials.get(material.id()).map(|m| m.frame);
                last_material = Some((material.id(), own));
                own
            }
        };
        let Some(own) = own else {
            continue;
        };
        let row = entity_frame_row(&own, &frame);
        let at = &mut texels[texel_range(slot)];
        if at != row {
            at.copy_from_slice(&row);
            changed = true;
        }
    }
    if changed {
        published.set_changed();
    }
}

fn own_tag_message() -> String {
    "has a MeshTag of the app's own, and an IlluminationFrameSource needs the entity's tag to \
     carry its frame; it draws with its material's frame"
        .into()
}
