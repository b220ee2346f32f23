//! Directional control on the GPU side: the [`BadfKeys`] component, and the off-frame solve and
//! cache of key weights, bound to each keyed material as a data texture.
//!
//! The weights depend only on the key directions and the sphere level, so they are solved once
//! per key set (on the async compute pool, never in a frame) and shared by every material with
//! that key set. The per-frame work is in the shader: ω from the view (per camera, per object),
//! its triangle found in O(1), the weights blended there. Materials without keys run none of it
//! (no `BADF_KEYS` shader def) and cost nothing in these systems unless they change.

use bevy::platform::collections::{HashMap, HashSet};
use bevy::prelude::*;
use bevy::tasks::{AsyncComputeTaskPool, Task, block_on, futures_lite::future};

use super::BadfMaterial;
use crate::data_texture::data_image;
use crate::keys::{KeyError, KeyWeights, pack_weights};
use crate::model::Keys;

/// Key directions of this entity's [`BadfMaterial`]: written into the material when they
/// differ (entities sharing a material share its keys; the first one's win).
#[derive(Component, Reflect, Clone, Debug, Default, PartialEq)]
#[reflect(Component, Debug, Clone, Default)]
pub struct BadfKeys(pub Keys);

/// Identity of a key set: its level and unit directions (bit patterns).
type KeySetId = (u32, Vec<[u64; 3]>);

fn key_set_id(keys: &Keys) -> KeySetId {
    let dirs = keys
        .keys
        .iter()
        .map(|k| k.direction.normalize_or_zero().to_array().map(f64::to_bits))
        .collect();
    (keys.level, dirs)
}

/// Solved and pending key sets.
#[derive(Resource, Default)]
pub struct KeyWeightCache {
    ready: HashMap<KeySetId, Handle<Image>>,
    pending: HashMap<KeySetId, Task<Result<Vec<f32>, KeyError>>>,
    waiting: HashMap<KeySetId, HashSet<AssetId<BadfMaterial>>>,
}

impl KeyWeightCache {
    /// Whether a solve is still running.
    pub fn is_solving(&self) -> bool {
        !self.pending.is_empty()
    }
}

/// The most solved key sets kept; past it, sets no material uses are dropped.
const CACHE_SIZE: usize = 64;

/// Entities whose keys or material changed.
type KeysOrMaterialChanged = Or<(Changed<BadfKeys>, Changed<MeshMaterial3d<BadfMaterial>>)>;

/// Writes each entity's [`BadfKeys`] into its material (a [`crate::BadfPlugin`] system, in
/// `PostUpdate`; public for custom schedules and the benchmarks). It visits only entities whose
/// keys or material changed: a frame with no such entity costs no work.
pub fn apply_key_components(
    sources: Query<(&BadfKeys, &MeshMaterial3d<BadfMaterial>), KeysOrMaterialChanged>,
    mut materials: ResMut<Assets<BadfMaterial>>,
) {
    for (keys, material) in &sources {
        if materials
            .get(material.id())
            .is_some_and(|m| m.keys != keys.0)
            && let Some(mut m) = materials.get_mut(material.id())
        {
            m.keys = keys.0.clone();
        }
    }
}

/// Starts a solve for every changed material whose key set is new, binds solved weights, and
/// binds none (`None`) while a material's key set is unsolved (a [`crate::BadfPlugin`]
/// system, in `PostUpdate`). It reads only this frame's material asset events and polls running
/// solves: a frame with neither costs no work.
pub fn update_key_weights(
    mut events: MessageReader<AssetEvent<BadfMaterial>>,
    mut materials: ResMut<Assets<BadfMaterial>>,
    mut images: ResMut<Assets<Image>>,
    mut cache: ResMut<KeyWeightCache>,
) {
    for event in events.read() {
        let (AssetEvent::Added { id } | AssetEvent::Modified { id }) = *event else {
            continue;
        };
        let Some(material) = materials.get(id) else {
            continue;
        };
        let wanted = if material.keys.is_empty() {
            None
        } else {
            let set = key_set_id(&material.keys);
            match cache.ready.get(&set) {
                Some(handle) => Some(handle.clone()),
                None => {
                    cache.waiting.entry(set.clone()).or_default().insert(id);
                    if !cache.pending.contains_key(&set) {
                        let dirs = material.keys.directions();
                        let level = material.keys.level;
                        let task = AsyncComputeTaskPool::get().spawn(async move {
                            KeyWeights::new(&dirs, level).map(|w| pack_weights(&w))
                        });
                        cache.pending.insert(set, task);
                    }
                    None
                }
            }
        };
        if material.key_weights != wanted
            && let Some(mut m) = materials.get_mut(id)
        {
            m.key_weights = wanted;
        }
    }
    finish_solves(&mut cache, &mut materials, &mut images);
}

/// Binds the weights of every finished solve to the materials still waiting for them, and
/// caches them (dropping sets no material uses when the cache is full).
fn finish_solves(
    cache: &mut KeyWeightCache,
    materials: &mut Assets<BadfMaterial>,
    images: &mut Assets<Image>,
) {
    if !cache.is_solving() {
        return;
    }
    let done: Vec<KeySetId> = cache
        .pending
        .iter_mut()
        .filter_map(|(set, task)| task.is_finished().then(|| set.clone()))
        .collect();
    for set in done {
        let Some(task) = cache.pending.remove(&set) else {
            continue;
        };
        let waiting = cache.waiting.remove(&set).unwrap_or_default();
        match block_on(future::poll_once(task)).expect("finished task") {
            Ok(data) => {
                let handle = images.add(data_image(&data, false));
                for id in waiting {
                    let still = materials
                        .get(id)
                        .is_some_and(|m| !m.keys.is_empty() && key_set_id(&m.keys) == set);
                    if still && let Some(mut m) = materials.get_mut(id) {
                        m.key_weights = Some(handle.clone());
                    }
                }
                if cache.ready.len() >= CACHE_SIZE {
                    let used: HashSet<AssetId<Image>> = materials
                        .iter()
                        .filter_map(|(_, m)| m.key_weights.as_ref().map(Handle::id))
                        .collect();
                    cache.ready.retain(|_, h| used.contains(&h.id()));
                }
                cache.ready.insert(set, handle);
            }
            Err(err) => {
                for id in waiting {
                    error!("BadfMaterial {id}: {err}; drawing its base values");
                }
            }
        }
    }
}
