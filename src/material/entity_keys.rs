//! An entity's own key directions ([`BadfKeys`]): per-entity data, kept in the plugin's state
//! ([`EntityKeySets`]) and blended once per view × draw into the entity's keyed slot
//! (`keyed_draws.rs`), never written into the shared material. Entities that share a material
//! may each have keys of their own; the others draw the material's.

use bevy::asset::uuid_handle;
use bevy::platform::collections::{HashMap, HashSet};
use bevy::prelude::*;

use super::BadfMaterial;
use super::keyed::{KeySetId, KeyWeightCache, KeyWeightImages};
use crate::model::Keys;
use crate::scene_table::{gate_library, insert_library};

/// Key directions of this entity alone (Section 3.4): they replace its material's keys for
/// this entity, so entities sharing one [`BadfMaterial`] may each be keyed differently. The
/// keys are blended once per view × draw on the CPU (`docs/keys.md`), so their source must be
/// constant over a draw (`LightInView`, `ViewInWorld`, `ViewInObject`); per-pixel keys belong
/// on the material ([`BadfMaterial::keys`]). Validated against the entity's material when
/// either changes ([`check_entity_keys`]): an invalid set is logged once with its field and
/// range, and the entity keeps its last good keys. Empty keys: the material's are drawn.
/// The weights of each key set are solved once, off the frame; until then the entity draws
/// its material's base values.
#[derive(Component, Reflect, Clone, Debug, Default, PartialEq)]
#[reflect(Component, Debug, Clone, Default)]
pub struct BadfKeys(pub Keys);

/// One entity's checked keys: the set, its identity and a change count (moved whenever the
/// keys or the material they were checked against change).
#[derive(Clone, Debug)]
pub(crate) struct CheckedKeys {
    pub keys: Keys,
    pub set: KeySetId,
    pub generation: u64,
}

/// The entities' last good [`BadfKeys`] (a resource of
/// [`BadfMaterialPlugin`](super::BadfMaterialPlugin)), written by [`check_entity_keys`].
#[derive(Resource, Debug, Default)]
pub struct EntityKeySets {
    entities: HashMap<Entity, CheckedKeys>,
    warned: HashSet<(Entity, String)>,
    changes: u64,
}

impl EntityKeySets {
    /// The keys `entity` draws with, if it has valid keys of its own.
    pub fn get(&self, entity: Entity) -> Option<&Keys> {
        self.entities.get(&entity).map(|c| &c.keys)
    }

    /// `entity`'s checked keys.
    pub(crate) fn checked(&self, entity: Entity) -> Option<&CheckedKeys> {
        self.entities.get(&entity)
    }

    /// How many entities have keys of their own.
    pub fn len(&self) -> usize {
        self.entities.len()
    }

    /// Whether no entity has keys of its own.
    pub fn is_empty(&self) -> bool {
        self.entities.is_empty()
    }

    /// The key sets entities use.
    pub(crate) fn sets(&self) -> impl Iterator<Item = &KeySetId> {
        self.entities.values().map(|c| &c.set)
    }

    fn warn_once(&mut self, entity: Entity, message: String) {
        if self.warned.insert((entity, message.clone())) {
            warn!("{entity}: {message}");
        }
    }

    /// Checks `keys` against `material` and keeps them or, when they fail, keeps the last good
    /// ones (one warning each), either with a new change count; the set to solve, if any.
    fn check(&mut self, entity: Entity, keys: &Keys, material: &BadfMaterial) -> Option<KeySetId> {
        if keys.is_empty() {
            self.entities.remove(&entity);
            return None;
        }
        self.changes += 1;
        if let Err(message) = entity_key_error(keys, material) {
            self.warn_once(
                entity,
                format!("BadfKeys.{message}; keeping its last good keys"),
            );
            // The material may have changed: the last good keys are blended again.
            if let Some(c) = self.entities.get_mut(&entity) {
                c.generation = self.changes;
            }
            return None;
        }
        let set = KeySetId::of(keys).expect("keys are not empty");
        self.entities.insert(
            entity,
            CheckedKeys {
                keys: keys.clone(),
                set: set.clone(),
                generation: self.changes,
            },
        );
        Some(set)
    }
}

