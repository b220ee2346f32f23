//! The one owner of the `MeshTag`s the plugin sets: a draw's tag carries the slot of its
//! entity's illumination frame ([`crate::frame`]) and of its layer overrides
//! ([`crate::overrides`]); each subsystem says which slot an entity has ([`DrawSlots`]), and
//! [`write_draw_tags`] composes the tag once both have run.

use bevy::mesh::MeshTag;
use bevy::platform::collections::{HashMap, HashSet};
use bevy::prelude::*;

/// The bit of a `MeshTag` that says the tag is the plugin's: bits `0 .. FRAME_SLOT_BITS` hold
/// the entity's frame slot + 1, the bits above (up to bit 30) its override slot + 1; 0 in
/// either field means none. Tags with this bit clear are the app's own: the plugin leaves
/// them alone, and such a draw uses neither slot.
pub const DRAW_TAG: u32 = 1 << 31;

/// Bits of a tag's frame field (slot + 1: enough for
/// [`ENTITY_FRAME_CAPACITY`](super::ENTITY_FRAME_CAPACITY) slots).
pub const FRAME_SLOT_BITS: u32 = 13;

/// The frame field of a tag.
pub const FRAME_SLOT_MASK: u32 = (1 << FRAME_SLOT_BITS) - 1;

/// The override field of a tag, once shifted down by [`FRAME_SLOT_BITS`].
pub const OVERRIDE_SLOT_MASK: u32 = (DRAW_TAG - 1) >> FRAME_SLOT_BITS;

const _: () = assert!(super::ENTITY_FRAME_CAPACITY as u32 <= FRAME_SLOT_MASK);
const _: () = assert!(super::OVERRIDE_CAPACITY as u32 <= OVERRIDE_SLOT_MASK);

/// The plugin's tag for a draw with frame slot `frame` and override slot `overrides`; `None`
/// when it has neither.
pub fn draw_tag(frame: Option<u32>, overrides: Option<u32>) -> Option<MeshTag> {
    if frame.is_none() && overrides.is_none() {
        return None;
    }
    let field = |slot: Option<u32>| slot.map_or(0, |s| s + 1);
    Some(MeshTag(
        DRAW_TAG | field(frame) | field(overrides) << FRAME_SLOT_BITS,
    ))
}

/// The slots each entity draws with, as the frame and override systems set them; the tags are
/// written from it by [`write_draw_tags`] (a resource of
/// [`SceneTablePlugin`](super::SceneTablePlugin)).
#[derive(Resource, Default, Debug)]
pub struct DrawSlots {
    entities: HashMap<Entity, (Option<u32>, Option<u32>)>,
    dirty: HashSet<Entity>,
}

impl DrawSlots {
    /// The frame slot `entity` draws with, if any.
    pub fn frame(&self, entity: Entity) -> Option<u32> {
        self.entities.get(&entity).and_then(|s| s.0)
    }

    /// The override slot `entity` draws with, if any.
    pub fn overrides(&self, entity: Entity) -> Option<u32> {
        self.entities.get(&entity).and_then(|s| s.1)
    }

    /// The tag `entity` is given (`None` without slots).
    pub fn tag(&self, entity: Entity) -> Option<MeshTag> {
        let (f, o) = self.entities.get(&entity).copied().unwrap_or_default();
        draw_tag(f, o)
    }

    /// Sets `entity`'s frame slot (from [`crate::frame`]).
    pub fn set_frame(&mut self, entity: Entity, slot: Option<u32>) {
        self.set(entity, |s| s.0 = slot);
    }

    /// Sets `entity`'s override slot (from [`crate::overrides`]).
    pub fn set_overrides(&mut self, entity: Entity, slot: Option<u32>) {
        self.set(entity, |s| s.1 = slot);
    }

    fn set(&mut self, entity: Entity, f: impl FnOnce(&mut (Option<u32>, Option<u32>))) {
        let entry = self.entities.entry(entity).or_default();
        let before = *entry;
        f(entry);
        if *entry != before {
            self.dirty.insert(entity);
        }
        if *entry == (None, None) {
            self.entities.remove(&entity);
        }
    }
}

/// The system set of [`write_draw_tags`] (`PostUpdate`, after transform propagation); the
/// frame and override systems run before it.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct DrawTagSystems;

/// Gives each entity whose slots changed the plugin's tag for them (removes it when it has
/// none), and tags again an entity whose tag the app removed. A tag of the app's own
/// ([`DRAW_TAG`] clear) is never touched: the frame and override systems give such an
/// entity no slot, with one warning each.
pub(super) fn write_draw_tags(
    mut commands: Commands,
    mut slots: ResMut<DrawSlots>,
    tags: Query<&MeshTag>,
    mut lost_tag: RemovedComponents<MeshTag>,
) {
    for entity in lost_tag.read() {
        if slots.entities.contains_key(&entity) {
            slots.dirty.insert(entity);
        }
    }
    if slots.dirty.is_empty() {
        return;
    }
    let dirty: Vec<Entity> = slots.dirty.drain().collect();
    for entity in dirty {
        let current = tags.get(entity).ok().map(|t| t.0);
        if current.is_some_and(|t| t & DRAW_TAG == 0) {
            continue;
        }
        let wanted = slots.tag(entity);
        if current == wanted.as_ref().map(|t| t.0) {
            continue;
        }
        let Ok(mut e) = commands.get_entity(entity) else {
            continue;
        };
        // Silenced: the entity may be despawned by a command queued before this one.
        e.queue_silenced(move |mut e: EntityWorldMut| {
            // Still not the app's own tag when the command runs.
            if e.get::<MeshTag>().is_some_and(|t| t.0 & DRAW_TAG == 0) {
                return;
            }
            match wanted {
                Some(tag) => {
                    e.insert(tag);
                }
                None => {
                    e.remove::<MeshTag>();
                }
            }
        });
    }
}
