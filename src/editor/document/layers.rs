//! The document's list operations: layers added, removed and moved, keys added and removed.
//! Each keeps in step what is indexed by layer or key: the keys' values per layer, mute and
//! solo, the selection, and which layer or key of the source text each one is (so that saving
//! keeps their comments with them).

use bevy::math::DVec3;

use super::EditorDocument;
use crate::editor::error::EditError;
use crate::model::{Key, Layer, LayerKey, MAX_KEYS, MAX_LAYERS};

impl EditorDocument {
    /// Inserts `layer` at `index` (clamped to the top), selects it, and returns its index.
    pub fn add_layer(&mut self, index: usize, layer: Layer) -> Result<usize, EditError> {
        if self.preset.badf.layers.len() >= MAX_LAYERS {
            return Err(EditError::Full {
                what: "layers",
                max: MAX_LAYERS,
            });
        }
        let index = index.min(self.preset.badf.layers.len());
        self.apply(|p| {
            p.badf.layers.insert(index, layer);
            for layers in p.keys.layer_values_mut() {
                if index < layers.len() {
                    layers.insert(index, LayerKey::default());
                }
            }
        })?;
        self.muted.insert(index, false);
        let n = self.preset.badf.layers.len();
        insert_origin(&mut self.layer_origin, index, n);
        self.solo = self.solo.map(|s| if s >= index { s + 1 } else { s });
        self.selected_layer = Some(index);
        Ok(index)
    }

    /// Removes layer `index` (and its values at every key).
    pub fn remove_layer(&mut self, index: usize) -> Result<Layer, EditError> {
        self.check_layer(index)?;
        let removed = self.preset.badf.layers[index].clone();
        self.apply(|p| {
            p.badf.layers.remove(index);
            for layers in p.keys.layer_values_mut() {
                if index < layers.len() {
                    layers.remove(index);
                }
            }
        })?;
        self.muted.remove(index);
        let n = self.preset.badf.layers.len();
        remove_origin(&mut self.layer_origin, index, n);
        self.solo = match self.solo {
            Some(s) if s == index => None,
            Some(s) if s > index => Some(s - 1),
            s => s,
        };
        self.selected_layer = (n > 0).then(|| index.min(n - 1));
        Ok(removed)
    }

    /// Moves layer `from` to position `to` (both layer indices, bottom first); its key values,
    /// mute state and the selection move with it.
    pub fn move_layer(&mut self, from: usize, to: usize) -> Result<(), EditError> {
        self.check_layer(from)?;
        self.check_layer(to)?;
        self.apply(|p| {
            let layer = p.badf.layers.remove(from);
            p.badf.layers.insert(to, layer);
            let n = p.badf.layers.len();
            for layers in p.keys.layer_values_mut() {
                layers.resize(n, LayerKey::default());
                let k = layers.remove(from);
                layers.insert(to, k);
                while layers.last() == Some(&LayerKey::default()) {
                    layers.pop();
                }
            }
        })?;
        let m = self.muted.remove(from);
        self.muted.insert(to, m);
        if self.layer_origin.len() == self.preset.badf.layers.len() {
            let o = self.layer_origin.remove(from);
            self.layer_origin.insert(to, o);
        }
        let moved = |i: usize| {
            if i == from {
                to
            } else if from < i && i <= to {
                i - 1
            } else if to <= i && i < from {
                i + 1
            } else {
                i
            }
        };
        self.solo = self.solo.map(moved);
        self.selected_layer = self.selected_layer.map(moved);
        Ok(())
    }

    /// Adds a key at `direction` (in the space of the keys' source: the current light or view
    /// direction), selects it, and returns its index. The key starts with no values of its own,
    /// so the look does not change until a layer is edited with it selected.
    pub fn add_key(&mut self, direction: DVec3) -> Result<usize, EditError> {
        if self.preset.keys.keys.len() >= MAX_KEYS {
            return Err(EditError::Full {
                what: "keys",
                max: MAX_KEYS,
            });
        }
        self.apply(|p| {
            p.keys.keys.push(Key {
                direction,
                layers: Vec::new(),
            })
        })?;
        let k = self.preset.keys.keys.len() - 1;
        insert_origin(&mut self.key_origin, k, k + 1);
        self.selected_key = Some(k);
        Ok(k)
    }

    /// Removes key `index`; the selection returns to the base values.
    pub fn remove_key(&mut self, index: usize) -> Result<(), EditError> {
        self.check_key(index)?;
        self.apply(|p| {
            p.keys.keys.remove(index);
        })?;
        let n = self.preset.keys.keys.len();
        remove_origin(&mut self.key_origin, index, n);
        self.selected_key = None;
        Ok(())
    }
}

/// A new item at `index` of a list now `count` long whose origins are `origin`. Origins
/// that are not one per item are unknown, and stay so.
fn insert_origin(origin: &mut Vec<Option<usize>>, index: usize, count: usize) {
    if origin.len() + 1 == count {
        origin.insert(index, None);
    }
}

/// Item `index` removed from a list now `count` long whose origins are `origin`.
fn remove_origin(origin: &mut Vec<Option<usize>>, index: usize, count: usize) {
    if origin.len() == count + 1 {
        origin.remove(index);
    }
}
