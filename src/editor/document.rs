//! The document an editor works on: one preset, where it lives on disk and the text it was
//! read from, whether it has unsaved changes, and the view-only state (muted and soloed layers,
//! the selected layer and key) that is not part of the file. The list operations on layers and
//! keys are in [`layers`].

use std::path::PathBuf;

use bevy::math::{DQuat, DVec3};

use super::error::EditError;
use super::param::ProfileParam;
use crate::model::{Badf, Blend, Layer, LayerKey, Profile, Rgba, SceneLight, ShadingType};
use crate::preset::{FieldError, Preset, PresetFile, PresetProblem};

mod axis;
mod layers;

/// The text a document was opened from or last saved as, and the preset that text stands for:
/// what saving writes over ([`crate::preset::rewrite`]).
#[derive(Clone, Debug)]
pub(super) struct Source {
    /// The file's text.
    pub text: String,
    /// The preset parsed from it (or, after a save, the preset it was written for).
    pub preset: Preset,
}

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
    /// The file's text as opened or last saved (`None`: never saved).
    pub(super) source: Option<Source>,
    /// For each layer, the index of the source text's layer it is (`None`: added since); a
    /// list of another length is unknown, and saving matches the layers by content.
    pub(super) layer_origin: Vec<Option<usize>>,
    /// For each key, the index of the source text's key it is (as `layer_origin`).
    pub(super) key_origin: Vec<Option<usize>>,
    muted: Vec<bool>,
    solo: Option<usize>,
    /// The layer the panels and isocurves show.
    pub selected_layer: Option<usize>,
    /// The key whose values layer edits write (`None`: the base values).
    pub selected_key: Option<usize>,
    /// The axis key whose values layer edits write, instead of `selected_key`'s (`None`: the
    /// key direction's or the base values).
    pub selected_axis_key: Option<usize>,
}