/// Why `keys` cannot be an entity's own on `material`, as a path and a message: the model's
/// validation against the material's BADF ([`crate::model::validate`]), a per-pixel source
/// (an entity's keys are blended per draw), a material with a `Depth` axis, or shape features a
/// key gives a material whose pipeline does not compile them.
fn entity_key_error(keys: &Keys, material: &BadfMaterial) -> Result<(), String> {
    crate::model::validate(&material.badf, keys).map_err(|e| e.to_string())?;
    if let Some(axis) = keys.depth_axis() {
        return Err(format!(
            "axis.source: {} varies per pixel, and an entity's keys are blended once per view \
             × draw (allowed: Time, Value; a Depth axis belongs on the material, \
             BadfMaterial::keys)",
            axis.source.name()
        ));
    }
    if material.keys.depth_axis().is_some() {
        return Err(
            "an entity's own keys cannot replace its material's, which have a Depth axis (blended \
             per pixel; the draw's keyed entry holds their key directions' weights): key the \
             material, or give the entity a material of its own"
                .to_string(),
        );
    }
    if keys.per_pixel() {
        return Err(format!(
            "source: {:?} varies per pixel, and an entity's keys are blended once per view × \
             draw (allowed: LightInView, ViewInWorld, ViewInObject, Proximity; per-pixel keys \
             belong on the material, BadfMaterial::keys)",
            keys.source
        ));
    }
    if !material.uses_shape() {
        let axis_keys = keys.axis.iter().flat_map(|a| &a.keys);
        let all = keys
            .keys
            .iter()
            .map(|k| &k.layers)
            .enumerate()
            .map(|(k, l)| (format!("keys[{k}]"), l))
            .chain(
                axis_keys
                    .enumerate()
                    .map(|(m, key)| (format!("axis.keys[{m}]"), &key.layers)),
            );
        for (k, layers) in all {
            if let Some(i) = layers.iter().position(|l| l.keys_shape()) {
                return Err(format!(
                    "{k}.layers[{i}]: gives the layer shape features, which its material \
                     has none of, so its pipeline reads no curvature (give one of the material's \
                     layers or keys shape features)"
                ));
            }
        }
    }
    Ok(())
}

/// Entities whose keys or material changed.
type KeysOrMaterialChanged = Or<(Changed<BadfKeys>, Changed<MeshMaterial3d<BadfMaterial>>)>;

/// Checks the [`BadfKeys`] of each entity whose keys or material (the handle or the asset)
/// changed against its material, keeps the valid ones in [`EntityKeySets`] (an invalid set is
/// logged once and the last good one kept), starts the solve of each new key set, and forgets
/// the keys of entities that lost them (a [`crate::BadfPlugin`] system, in `PostUpdate`, after
/// the materials' validation). It writes no material.
#[allow(clippy::too_many_arguments)]
pub fn check_entity_keys(
    changed: Query<(Entity, &BadfKeys, &MeshMaterial3d<BadfMaterial>), KeysOrMaterialChanged>,
    all: Query<(Entity, &BadfKeys, &MeshMaterial3d<BadfMaterial>)>,
    mut events: MessageReader<AssetEvent<BadfMaterial>>,
    mut removed: RemovedComponents<BadfKeys>,
    materials: Res<Assets<BadfMaterial>>,
    solved: Res<KeyWeightImages>,
    mut cache: ResMut<KeyWeightCache>,
    mut sets: ResMut<EntityKeySets>,
) {
    for entity in removed.read() {
        if !all.contains(entity) {
            sets.entities.remove(&entity);
        }
    }
    let touched: HashSet<AssetId<BadfMaterial>> = events
        .read()
        .filter_map(|e| match *e {
            AssetEvent::Added { id } | AssetEvent::Modified { id } => Some(id),
            _ => None,
        })
        .collect();
    let mut visit: Vec<_> = changed.iter().collect();
    if !touched.is_empty() {
        visit.extend(all.iter().filter(|(_, _, m)| touched.contains(&m.id())));
    }
    let mut done = HashSet::new();
    for (entity, keys, material) in visit {
        if !done.insert(entity) {
            continue;
        }
        // A material not loaded yet is checked when it is added.
        let Some(m) = materials.get(material.id()) else {
            continue;
        };
        if let Some(set) = sets.check(entity, &keys.0, m)
            && !solved.0.contains_key(&set)
        {
            cache.start(set, &keys.0);
        }
    }
}

/// Whether pipelines without per-draw keys of their own read a draw's keyed entry (the
/// generated `bevy_badf::entity_keys_compiled` library's `ENTITY_KEYS_COMPILED`). Off until the
/// first entity with [`BadfKeys`] draws a material without per-draw keys (none, or per-pixel
/// ones), then on for good: turning it on recompiles every BADF pipeline once (its draws skip
/// the frames that takes). Without it, unkeyed looks pay nothing for entity keys. An app that
/// keys such entities later may insert `BadfEntityKeysCompiled(true)` at startup instead.
/// Setting it back to `false` makes those entities draw their material's own look.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BadfEntityKeysCompiled(pub bool);

/// The generated `bevy_badf::entity_keys_compiled` library ([`entity_keys_compiled_shader`]).
pub(crate) const ENTITY_KEYS_COMPILED_SHADER: Handle<Shader> =
    uuid_handle!("3b6d9e2f-7a41-4c58-9e0d-1f2a3b4c5d6e");

/// The `bevy_badf::entity_keys_compiled` library saying `compiled`.
pub(crate) fn entity_keys_compiled_shader(compiled: bool) -> Shader {
    gate_library(
        "bevy_badf::entity_keys_compiled",
        "ENTITY_KEYS_COMPILED",
        "without per-draw keys of their own read their entity's keys",
        compiled,
    )
}

/// Writes the generated library from [`BadfEntityKeysCompiled`] (when it changed).
pub(crate) fn write_entity_keys_library(
    compiled: Res<BadfEntityKeysCompiled>,
    mut shaders: ResMut<Assets<Shader>>,
) {
    insert_library(
        &mut shaders,
        &ENTITY_KEYS_COMPILED_SHADER,
        entity_keys_compiled_shader(compiled.0),
    );
}
