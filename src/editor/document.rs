//! The document an editor works on: one preset, where it lives on disk, whether it has unsaved
//! changes, and the view-only state (muted and soloed layers, the selected layer and key) that
//! is not part of the file.

use std::path::PathBuf;

use bevy::math::{DQuat, DVec3};

use super::error::EditError;
use super::param::ProfileParam;
use crate::model::{Badf, Blend, Key, LayerKey, MAX_KEYS, MAX_LAYERS, Profile, ShadingType};
use crate::model::{Layer, Rgba};
use crate::preset::{Preset, PresetFile};

/// The preset being edited and the editor's view of it.
///
/// Every edit goes through [`EditorDocument::edit`] (or a method built on it), which validates
/// the whole preset as the loader would and refuses an invalid result: the document always holds
/// a preset that saves and loads back. Muting and solo change only what is drawn
/// ([`EditorDocument::displayed`]), never the file.
#[derive(Clone, Debug)]
pub struct EditorDocument {
    pub(super) preset: Preset,
    /// The preset as last saved or loaded (`None`: never saved).
    pub(super) saved: Option<Preset>,
    pub(super) path: Option<PathBuf>,
    muted: Vec<bool>,
    solo: Option<usize>,
    /// The layer the panels and isocurves show.
    pub selected_layer: Option<usize>,
    /// The key whose values layer edits write (`None`: the base values).
    pub selected_key: Option<usize>,
}

impl EditorDocument {
    /// A document for `preset`, not yet saved anywhere (so it counts as changed).
    pub fn new(preset: Preset) -> Self {
        let n = preset.badf.layers.len();
        Self {
            preset,
            saved: None,
            path: None,
            muted: vec![false; n],
            solo: None,
            selected_layer: (n > 0).then_some(0),
            selected_key: None,
        }
    }

    /// The paper's starting point for an artist: one diffuse Lambert layer over a dark
    /// background, which the artist then refines (a new document with no file; untouched, it
    /// has no unsaved changes, so closing it does not ask).
    pub fn starter() -> Self {
        let layer = Layer {
            light: DVec3::new(0.3, 0.5, 1.0),
            shading: ShadingType::Diffuse,
            profile: Profile::LAMBERT,
            color: Rgba::new(0.85, 0.55, 0.35, 1.0),
            blend: Blend::Add,
            shape: None,
        };
        let mut doc = Self::new(Preset {
            name: "Untitled".into(),
            badf: Badf {
                background: Rgba::new(0.08, 0.08, 0.1, 1.0),
                layers: vec![layer],
            },
            frame: Default::default(),
            keys: Default::default(),
        });
        doc.saved = Some(doc.preset.clone());
        doc
    }

    /// The preset as edited.
    pub fn preset(&self) -> &Preset {
        &self.preset
    }

    /// Applies `change` to a copy of the preset and keeps the result only if it is a valid
    /// preset (the loader's own checks, messages in the file's units); otherwise the document is
    /// unchanged and the error names the field.
    ///
    /// An edit that changes the number of layers unmutes them all and ends solo (the editor's
    /// own layer operations keep both in step instead).
    pub fn edit(&mut self, change: impl FnOnce(&mut Preset)) -> Result<(), EditError> {
        let before = self.preset.badf.layers.len();
        self.apply(change)?;
        let n = self.preset.badf.layers.len();
        if n != before {
            self.muted = vec![false; n];
            self.solo = None;
            self.selected_layer = self.selected_layer.filter(|&i| i < n);
        }
        Ok(())
    }

    /// [`EditorDocument::edit`] without the view-state bookkeeping.
    fn apply(&mut self, change: impl FnOnce(&mut Preset)) -> Result<(), EditError> {
        let mut next = self.preset.clone();
        change(&mut next);
        PresetFile::from_preset(&next)
            .to_preset(&next.name)
            .map_err(EditError::Invalid)?;
        self.preset = next;
        Ok(())
    }

    fn check_layer(&self, index: usize) -> Result<(), EditError> {
        let count = self.preset.badf.layers.len();
        if index < count {
            Ok(())
        } else {
            Err(EditError::NoSuch {
                what: "layer",
                index,
                count,
            })
        }
    }

