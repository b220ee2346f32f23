//! The material's side of the curvature pass: which mesh entities read κ (marked with
//! [`ReadsCurvature`], so the cameras that see them run the pass), and preparing those materials
//! again when the shared κ texture is re-created. The pass itself knows nothing of materials.

use bevy::platform::collections::HashMap;
use bevy::prelude::*;

use super::BadfMaterial;
use super::reprepare::PrepareAgain;
use crate::curvature::{CurvatureTexture, ReadsCurvature};

/// Asks for every material that reads κ to be prepared again the frame the κ texture was
/// re-created ([`PrepareAgain`]), so its bind group holds the new texture. (Which materials
/// bind [`CURVATURE_TEXTURE`](crate::curvature::CURVATURE_TEXTURE) is their pipeline key's:
/// `material/bind_group.rs`.) A [`BadfMaterialPlugin`](super::BadfMaterialPlugin) system; a
/// frame without a new texture costs no work. It writes no material.
pub(crate) fn rebind_curvature_texture(
    materials: Res<Assets<BadfMaterial>>,
    texture: Res<CurvatureTexture>,
    mut again: ResMut<PrepareAgain>,
    mut seen_generation: Local<u64>,
) {
    if texture.generation() == *seen_generation {
        return;
    }
    *seen_generation = texture.generation();
    for (id, _) in materials.iter().filter(|(_, m)| m.reads_curvature()) {
        again.request(id);
    }
}

/// Keeps [`ReadsCurvature`] on exactly the mesh entities whose [`BadfMaterial`] reads κ. Visits
/// every BADF entity only in a frame where some material started or stopped reading κ;
/// otherwise only the entities whose material handle changed. A
/// [`BadfMaterialPlugin`](super::BadfMaterialPlugin) system, public for custom schedules.
pub fn mark_curvature_readers(
    mut commands: Commands,
    mut events: MessageReader<AssetEvent<BadfMaterial>>,
    materials: Res<Assets<BadfMaterial>>,
    entities: Query<(
        Entity,
        Ref<MeshMaterial3d<BadfMaterial>>,
        Has<ReadsCurvature>,
    )>,
    mut unmaterialed: RemovedComponents<MeshMaterial3d<BadfMaterial>>,
    marked: Query<(), With<ReadsCurvature>>,
    mut reading: Local<HashMap<AssetId<BadfMaterial>, bool>>,
) {
    let mut flipped = false;
    for event in events.read() {
        let id = match *event {
            AssetEvent::Added { id } | AssetEvent::Modified { id } => id,
            AssetEvent::Removed { id } => {
                flipped |= reading.remove(&id) == Some(true);
                continue;
            }
            _ => continue,
        };
        let now = materials.get(id).is_some_and(BadfMaterial::reads_curvature);
        flipped |= reading.insert(id, now) != Some(now);
    }
    for (entity, material, has) in &entities {
        if !flipped && !material.is_changed() {
            continue;
        }
        let wanted = reading.get(&material.id()).copied().unwrap_or(false);
        if wanted != has {
            if wanted {
                commands.entity(entity).insert(ReadsCurvature);
            } else {
                commands.entity(entity).remove::<ReadsCurvature>();
            }
        }
    }
    for entity in unmaterialed.read() {
        if marked.contains(entity) && !entities.contains(entity) {
            commands.entity(entity).remove::<ReadsCurvature>();
        }
    }
}
