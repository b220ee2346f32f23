//! The document's scalar key axis ([`crate::model::KeyAxis`]): its source, and its keys added,
//! removed and selected.

use super::{EditorDocument, check_index};
use crate::editor::error::EditError;
use crate::model::{AxisKey, AxisSource, KeyAxis, MAX_AXIS_KEYS};

impl EditorDocument {
    /// The keys' axis source, if they have an axis.
    pub fn axis_source(&self) -> Option<AxisSource> {
        self.preset.keys.axis.as_ref().map(|a| a.source)
    }

    /// Gives the keys an axis of `source` (`None`: no axis, its keys dropped). A new axis gets
    /// one key, at the start of the source's range, with no values of its own (the look does
    /// not change); an existing one keeps its keys, if they are valid for the new source
    /// (else the change is refused: e.g. `Depth` keys lie in [0, 1]).
    pub fn set_axis_source(&mut self, source: Option<AxisSource>) -> Result<(), EditError> {
        self.edit(|p| {
            p.keys.axis = source.map(|source| match p.keys.axis.take() {
                Some(axis) => KeyAxis { source, ..axis },
                None => KeyAxis {
                    source,
                    keys: vec![AxisKey {
                        at: 0.0,
                        layers: Vec::new(),
                    }],
                },
            });
        })?;
        let n = self.preset.keys.axis.as_ref().map_or(0, |a| a.keys.len());
        self.selected_axis_key = self.selected_axis_key.filter(|&m| m < n);
        Ok(())
    }

    /// Adds an axis key at `at` (in the axis' unit: s ∈ [0, 1] for `Depth`, seconds for `Time`,
    /// the value for `Value`), in order, with no values of its own; selects it and returns its
    /// index. Refused without an axis, past [`MAX_AXIS_KEYS`], or where a key already is.
    pub fn add_axis_key(&mut self, at: f64) -> Result<usize, EditError> {
        let count = self.preset.keys.axis.as_ref().map_or(0, |a| a.keys.len());
        if self.preset.keys.axis.is_none() {
            return Err(EditError::NoSuch {
                what: "key axis",
                index: 0,
                count: 0,
            });
        }
        if count >= MAX_AXIS_KEYS {
            return Err(EditError::Full {
                what: "axis keys",
                max: MAX_AXIS_KEYS,
            });
        }
        let keys = &self.preset.keys.axis.as_ref().expect("checked").keys;
        let m = keys.partition_point(|k| k.at < at);
        self.edit(|p| {
            let axis = p.keys.axis.as_mut().expect("checked");
            axis.keys.insert(
                m,
                AxisKey {
                    at,
                    layers: Vec::new(),
                },
            );
        })?;
        self.selected_axis_key = Some(m);
        self.selected_key = None;
        Ok(m)
    }

    /// Removes axis key `index` (the last one goes with its axis); the selection returns to the
    /// base values.
    pub fn remove_axis_key(&mut self, index: usize) -> Result<(), EditError> {
        self.check_axis_key(index)?;
        self.edit(|p| {
            let axis = p.keys.axis.as_mut().expect("checked");
            axis.keys.remove(index);
            if axis.keys.is_empty() {
                p.keys.axis = None;
            }
        })?;
        self.selected_axis_key = None;
        Ok(())
    }

    /// Selects the axis key that layer edits write to (`None`: back to the key direction or
    /// base values); selecting one deselects the key direction.
    pub fn select_axis_key(&mut self, index: Option<usize>) -> Result<(), EditError> {
        if let Some(m) = index {
            self.check_axis_key(m)?;
            self.selected_key = None;
        }
        self.selected_axis_key = index;
        Ok(())
    }

    pub(super) fn check_axis_key(&self, index: usize) -> Result<(), EditError> {
        let count = self.preset.keys.axis.as_ref().map_or(0, |a| a.keys.len());
        check_index("axis key", index, count)
    }
}
