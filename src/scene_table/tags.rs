//! The one owner of the `MeshTag`s the plugin sets. Each subsystem says which slot of the
//! scene table an entity has ([`DrawSlots`]: its illumination frame ([`crate::frame`]), its
//! layer overrides ([`crate::overrides`]), its keyed layers ([`crate::keys`])), and
//! [`write_draw_tags`] gives the entity a *draw row* holding the three and a tag pointing at
//! it, once all have run. Entities with the same three slots share a row.

use bevy::mesh::MeshTag;
use bevy::platform::collections::{HashMap, HashSet};
use bevy::prelude::*;

use super::{DRAW_ROW_CAPACITY, DrawRowTexels, SharedSlots};

/// The bit of a `MeshTag` that says the tag is the plugin's: the bits below it hold the
/// entity's draw row + 1 ([`DRAW_ROW_MASK`]). Tags with this bit clear are the app's own: the
/// plugin leaves them alone, and such a draw uses no slot.
pub const DRAW_TAG: u32 = 1 << 31;

/// The draw-row field of a tag (row + 1; 0: none).
pub const DRAW_ROW_MASK: u32 = DRAW_TAG - 1;

const _: () = assert!(DRAW_ROW_CAPACITY as u32 <= DRAW_ROW_MASK);

/// The slots one entity draws with: each `None` or a slot of its table.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct EntitySlots {
    /// Its illumination frame's slot ([`crate::frame`]).
    pub frame: Option<u32>,
    /// Its layer overrides' slot ([`crate::overrides`]).
    pub overrides: Option<u32>,
    /// Its keyed layers' slot ([`crate::keys`]).
    pub keyed: Option<u32>,
}

impl EntitySlots {
    const NONE: Self = Self {
        frame: None,
        overrides: None,
        keyed: None,
    };

    /// The draw row's texel: (frame slot + 1, override slot + 1, keyed slot + 1, 1), exact
    /// integers in f32 (`draw_row` in `scene_table.wgsl`).
    pub fn texel(&self) -> Vec4 {
        let field = |slot: Option<u32>| slot.map_or(0.0, |s| (s + 1) as f32);
        Vec4::new(
            field(self.frame),
            field(self.overrides),
            field(self.keyed),
            1.0,
        )
    }
}

/// The plugin's tag for a draw with draw row `row`.
pub fn draw_tag(row: u32) -> MeshTag {
    MeshTag(DRAW_TAG | (row + 1))
}

/// The slots each entity draws with, as the frame, override and key systems set them, and the
/// draw rows given to each distinct set of them (a resource of
/// [`SceneTablePlugin`](super::SceneTablePlugin)); [`write_draw_tags`] writes the rows and
/// tags.
#[derive(Resource, Debug)]
pub struct DrawSlots {
    entities: HashMap<Entity, EntitySlots>,
    /// Entity → its draw row.
    rows_of: HashMap<Entity, u32>,
    rows: SharedSlots<EntitySlots, ()>,
    dirty: HashSet<Entity>,
    warned_full: bool,
}

impl Default for DrawSlots {
    fn default() -> Self {
        Self {
            entities: HashMap::default(),
            rows_of: HashMap::default(),
            rows: SharedSlots::new(DRAW_ROW_CAPACITY, 1),
            dirty: HashSet::default(),
            warned_full: false,
        }
    }
}

impl DrawSlots {
    /// The slots `entity` draws with.
    pub fn slots(&self, entity: Entity) -> EntitySlots {
        self.entities.get(&entity).copied().unwrap_or_default()
    }

    /// The frame slot `entity` draws with, if any.
    pub fn frame(&self, entity: Entity) -> Option<u32> {
        self.slots(entity).frame
    }

    /// The override slot `entity` draws with, if any.
    pub fn overrides(&self, entity: Entity) -> Option<u32> {
        self.slots(entity).overrides
    }

    /// The keyed slot `entity` draws with, if any.
    pub fn keyed(&self, entity: Entity) -> Option<u32> {
        self.slots(entity).keyed
    }

    /// The slots a draw with tag `tag` reads, as the shader finds them (through its draw
    /// row); `None` for a tag that is not the plugin's or names no row in use.
    pub fn slots_of_tag(&self, tag: MeshTag) -> Option<EntitySlots> {
        if tag.0 & DRAW_TAG == 0 {
            return None;
        }
        let row = (tag.0 & DRAW_ROW_MASK).checked_sub(1)?;
        self.rows.get(row).map(|(k, _)| *k)
    }

    /// How many draw rows are in use (one per distinct set of slots).
    pub fn row_count(&self) -> usize {
        self.rows.len()
    }

    pub(crate) fn set_frame(&mut self, entity: Entity, slot: Option<u32>) {
        self.set(entity, |s| s.frame = slot);
    }

    pub(crate) fn set_overrides(&mut self, entity: Entity, slot: Option<u32>) {
        self.set(entity, |s| s.overrides = slot);
    }

    pub(crate) fn set_keyed(&mut self, entity: Entity, slot: Option<u32>) {
        self.set(entity, |s| s.keyed = slot);
    }

    fn set(&mut self, entity: Entity, f: impl FnOnce(&mut EntitySlots)) {
        let entry = self.entities.entry(entity).or_default();
        let before = *entry;
        f(entry);
        if *entry != before {
            self.dirty.insert(entity);
        }
        if *entry == EntitySlots::NONE {
            self.entities.remove(&entity);
        }
    }

    /// The tag `entity` should have: its row's, given one for its slots now (its old row
    /// released); `None` without slots, or when every row is taken (it keeps its old row
    /// then, one warning).
    fn row_tag(
        &mut self,
        entity: Entity,
        texels: &mut Vec<Vec4>,
        written: &mut bool,
    ) -> Option<MeshTag> {
        let wanted = self.slots(entity);
        let old = self.rows_of.get(&entity).copied();
        if old.and_then(|r| self.rows.get(r)).map(|(k, _)| *k) == Some(wanted) {
            return old.map(draw_tag);
        }
        if wanted == EntitySlots::NONE {
            if let Some(old) = self.rows_of.remove(&entity) {
                self.rows.unuse(old);
            }
            return None;
        }
        let Some((row, new)) = self.rows.acquire(wanted, || (), texels) else {
            if !self.warned_full {
                self.warned_full = true;
                warn!(
                    "{entity}: more than {DRAW_ROW_CAPACITY} distinct sets of per-entity BADF \
                     inputs; it keeps its last ones"
                );
            }
            return old.map(draw_tag);
        };
        if new {
            texels[row as usize] = wanted.texel();
            *written = true;
        }
        if let Some(old) = self.rows_of.insert(entity, row) {
            self.rows.unuse(old);
        }
        Some(draw_tag(row))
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
    mut published: ResMut<DrawRowTexels>,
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
    let texels = &mut published.bypass_change_detection().0;
    let mut written = false;
    let dirty: Vec<Entity> = slots.dirty.drain().collect();
    for entity in dirty {
        let current = tags.get(entity).ok().map(|t| t.0);
        if current.is_some_and(|t| t & DRAW_TAG == 0) {
            continue;
        }
        let wanted = slots.row_tag(entity, texels, &mut written);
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
    if written {
        published.set_changed();
    }
}
