//! The one warning for a warped layer on a mesh without tangents: the shader then draws the
//! layer unwarped (it needs Bevy's `VERTEX_TANGENTS`), and the user is told which mesh, which
//! material and what to do.

use bevy::platform::collections::HashSet;
use bevy::prelude::*;

use super::BadfMaterial;

/// The mesh–material pairs drawn with a warped layer on a mesh without tangents
/// (`Mesh::ATTRIBUTE_TANGENT`), each warned about once: their warped layers are drawn
/// unwarped. A pair leaves the set when its mesh gains tangents or its material loses its
/// warps, so a later recurrence warns again.
#[derive(Resource, Clone, Debug, Default)]
pub struct UnwarpedMeshes(pub HashSet<(AssetId<Mesh>, AssetId<BadfMaterial>)>);

/// Warns once per mesh–material pair in [`UnwarpedMeshes`]. A
/// [`BadfMaterialPlugin`](super::BadfMaterialPlugin) system in `PostUpdate`; it looks at the
/// drawn entities only in frames where one of them, a mesh or a material changed.
pub fn check_warp_tangents(
    drawn: Query<(Ref<Mesh3d>, Ref<MeshMaterial3d<BadfMaterial>>)>,
    mut mesh_events: MessageReader<AssetEvent<Mesh>>,
    mut material_events: MessageReader<AssetEvent<BadfMaterial>>,
    meshes: Res<Assets<Mesh>>,
    materials: Res<Assets<BadfMaterial>>,
    mut unwarped: ResMut<UnwarpedMeshes>,
) {
    let assets_changed = mesh_events.read().count() + material_events.read().count() > 0;
    if !assets_changed && !drawn.iter().any(|(m, b)| m.is_changed() || b.is_changed()) {
        return;
    }
    let mut now = HashSet::default();
    for (mesh, material) in &drawn {
        let (Some(m), Some(b)) = (meshes.get(&mesh.0), materials.get(&material.0)) else {
            continue;
        };
        if !b.badf.uses_warp() || m.contains_attribute(Mesh::ATTRIBUTE_TANGENT) {
            continue;
        }
        let pair = (mesh.0.id(), material.0.id());
        if now.insert(pair) && !unwarped.0.contains(&pair) {
            warn!(
                "BadfMaterial {:?}: a warped layer on mesh {:?}, which has no tangents \
                 (Mesh::ATTRIBUTE_TANGENT); drawing it unwarped. Call Mesh::generate_tangents \
                 (the mesh needs UVs), or export the model with tangents.",
                pair.1, pair.0
            );
        }
    }
    unwarped.0 = now;
}
