//! Directional control on the GPU side: the off-frame solve and cache of key weights, which
//! keyed materials bind as a data texture and the per-draw blend reads in f64.
//!
//! The weights depend only on the key directions and the sphere level, so they are solved once per
//! key set (on the async compute pool, never in a frame) and shared by every material and entity
//! ([`BadfKeys`](super::BadfKeys)) with that key set. The cache ([`KeyWeightCache`]) is the
//! plugin's own state, never written into the asset: the render world binds a material's weights
//! from [`KeyWeightImages`] (the solved sets, extracted when one is added) when it prepares the
//! material, and a finished solve asks for its waiting materials to be prepared again
//! ([`PrepareAgain`](super::PrepareAgain)). Until then a keyed material draws its base values.
//! Materials without keys run none of this (no `BADF_KEYS` shader def) and cost nothing in these
//! systems unless they change.

use bevy::platform::collections::{HashMap, HashSet};
use bevy::prelude::*;
use bevy::render::extract_resource::ExtractResource;
use bevy::tasks::{AsyncComputeTaskPool, Task, block_on, futures_lite::future};

use super::BadfMaterial;
use super::entity_keys::EntityKeySets;
use super::keyed_draws::{PerDrawKeyedMaterials, SolvedKeyWeights};
use super::reprepare::PrepareAgain;
use crate::data_texture::data_image;
use crate::keys::{KeyError, KeyWeights, pack_weights};
use crate::model::Keys;

/// Identity of a key set: its level and unit directions (bit patterns).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct KeySetId(u32, Vec<[u64; 3]>);

impl KeySetId {
    /// The identity of `keys`' set (`None` without keys).
    pub fn of(keys: &Keys) -> Option<Self> {
        (!keys.is_empty()).then(|| {
            let dirs = keys
                .directions()
                .iter()
                .map(|d| d.normalize_or_zero().to_array().map(f64::to_bits))
                .collect();
            Self(keys.level, dirs)
        })
    }
}

/// The solved key sets' weights (data textures, [`pack_weights`]), for the render world: a
/// material binds the image of its key set when it is prepared. Extracted when a set is added.
#[derive(Resource, ExtractResource, Clone, Debug, Default)]
pub struct KeyWeightImages(pub HashMap<KeySetId, Handle<Image>>);

impl KeyWeightImages {
    /// The solved weights of `keys`' set, if they are ready.
    pub fn get(&self, keys: &Keys) -> Option<&Handle<Image>> {
        KeySetId::of(keys).and_then(|set| self.0.get(&set))
    }
}

/// A finished solve: the weights (f64, for the CPU blend of per-draw keys) and their packed
/// data texture's values.
type Solved = (KeyWeights, Vec<f32>);

/// Solves still running, and the materials waiting for each.
#[derive(Resource, Default)]
pub struct KeyWeightCache {
    pending: HashMap<KeySetId, Task<Result<Solved, KeyError>>>,
    waiting: HashMap<KeySetId, HashSet<AssetId<BadfMaterial>>>,
}

impl KeyWeightCache {
    /// Whether a solve is still running.
    pub fn is_solving(&self) -> bool {
        !self.pending.is_empty()
    }

    /// Starts solving `keys`' set `set` (on the async compute pool) unless it is being solved.
    pub(crate) fn start(&mut self, set: KeySetId, keys: &Keys) {
        if self.pending.contains_key(&set) {
            return;
        }
        let dirs = keys.directions();
        let level = keys.level;
        let task = AsyncComputeTaskPool::get().spawn(async move {
            KeyWeights::new(&dirs, level).map(|w| {
                let packed = pack_weights(&w);
                (w, packed)
            })
        });
        self.pending.insert(set, task);
    }
}

/// The most solved key sets kept; past it, sets no material or entity uses are dropped.
const CACHE_SIZE: usize = 64;

/// Starts a solve for every added or changed material whose key set is neither solved nor being
/// solved (an entity's own keys start theirs when they are checked,
/// [`check_entity_keys`](super::check_entity_keys)), and, when a solve finishes, caches its weights
/// and asks for the materials waiting for it to be prepared again (a [`crate::BadfPlugin`] system,
/// in `PostUpdate`). It reads only this frame's material asset events and polls running solves: a
/// frame with neither costs no work. It writes no material.
#[allow(clippy::too_many_arguments)]
pub fn update_key_weights(
    mut events: MessageReader<AssetEvent<BadfMaterial>>,
    materials: Res<Assets<BadfMaterial>>,
    mut images: ResMut<Assets<Image>>,
    mut cache: ResMut<KeyWeightCache>,
    mut solved: ResMut<KeyWeightImages>,
    mut solved_f64: ResMut<SolvedKeyWeights>,
    mut per_draw: ResMut<PerDrawKeyedMaterials>,
    entity_keys: Res<EntityKeySets>,
    mut again: ResMut<PrepareAgain>,
) {
    for event in events.read() {
        if let AssetEvent::Removed { id } = *event {
            per_draw.0.remove(&id);
        }
        let (AssetEvent::Added { id } | AssetEvent::Modified { id }) = *event else {
            continue;
        };
        let Some(material) = materials.get(id) else {
            continue;
        };
        per_draw.update(id, material.keys.per_draw_entry());
        let Some(set) = KeySetId::of(&material.keys) else {
            continue;
        };
        if solved.0.contains_key(&set) {
            continue;
        }
        cache.waiting.entry(set.clone()).or_default().insert(id);
        cache.start(set, &material.keys);
    }
    finish_solves(
        &mut cache,
        (&materials, &entity_keys),
        &mut images,
        (&mut solved, &mut solved_f64),
        &mut again,
    );
}

/// Caches the weights of every finished solve (dropping sets no material or entity uses when
/// the cache is full) and asks for the materials still waiting for them to be prepared again.
fn finish_solves(
    cache: &mut KeyWeightCache,
    (materials, entity_keys): (&Assets<BadfMaterial>, &EntityKeySets),
    images: &mut Assets<Image>,
    (solved, solved_f64): (&mut ResMut<KeyWeightImages>, &mut ResMut<SolvedKeyWeights>),
    again: &mut PrepareAgain,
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
            Ok((weights, data)) => {
                if solved.0.len() >= CACHE_SIZE {
                    let used: HashSet<KeySetId> = materials
                        .iter()
                        .filter_map(|(_, m)| KeySetId::of(&m.keys))
                        .chain(entity_keys.sets().cloned())
                        .collect();
                    solved.0.retain(|s, _| used.contains(s));
                    solved_f64.0.retain(|s, _| used.contains(s));
                }
                solved_f64
                    .0
                    .insert(set.clone(), std::sync::Arc::new(weights));
                solved
                    .0
                    .insert(set.clone(), images.add(data_image(&data, false)));
                for id in waiting {
                    if materials
                        .get(id)
                        .is_some_and(|m| KeySetId::of(&m.keys).as_ref() == Some(&set))
                    {
                        again.request(id);
                    }
                }
            }
            Err(err) => {
                for id in waiting {
                    error!("BadfMaterial {id}: {err}; drawing its base values");
                }
            }
        }
    }
}
