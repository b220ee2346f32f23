//! The material's side of the curvature pass: which mesh entities read κ (marked with
//! [`ReadsCurvature`], so the cameras that see them run the pass), and binding the shared κ
//! texture to the materials that read it. The pass itself knows nothing of materials.

use bevy::platform::collections::{HashMap, HashSet};
use bevy::prelude::*;

use super::BadfMaterial;
use crate::curvature::{CURVATURE_TEXTURE, CurvatureTexture, ReadsCurvature};

/// Binds the κ texture to the materials that read it (and unbinds it from the others) when
/// they are added or change, and rebinds all of them the frame after the texture was
/// recreated (so the new texture is on the GPU before the materials are prepared). A
/// [`BadfMaterialPlugin`](super::BadfMaterialPlugin) system, public for custom schedules.
pub fn bind_curvature_texture(
    mut events: MessageReader<AssetEvent<BadfMaterial>>,
    mut materials: ResMut<Assets<BadfMaterial>>,
    texture: Res<CurvatureTexture>,
    mut seen_generation: Local<u64>,
) {
    let mut ids: HashSet<AssetId<BadfMaterial>> = events
        .read()
        .filter_map(|e| match e {
            AssetEvent::Added { id } | AssetEvent::Modified { id } => Some(*id),
            _ => None,
        })
        .collect();
    let rebind = texture.generation() != *seen_generation;
    *seen_generation = texture.generation();
    if rebind {
        ids.extend(
            materials
                .iter()
                .filter(|(_, m)| m.reads_curvature())
                .map(|(id, _)| id),
        );
    }
    for id in ids {
        let Some(m) = materials.get(id) else {
            continue;
        };
        let wanted = m.reads_curvature().then_some(CURVATURE_TEXTURE);
        if (m.curvature != wanted || (rebind && wanted.is_some()))
            && let Some(mut m) = materials.get_mut(id)
        {
            m.curvature = wanted;
        }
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