    fn check_key(&self, index: usize) -> Result<(), EditError> {
        let count = self.preset.keys.keys.len();
        if index < count {
            Ok(())
        } else {
            Err(EditError::NoSuch {
                what: "key",
                index,
                count,
            })
        }
    }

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
            for key in &mut p.keys.keys {
                if index < key.layers.len() {
                    key.layers.insert(index, LayerKey::default());
                }
            }
        })?;
        self.muted.insert(index, false);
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
            for key in &mut p.keys.keys {
                if index < key.layers.len() {
                    key.layers.remove(index);
                }
            }
        })?;
        self.muted.remove(index);
        self.solo = match self.solo {
            Some(s) if s == index => None,
            Some(s) if s > index => Some(s - 1),
            s => s,
        };
        let n = self.preset.badf.layers.len();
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
            for key in &mut p.keys.keys {
                key.layers.resize(n, LayerKey::default());
                let k = key.layers.remove(from);
                key.layers.insert(to, k);
                while key.layers.last() == Some(&LayerKey::default()) {
                    key.layers.pop();
                }
            }
        })?;
        let m = self.muted.remove(from);
        self.muted.insert(to, m);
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

    /// Selects the layer the panels and isocurves show (`None`: none).
    pub fn select_layer(&mut self, index: Option<usize>) -> Result<(), EditError> {
        if let Some(i) = index {
            self.check_layer(i)?;
        }
        self.selected_layer = index;
        Ok(())
    }

    /// Selects the key layer edits write to (`None`: the base values).
    pub fn select_key(&mut self, index: Option<usize>) -> Result<(), EditError> {
        if let Some(k) = index {
            self.check_key(k)?;
        }
        self.selected_key = index;
        Ok(())
    }

    /// Mutes or unmutes layer `index` (drawn as if absent; still saved).
    pub fn set_muted(&mut self, index: usize, muted: bool) -> Result<(), EditError> {
        self.check_layer(index)?;
        self.muted[index] = muted;
        Ok(())
    }

    /// Whether layer `index` is muted.
    pub fn is_muted(&self, index: usize) -> bool {
        self.muted.get(index).copied().unwrap_or(false)
    }

    /// Solos layer `index` (only it is drawn, over the background), or ends solo with `None`.
    pub fn set_solo(&mut self, index: Option<usize>) -> Result<(), EditError> {
        if let Some(i) = index {
            self.check_layer(i)?;
        }
        self.solo = index;
        Ok(())
    }

    /// The soloed layer.
    pub fn solo(&self) -> Option<usize> {
        self.solo
    }

    /// The BADF to draw: the preset's, less muted layers, or only the soloed one. Keys are
    /// carried over for the layers that remain.
    pub fn displayed(&self) -> Preset {
        let keep: Vec<bool> = (0..self.preset.badf.layers.len())
            .map(|i| match self.solo {
                Some(s) => i == s,
                None => !self.is_muted(i),
            })
            .collect();
        let mut p = self.preset.clone();
        retain_kept(&mut p.badf.layers, &keep);
        for key in &mut p.keys.keys {
            retain_kept(&mut key.layers, &keep);
        }
        p
    }

    /// The layer as the editor shows it: with the selected key's values when a key is
    /// selected, the base values otherwise.
    pub fn layer_view(&self, index: usize) -> Option<Layer> {
        let base = self.preset.badf.layers.get(index)?;
        Some(
            match self.selected_key.and_then(|k| self.preset.keys.keys.get(k)) {
                Some(key) => key.layer(index, base),
                None => base.clone(),
            },
        )
    }

    /// Replaces layer `index` as the editor shows it: the base layer, or — with a key selected
    /// — that key's values for the layer (only the values that differ from the base are
    /// written to the key; shading type and blend always go to the base).
    pub fn set_layer(&mut self, index: usize, layer: Layer) -> Result<(), EditError> {
        self.check_layer(index)?;
        match self.selected_key {
            None => self.edit(|p| p.badf.layers[index] = layer),
            Some(k) => {
                self.check_key(k)?;
                self.edit(|p| {
                    let base = p.badf.layers[index].clone();
                    p.badf.layers[index].shading = layer.shading;
                    p.badf.layers[index].blend = layer.blend;
                    let key = &mut p.keys.keys[k];
                    if key.layers.len() <= index {
                        key.layers.resize(index + 1, LayerKey::default());
                    }
                    let differs = |a: f64, b: f64| (a != b).then_some(a);
                    let lk = &mut key.layers[index];
                    lk.light = (layer.light != base.light).then_some(layer.light);
                    lk.offset = differs(layer.profile.offset, base.profile.offset);
                    lk.fall_off = differs(layer.profile.fall_off, base.profile.fall_off);
                    lk.cut_off = differs(layer.profile.cut_off, base.profile.cut_off);
                    lk.color = (layer.color != base.color).then_some(layer.color);
                    let (s, b) = (layer.effective_shape(), base.effective_shape());
                    let keyed_shape = layer.shape.is_some();
                    lk.slope = (keyed_shape && s.slope != b.slope).then_some(s.slope);
                    lk.shape_offset = (keyed_shape && s.offset != b.offset).then_some(s.offset);
                    lk.convex = (keyed_shape && s.convex != b.convex).then_some(s.convex);
                    lk.concave = (keyed_shape && s.concave != b.concave).then_some(s.concave);
                })
            }
        }
    }

    /// Sets one profile parameter of layer `index` to `value` (rad), pushing the other two to
    /// keep offset ≤ fall-off ≤ cut-off: what dragging an isocurve does.
    pub fn set_profile_param(
        &mut self,
        index: usize,
        param: ProfileParam,
        value: f64,
    ) -> Result<(), EditError> {
        self.check_layer(index)?;
        let mut layer = self.layer_view(index).expect("a checked layer");
        layer.profile = param.set(layer.profile, value);
        self.set_layer(index, layer)
    }

    /// Turns the illumination frame by `rotation` (applied after the current rotation, in the
    /// frame's space): what dragging on the viewport does.
    pub fn rotate_frame(&mut self, rotation: DQuat) -> Result<(), EditError> {
        self.edit(|p| p.frame.rotation = (rotation * p.frame.rotation).normalize())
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
        self.edit(|p| {
            p.keys.keys.push(Key {
                direction,
                layers: Vec::new(),
            })
        })?;
        let k = self.preset.keys.keys.len() - 1;
        self.selected_key = Some(k);
        Ok(k)
    }

    /// Removes key `index`; the selection returns to the base values.
    pub fn remove_key(&mut self, index: usize) -> Result<(), EditError> {
        self.check_key(index)?;
        self.edit(|p| {
            p.keys.keys.remove(index);
        })?;
        self.selected_key = None;
        Ok(())
    }

    /// Renames the preset.
    pub fn rename(&mut self, name: impl Into<String>) -> Result<(), EditError> {
        let name = name.into();
        self.edit(|p| p.name = name)
    }
}

/// Keeps the items whose flag in `keep` is set (items past its end are kept): the layers shown,
/// and their values at each key.
fn retain_kept<T>(items: &mut Vec<T>, keep: &[bool]) {
    let mut i = 0;
    items.retain(|_| {
        i += 1;
        keep.get(i - 1).copied().unwrap_or(true)
    });
}
