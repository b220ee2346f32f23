//! The override sets' slots in the scene table, and the system that publishes them. A slot
//! holds one distinct set of overrides, shared by every entity with that set; entities are
//! visited only when their overrides or tag changed.

use bevy::mesh::MeshTag;
use bevy::platform::collections::{HashMap, HashSet};
use bevy::prelude::*;

use super::BadfLayerOverrides;
use crate::model::{LayerOverride, MAX_LAYERS};
use crate::scene_table::{
    DRAW_TAG, DrawSlots, LayerOverrideTexels, OVERRIDE_CAPACITY, OVERRIDE_TEXELS, SharedSlots,
};

/// A set of overrides as a slot's key: each entry's bit patterns, trailing identities dropped.
type SetKey = Vec<[u64; 5]>;

fn key_of(overrides: &[LayerOverride]) -> SetKey {
    let mut key: SetKey = overrides.iter().map(key_of_one).collect();
    let identity = key_of_one(&LayerOverride::IDENTITY);
    while key.last() == Some(&identity) {
        key.pop();
    }
    key
}

/// One entry's bit patterns (−0 as 0).
fn key_of_one(o: &LayerOverride) -> [u64; 5] {
    [o.color.x, o.color.y, o.color.z, o.alpha, o.offset].map(|v| (v + 0.0).to_bits())
}

/// The texels of one set: per layer (colour multiplier, alpha scale), then the offset shifts
/// four to a texel; layers without an entry are the identity.
pub(crate) fn override_texels(overrides: &[LayerOverride]) -> [Vec4; OVERRIDE_TEXELS] {
    let mut texels = [Vec4::ZERO; OVERRIDE_TEXELS];
    for i in 0..MAX_LAYERS {
        let o = overrides.get(i).copied().unwrap_or(LayerOverride::IDENTITY);
        texels[i] = o.color.as_vec3().extend(o.alpha as f32);
        texels[MAX_LAYERS + i / 4][i % 4] = o.offset as f32;
    }
    texels
}

/// Which set holds which slot of the scene table's overrides, and which slot each entity draws
/// with (a resource of [`LayerOverridesPlugin`](super::LayerOverridesPlugin)); the texels are
/// in [`LayerOverrideTexels`].
#[derive(Resource, Debug)]
pub struct OverrideSlots {
    entities: HashMap<Entity, u32>,
    /// Set → its slot.
    slots: SharedSlots<SetKey, ()>,
    warned: HashSet<(Entity, String)>,
}

impl Default for OverrideSlots {
    fn default() -> Self {
        Self {
            entities: HashMap::default(),
            slots: SharedSlots::new(OVERRIDE_CAPACITY, OVERRIDE_TEXELS),
            warned: HashSet::default(),
        }
    }
}

impl OverrideSlots {
    /// The slot `entity` draws with, if any (`0 ..` [`OVERRIDE_CAPACITY`]).
    pub fn slot(&self, entity: Entity) -> Option<u32> {
        self.entities.get(&entity).copied()
    }

    /// How many slots are in use (one per distinct set).
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    /// Whether no slot is in use.
    pub fn is_empty(&self) -> bool {
        self.slots.len() == 0
    }

    /// The slot of `overrides` for one more entity (a new one, its texels written, for a new
    /// set); `None` when every slot is taken.
    fn acquire(&mut self, overrides: &[LayerOverride], texels: &mut Vec<Vec4>) -> Option<u32> {
        let (slot, new) = self.slots.acquire(key_of(overrides), || (), texels)?;
        if new {
            texels[self.slots.texel_range(slot)].copy_from_slice(&override_texels(overrides));
        }
        Some(slot)
    }

    /// `entity` no longer draws with a slot; the slot is freed when it was the last user.
    /// Whether it had one.
    fn release(&mut self, entity: Entity) -> bool {
        let Some(slot) = self.entities.remove(&entity) else {
            return false;
        };
        self.slots.unuse(slot);
        true
    }

    fn warn_once(&mut self, entity: Entity, message: String) {
        if self.warned.insert((entity, message.clone())) {
            warn!("{entity}: {message}");
        }
    }

    /// Gives `entity` the slot of `overrides` (none for the identity), keeping its last good
    /// slot when they are invalid or no slot is left, and none when the app tags it itself
    /// (one warning each); whether a slot changed.
    fn follow(
        &mut self,
        entity: Entity,
        overrides: &BadfLayerOverrides,
        tag: Option<&MeshTag>,
        texels: &mut Vec<Vec4>,
    ) -> bool {
        if tag.is_some_and(|t| t.0 & DRAW_TAG == 0) {
            self.warn_once(entity, own_tag_message());
            return self.release(entity);
        }
        if let Err(err) = overrides.validate() {
            self.warn_once(
                entity,
                format!("BadfLayerOverrides.{err}; keeping its last good overrides"),
            );
            return false;
        }
        let key = key_of(&overrides.layers);
        let current = self.slot(entity);
        let same = current
            .and_then(|s| self.slots.get(s))
            .is_some_and(|(k, _)| *k == key);
        if same || (key.is_empty() && current.is_none()) {
            return false;
        }
        if key.is_empty() {
            return self.release(entity);
        }
        let Some(slot) = self.acquire(&overrides.layers, texels) else {
            self.warn_once(
                entity,
                format!(
                    "more than {OVERRIDE_CAPACITY} distinct BadfLayerOverrides; keeping its \
                     last overrides"
                ),
            );
            return false;
        };
        self.release(entity);
        self.entities.insert(entity, slot);
        true
    }
}

/// Entities whose overrides or tag changed (or that are new).
type OverridesChanged = Or<(Changed<BadfLayerOverrides>, Changed<MeshTag>)>;

/// Publishes the layer overrides to the scene table ([`LayerOverrideTexels`], marked changed
/// only when a new set was written): each entity with [`BadfLayerOverrides`] that change
/// something draws with its set's slot (one per distinct set), which its `MeshTag` carries
/// ([`DrawSlots`] composes the tag). An entity is visited only in a frame where its overrides
/// or tag changed, or it lost its overrides.
pub(super) fn publish_layer_overrides(
    changed: Query<(Entity, &BadfLayerOverrides, Option<&MeshTag>), OverridesChanged>,
    mut lost: RemovedComponents<BadfLayerOverrides>,
    mut slots: ResMut<OverrideSlots>,
    mut draws: ResMut<DrawSlots>,
    mut published: ResMut<LayerOverrideTexels>,
) {
    let texels = &mut published.bypass_change_detection().0;
    let before = texels.len();
    let mut written = false;
    for entity in lost.read() {
        if slots.release(entity) {
            draws.set_overrides(entity, None);
        }
    }
    for (entity, overrides, tag) in &changed {
        let had = slots.slot(entity);
        if slots.follow(entity, overrides, tag, texels) {
            let now = slots.slot(entity);
            // A new set's texels were written when it took a slot no one else had.
            written |= now.is_some_and(|s| Some(s) != had);
            draws.set_overrides(entity, now);
        }
    }
    if written || texels.len() != before {
        published.set_changed();
    }
}

fn own_tag_message() -> String {
    "has a MeshTag of the app's own, and BadfLayerOverrides need the entity's tag to carry \
     them; it draws with its material's layers"
        .into()
}
