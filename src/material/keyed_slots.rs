//! The keyed slots of the scene table: which entity holds which, and what each of its entries
//! was last written for (`keyed_draws.rs` writes them).

use bevy::platform::collections::{HashMap, HashSet};
use bevy::prelude::*;

use super::BadfMaterial;
use crate::scene_table::{DrawSlots, KEYED_CAPACITY, KEYED_TEXELS, KEYED_VIEWS, SharedSlots};

/// Which entity holds which keyed slot, and what each entry was last written for (a resource
/// of [`BadfMaterialPlugin`](super::BadfMaterialPlugin)).
#[derive(Resource, Debug)]
pub struct KeyedSlots {
    pub(super) slots: SharedSlots<Entity, ()>,
    /// Entity → its slot, what its header's fields were found for, and, per entry, the (view
    /// axes, ω, look) bit patterns it holds.
    pub(super) entities: HashMap<Entity, KeyedEntity>,
    warned: HashSet<Entity>,
    pub(super) warned_views: bool,
    /// Whether an object keyed by proximity was found without a target (warned once).
    pub(super) warned_targets: bool,
    /// Entities keyed along a `Value` axis found without a finite value (warned once each).
    pub(super) warned_values: HashSet<Entity>,
}

/// What a look was blended from: the material, its change count (per-draw keyed materials),
/// and the entity's own keys' change count (0: the material's keys).
pub(super) type LookKey = (AssetId<BadfMaterial>, u64, u64);

/// What an entry was written for: the view's axes, ω and s (bit patterns), and the look.
pub(super) type EntryKey = ([u32; 6], [u64; 3], u64, LookKey);

/// One entity's keyed slot.
#[derive(Debug)]
pub(super) struct KeyedEntity {
    /// The slot's index.
    pub slot: u32,
    /// The header's fields (packed as the header holds them, `keyed_draws::header_fields`)
    /// and the look they were found for.
    pub fields: Option<(LookKey, [f32; 4])>,
    /// What each entry was last written for.
    pub held: [Option<EntryKey>; KEYED_VIEWS],
}

impl Default for KeyedSlots {
    fn default() -> Self {
        Self {
            slots: SharedSlots::new(KEYED_CAPACITY, KEYED_TEXELS),
            entities: HashMap::default(),
            warned: HashSet::default(),
            warned_views: false,
            warned_targets: false,
            warned_values: HashSet::default(),
        }
    }
}

impl KeyedSlots {
    /// The keyed slot `entity` draws with, if any (`0 ..` [`KEYED_CAPACITY`]).
    pub fn slot(&self, entity: Entity) -> Option<u32> {
        self.entities.get(&entity).map(|e| e.slot)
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
    pub(super) fn take(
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
        self.entities.insert(
            entity,
            KeyedEntity {
                slot,
                fields: None,
                held: [None; KEYED_VIEWS],
            },
        );
        draw_slots.set_keyed(entity, Some(slot));
        Some(slot)
    }

    /// Frees the slots of the entities not in `seen` (despawned, or no longer on a per-draw
    /// keyed material), zeroing their texels; whether one was freed.
    pub(super) fn release_unseen(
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
            if let Some(KeyedEntity { slot, .. }) = self.entities.remove(entity) {
                texels[self.slots.texel_range(slot)].fill(Vec4::ZERO);
                self.slots.unuse(slot);
                draw_slots.set_keyed(*entity, None);
            }
        }
        !gone.is_empty()
    }
}
