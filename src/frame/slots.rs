//! The entity frames' slots in the scene table, and the system that publishes each entity's
//! frame there.

use bevy::mesh::MeshTag;
use bevy::platform::collections::{HashMap, HashSet};
use bevy::prelude::*;

use super::{IlluminationFrameSource, entity_frame_row};
use crate::material::BadfMaterial;
use crate::scene_table::{ENTITY_FRAME_CAPACITY, ENTITY_FRAME_TAG, EntityFrameTexels};

/// Which entity holds which slot of the scene table's entity frames, and the texels last
/// published for each (a resource of [`IlluminationFramePlugin`](super::IlluminationFramePlugin)).
#[derive(Resource, Default, Debug)]
pub struct FrameSlots {
    slots: HashMap<Entity, u32>,
    free: Vec<u32>,
    rows: Vec<[Vec4; 3]>,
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

    fn take(&mut self) -> Option<u32> {
        if let Some(slot) = self.free.pop() {
            return Some(slot);
        }
        (self.rows.len() < ENTITY_FRAME_CAPACITY).then(|| {
            self.rows.push([Vec4::ZERO; 3]);
            self.rows.len() as u32 - 1
        })
    }

    fn release(&mut self, entity: Entity) -> Option<u32> {
        let slot = self.slots.remove(&entity)?;
        self.rows[slot as usize] = [Vec4::ZERO; 3];
        self.free.push(slot);
        Some(slot)
    }

    fn warn_once(&mut self, entity: Entity, warning: Warning, message: impl FnOnce() -> String) {
        if self.warned.insert((entity, warning)) {
            warn!("{entity}: {}", message());
        }
    }
}

/// Gives each entity with an [`IlluminationFrameSource`] and a [`BadfMaterial`] a slot (and
/// its `MeshTag`), resolves its frame and publishes the slots' texels
/// ([`EntityFrameTexels`]) when they changed; frees the slot (and the tag) of an entity that
/// lost its source, its material or its life. A source that cannot be resolved (a light
/// without a transform, a rotation that is not finite) keeps the entity's last frame, with one
/// warning.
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
    mut slots: ResMut<FrameSlots>,
    mut texels: ResMut<EntityFrameTexels>,
) {
    let slots = &mut *slots;
    let mut seen: HashSet<Entity> = HashSet::with_capacity(slots.slots.len());
    for (entity, source, material, tag) in &sources {
        let slot = match (slots.slot(entity), tag) {
            (Some(slot), Some(tag)) if *tag != FrameSlots::tag(slot) => {
                // The app set its own tag since: it keeps it, the entity its material's frame.
                slots.release(entity);
                slots.warn_once(entity, Warning::OwnTag, own_tag_message);
                continue;
            }
            (Some(slot), _) => slot,
            (None, Some(_)) => {
                slots.warn_once(entity, Warning::OwnTag, own_tag_message);
                continue;
            }
            (None, None) => {
                let Some(slot) = slots.take() else {
                    slots.warn_once(entity, Warning::Full, || {
                        format!(
                            "more than {ENTITY_FRAME_CAPACITY} entities have an \
                             IlluminationFrameSource; this one draws with its material's frame"
                        )
                    });
                    continue;
                };
                slots.slots.insert(entity, slot);
                commands.entity(entity).insert(FrameSlots::tag(slot));
                slot
            }
        };
        seen.insert(entity);
        let Some(frame) = source.resolve(&transforms) else {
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
        if let Some(m) = materials.get(material.id()) {
            slots.rows[slot as usize] = entity_frame_row(&m.frame, &frame);
        }
    }
    let gone: Vec<Entity> = slots
        .slots
        .keys()
        .filter(|e| !seen.contains(*e))
        .copied()
        .collect();
    for entity in gone {
        let Some(slot) = slots.release(entity) else {
            continue;
        };
        let ours = FrameSlots::tag(slot);
        if let Ok(mut e) = commands.get_entity(entity) {
            e.queue_silenced(move |mut e: EntityWorldMut| {
                if e.get::<MeshTag>() == Some(&ours) {
                    e.remove::<MeshTag>();
                }
            });
        }
    }
    let used = slots.rows.len()
        - slots
            .rows
            .iter()
            .rev()
            .take_while(|r| r[1].w == 0.0)
            .count();
    let published: Vec<Vec4> = slots.rows[..used].iter().flatten().copied().collect();
    texels.set_if_neq(EntityFrameTexels(published));
}

fn own_tag_message() -> String {
    "has a MeshTag of the app's own, and an IlluminationFrameSource needs the entity's tag to \
     carry its frame; it draws with its material's frame"
        .into()
}
