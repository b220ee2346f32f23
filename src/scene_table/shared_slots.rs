//! Slots of the scene table shared by every entity with the same key (a frame source, a set of
//! overrides): the one allocator `frame::FrameSlots` and `overrides::OverrideSlots` use.

use bevy::math::Vec4;
use bevy::platform::collections::HashMap;

/// Keys → slots, each slot with its value and its number of users; freed slots are reused.
#[derive(Debug)]
pub(crate) struct SharedSlots<K, V> {
    by_key: HashMap<K, u32>,
    /// Slot → (key, value, users); `None` when free.
    slots: Vec<Option<(K, V, u32)>>,
    free: Vec<u32>,
    /// The most slots.
    capacity: usize,
    /// Texels each slot has in its table.
    texels_per_slot: usize,
}

impl<K, V> SharedSlots<K, V> {
    /// Empty, for at most `capacity` slots of `texels_per_slot` texels each.
    pub(crate) const fn new(capacity: usize, texels_per_slot: usize) -> Self {
        Self {
            by_key: HashMap::new(),
            slots: Vec::new(),
            free: Vec::new(),
            capacity,
            texels_per_slot,
        }
    }

    /// Slots in use.
    pub(crate) fn len(&self) -> usize {
        self.by_key.len()
    }

    /// The key and value of `slot`, if it is in use.
    pub(crate) fn get(&self, slot: u32) -> Option<(&K, &V)> {
        self.slots
            .get(slot as usize)?
            .as_ref()
            .map(|(k, v, _)| (k, v))
    }

    /// The texels of `slot` in its table.
    pub(crate) fn texel_range(&self, slot: u32) -> core::ops::Range<usize> {
        let at = slot as usize * self.texels_per_slot;
        at..at + self.texels_per_slot
    }
}

impl<K: Eq + core::hash::Hash + Clone, V> SharedSlots<K, V> {
    /// One more user of `key`'s slot: its own, or a new one holding `value()` (`texels` grown
    /// by a slot when none is free); with whether it is new. `None` when every slot is taken.
    pub(crate) fn acquire(
        &mut self,
        key: K,
        value: impl FnOnce() -> V,
        texels: &mut Vec<Vec4>,
    ) -> Option<(u32, bool)> {
        if let Some(&slot) = self.by_key.get(&key) {
            if let Some((_, _, users)) = self.slots[slot as usize].as_mut() {
                *users += 1;
            }
            return Some((slot, false));
        }
        let slot = match self.free.pop() {
            Some(slot) => slot,
            None if self.slots.len() < self.capacity => {
                self.slots.push(None);
                texels.resize(self.slots.len() * self.texels_per_slot, Vec4::ZERO);
                self.slots.len() as u32 - 1
            }
            None => return None,
        };
        self.slots[slot as usize] = Some((key.clone(), value(), 1));
        self.by_key.insert(key, slot);
        Some((slot, true))
    }

    /// One user fewer of `slot`; whether that freed it (its key then takes a new slot).
    pub(crate) fn unuse(&mut self, slot: u32) -> bool {
        let Some((key, _, users)) = self.slots.get_mut(slot as usize).and_then(Option::as_mut)
        else {
            return false;
        };
        *users -= 1;
        if *users > 0 {
            return false;
        }
        self.by_key.remove(key);
        self.slots[slot as usize] = None;
        self.free.push(slot);
        true
    }
}