impl EditorDocument {
    /// A document for `preset`, not yet saved anywhere (so it counts as changed).
    pub fn new(preset: Preset) -> Self {
        let n = preset.badf.layers.len();
        let k = preset.keys.keys.len();
        Self {
            preset,
            saved: None,
            path: None,
            source: None,
            layer_origin: vec![None; n],
            key_origin: vec![None; k],
            muted: vec![false; n],
            solo: None,
            selected_layer: (n > 0).then_some(0),
            selected_key: None,
            selected_axis_key: None,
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
            scene: Default::default(),
            color_source: Default::default(),
            warp: None,
            textures: Default::default(),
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
    /// own layer operations keep both in step instead); one that changes the number of layers
    /// or keys also forgets which of the file's layers or keys they are, so saving matches them
    /// by content (their comments stay with the unchanged ones).
    pub fn edit(&mut self, change: impl FnOnce(&mut Preset)) -> Result<(), EditError> {
        let before = (self.preset.badf.layers.len(), self.preset.keys.keys.len());
        self.apply(change)?;
        let n = self.preset.badf.layers.len();
        if n != before.0 {
            self.muted = vec![false; n];
            self.solo = None;
            self.selected_layer = self.selected_layer.filter(|&i| i < n);
            self.layer_origin.clear();
        }
        if self.preset.keys.keys.len() != before.1 {
            self.key_origin.clear();
        }
        Ok(())
    }

    /// Makes `text`, which stands for `preset`, the text saving writes over; every layer and
    /// key is again the one at its own index there.
    pub(super) fn set_source(&mut self, text: String, preset: Preset) {
        self.layer_origin = (0..preset.badf.layers.len()).map(Some).collect();
        self.key_origin = (0..preset.keys.keys.len()).map(Some).collect();
        self.source = Some(Source { text, preset });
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
        check_index("layer", index, self.preset.badf.layers.len())
    }

    fn check_key(&self, index: usize) -> Result<(), EditError> {
        check_index("key", index, self.preset.keys.keys.len())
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
        self.selected_axis_key = None;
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
        for layers in p.keys.layer_values_mut() {
            retain_kept(layers, &keep);
        }
        p
    }

    /// The layer as the editor shows it: with the selected key's values when a key is
    /// selected, the base values otherwise.
    pub fn layer_view(&self, index: usize) -> Option<Layer> {
        let base = self.preset.badf.layers.get(index)?;
        let axis_key = self
            .selected_axis_key
            .and_then(|m| self.preset.keys.axis.as_ref()?.keys.get(m));
        if let Some(key) = axis_key {
            return Some(key.layer(index, base));
        }
        Some(
            match self.selected_key.and_then(|k| self.preset.keys.keys.get(k)) {
                Some(key) => key.layer(index, base),
                None => base.clone(),
            },
        )
    }

    /// Replaces layer `index` as the editor shows it: the base layer, or — with a key or an
    /// axis key selected — that key's values for the layer (only the values that differ from
    /// the base are written to the key; shading type, blend and light binding always go to the
    /// base).
    pub fn set_layer(&mut self, index: usize, layer: Layer) -> Result<(), EditError> {
        self.check_layer(index)?;
        if let Some(m) = self.selected_axis_key {
            self.check_axis_key(m)?;
            return self.edit(|p| {
                let base = set_unkeyed(&mut p.badf.layers[index], &layer);
                let axis = p.keys.axis.as_mut().expect("a checked axis key");
                write_key_values(&mut axis.keys[m].layers, index, &layer, &base);
            });
        }
        match self.selected_key {
            None => self.edit(|p| p.badf.layers[index] = layer),
            Some(k) => {
                self.check_key(k)?;
                self.edit(|p| {
                    let base = set_unkeyed(&mut p.badf.layers[index], &layer);
                    write_key_values(&mut p.keys.keys[k].layers, index, &layer, &base);
                })
            }
        }
    }

    /// The light binding of layer `index`: where its light comes from (the illumination
    /// frame or a scene light) and how it responds to a scene light.
    pub fn light_binding(&self, index: usize) -> Option<SceneLight> {
        self.preset.badf.layers.get(index).map(|l| l.scene)
    }

    /// Binds layer `index` to a light: its source (the illumination frame's fixed direction,
    /// the sun, a channel, the point or spot lights) and, for a scene light, whether it takes
    /// the light's tint, intensity and shadows. Bindings are not keyed: with a key selected it
    /// is still the base layer's. The layer's own direction `light` is kept (unused while the
    /// layer is bound), so binding it back to the frame restores it.
    ///
    /// A channel past `MAX_CHANNELS − 1` is refused with the file's field,
    /// `layers[i].source`, and the allowed range; the document is then unchanged.
    pub fn set_light_binding(
        &mut self,
        index: usize,
        binding: SceneLight,
    ) -> Result<(), EditError> {
        self.check_layer(index)?;
        binding.validate().map_err(|e| {
            EditError::Invalid(FieldError {
                path: format!("layers[{index}].source"),
                problem: PresetProblem::Invalid(e.kind.in_degrees()),
            })
        })?;
        self.edit(|p| p.badf.layers[index].scene = binding)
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
    /// frame's space): what dragging on the viewport does. The frame's Euler angles are kept
    /// to multiples of [`FRAME_ANGLE_STEP_DEGREES`](crate::preset::FRAME_ANGLE_STEP_DEGREES)
    /// (0.01°, [`round_frame_rotation`](crate::preset::round_frame_rotation)), so a save writes
    /// them as the editor shows them.
    pub fn rotate_frame(&mut self, rotation: DQuat) -> Result<(), EditError> {
        self.edit(|p| {
            p.frame.rotation = crate::preset::round_frame_rotation(rotation * p.frame.rotation)
        })
    }

    /// Renames the preset.
    pub fn rename(&mut self, name: impl Into<String>) -> Result<(), EditError> {
        let name = name.into();
        self.edit(|p| p.name = name)
    }
}

/// Gives `base` the values of `layer` that are never keyed (shading type, blend, light
/// binding, warp, textures); returns `base` as it was.
fn set_unkeyed(base: &mut Layer, layer: &Layer) -> Layer {
    let before = base.clone();
    base.shading = layer.shading;
    base.blend = layer.blend;
    base.scene = layer.scene;
    base.warp = layer.warp;
    base.textures = layer.textures.clone();
    before
}

/// Writes into a key's values per layer (`layers`) layer `index`'s values of `layer` that
/// differ from `base` (the others are left out, so they follow the base).
fn write_key_values(layers: &mut Vec<LayerKey>, index: usize, layer: &Layer, base: &Layer) {
    if layers.len() <= index {
        layers.resize(index + 1, LayerKey::default());
    }
    let differs = |a: f64, b: f64| (a != b).then_some(a);
    let lk = &mut layers[index];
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

/// `Ok` when `index` is below `count`, else the error naming `what`.
fn check_index(what: &'static str, index: usize, count: usize) -> Result<(), EditError> {
    if index < count {
        Ok(())
    } else {
        Err(EditError::NoSuch { what, index, count })
    }
}
