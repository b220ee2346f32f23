//! Keeps every [`BadfMaterial`] valid: each time one is added or changed (by code, an
//! inspector or a reload) its BADF is validated; an invalid one is logged with the field path
//! and what is allowed, and the last valid BADF of that material is put back, so a running app
//! keeps its last good look.

use bevy::platform::collections::HashMap;
use bevy::prelude::*;

use super::BadfMaterial;
use crate::model::{Badf, Keys};

/// The last valid BADF and keys of each material (what [`keep_last_good_badf`] restores).
#[derive(Resource, Default, Debug)]
pub struct LastGoodBadfs(HashMap<AssetId<BadfMaterial>, (Badf, Keys)>);

impl LastGoodBadfs {
    /// The last valid BADF and keys of material `id`, if it had any.
    pub fn get(&self, id: AssetId<BadfMaterial>) -> Option<&(Badf, Keys)> {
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
                        let state = (material.badf.clone(), material.keys.clone());
                        if last_good.0.get(&id) != Some(&state) {
                            last_good.0.insert(id, state);
                        }
                    }
                    Err(err) => {
                        if let Some((badf, keys)) = last_good.0.get(&id).cloned() {
                            error!("BadfMaterial {id}: {err}; keeping its last valid BADF");
                            if let Some(mut m) = materials.get_mut(id) {
                                m.badf = badf;
                                m.keys = keys;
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
