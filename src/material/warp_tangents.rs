//! The one warning for a warped layer on a mesh without tangents: the shader then draws the
//! layer unwarped (it needs Bevy's `VERTEX_TANGENTS`), and the user is told which mesh, which
//! material and what to do.

use bevy::asset::UntypedAssetId;
use bevy::platform::collections::HashSet;
use bevy::prelude::*;

use super::BadfMaterial;

/// The mesh–material pairs drawn with a warped layer on a mesh without tangents
/// (`Mesh::ATTRIBUTE_TANGENT`), each warned about once: their warped layers are drawn
/// unwarped. A pair leaves the set when its mesh gains tangents or its material loses its
/// warps, so a later recurrence warns again.
#[derive(Resource, Clone, Debug, Default)]
pub struct UnwarpedMeshes(pub HashSet<(AssetId<Mesh>, AssetId<BadfMaterial>)>);

/// An entity drawn with a BADF material: its mesh and material.
type Drawn = (&'static Mesh3d, &'static MeshMaterial3d<BadfMaterial>);
/// A drawn entity whose mesh or material changed (or that was spawned).
type ChangedDrawn = (
    With<Mesh3d>,
    With<MeshMaterial3d<BadfMaterial>>,
    Or<(Changed<Mesh3d>, Changed<MeshMaterial3d<BadfMaterial>>)>,
);

/// Warns once per mesh–material pair in [`UnwarpedMeshes`], naming the mesh and material by
/// their asset paths where they have them. A [`BadfMaterialPlugin`](super::BadfMaterialPlugin)
/// system in `PostUpdate`; it looks at the drawn entities only in frames where one of them, a
/// mesh or a material changed.
#[allow(clippy::too_many_arguments)]
pub fn check_warp_tangents(
    drawn: Query<Drawn>,
    changed: Query<(), ChangedDrawn>,
    mut mesh_events: MessageReader<AssetEvent<Mesh>>,
    mut material_events: MessageReader<AssetEvent<BadfMaterial>>,
    meshes: Res<Assets<Mesh>>,
    materials: Res<Assets<BadfMaterial>>,
    server: Res<AssetServer>,
    mut unwarped: ResMut<UnwarpedMeshes>,
) {
    let assets_changed = mesh_events.read().count() + material_events.read().count() > 0;
    if !assets_changed && changed.is_empty() {
        return;
    }
    let name = |id: UntypedAssetId| {
        server
            .get_path(id)
            .map_or_else(|| format!("{id:?}"), |p| p.to_string())
    };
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
                "BadfMaterial {}: a warped layer on mesh {}, which has no tangents \
                 (Mesh::ATTRIBUTE_TANGENT); drawing it unwarped. Call Mesh::generate_tangents \
                 (the mesh needs UVs), or export the model with tangents.",
                name(pair.1.untyped()),
                name(pair.0.untyped())
            );
        }
    }
    unwarped.0 = now;
}
