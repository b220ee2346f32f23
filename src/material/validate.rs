//! Keeps every [`BadfMaterial`] valid: each time one is added or changed (by code, an
//! inspector or a reload) its BADF, keys, surface and alpha mode are validated; an invalid one
//! is logged with the field path and what is allowed, and the last valid state of that
//! material is put back, so a running app keeps its last good look.

use bevy::platform::collections::HashMap;
use bevy::prelude::*;

use super::BadfMaterial;
use super::surface::BadfSurface;
use crate::model::{Badf, Keys};

/// What validation covers of a material: its BADF, keys, surface and alpha mode.
#[derive(Clone, Debug, PartialEq)]
pub struct ValidatedState {
    /// The BADF.
    pub badf: Badf,
    /// The key directions.
    pub keys: Keys,
    /// The textured surface's factors and textures.
    pub surface: BadfSurface,
    /// The alpha mode (its mask cut-off).
    pub alpha_mode: AlphaMode,
}

impl ValidatedState {
    fn of(m: &BadfMaterial) -> Self {
        Self {
            badf: m.badf.clone(),
            keys: m.keys.clone(),
            surface: m.surface.clone(),
            alpha_mode: m.alpha_mode,
        }
    }

    fn restore(self, m: &mut BadfMaterial) {
        m.badf = self.badf;
        m.keys = self.keys;
        m.surface = self.surface;
        m.alpha_mode = self.alpha_mode;
    }
}

/// The last valid state of each material (what [`keep_last_good_badf`] restores).
#[derive(Resource, Default, Debug)]
pub struct LastGoodBadfs(HashMap<AssetId<BadfMaterial>, ValidatedState>);

impl LastGoodBadfs {
    /// The last valid BADF, keys, surface and alpha mode of material `id`, if it had any.
    pub fn get(&self, id: AssetId<BadfMaterial>) -> Option<&ValidatedState> {
        self.0.get(&id)
    }
}

/// Validates added and changed materials; see the module docs. A
/// [`BadfMaterialPlugin`](super::BadfMaterialPlugin) system in `PostUpdate`, public for custom
/// schedules and tests.
pub fn keep_last_good_badf(
    mut events: MessageReader<AssetEvent<BadfMaterial>>,
    mut materials: ResMut<Assets<BadfMaterial>>,
    mut last_good: ResMut<LastGoodBadfs>,
) {
    for event in events.read() {
        match *event {
            AssetEvent::Added { id } | AssetEvent::Modified { id } => {
                let Some(material) = materials.get(id) else {
                    continue;
                };
                match material.validate() {
                    Ok(()) => {
                        let state = ValidatedState::of(material);
                        if last_good.0.get(&id) != Some(&state) {
                            last_good.0.insert(id, state);
                        }
                    }
                    Err(err) => {
                        if let Some(state) = last_good.0.get(&id).cloned() {
                            error!("BadfMaterial {id}: {err}; keeping its last valid state");
                            if let Some(mut m) = materials.get_mut(id) {
                                state.restore(&mut m);
                            }
                        } else {
                            error!(
                                "BadfMaterial {id}: {err}; it has no valid BADF to keep, so it \
                                 is drawn with out-of-range values clamped"
                            );
                        }
                    }
                }
            }
            AssetEvent::Removed { id } => {
                last_good.0.remove(&id);
            }
            AssetEvent::Unused { .. } | AssetEvent::LoadedWithDependencies { .. } => {}
        }
    }
}
