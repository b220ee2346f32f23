//! A glTF file's whole default scene as BADF materials (`BadfScene`), for the `render` and
//! `gallery` examples: loaded through the app's asset server, converted, and framed.

use bevy::asset::LoadState;
use bevy::gltf::Gltf;
use bevy::math::bounding::BoundingSphere;
use bevy::mesh::VertexAttributeValues;
use bevy::prelude::*;
use bevy::world_serialization::WorldAssetRoot;
use bevy_badf::headless::Headless;
use bevy_badf::material::BadfMaterial;
use bevy_badf::scene::BadfScene;

/// A spawned, converted glTF scene.
pub struct GltfScene {
    /// The scene's root (it holds the `BadfScene`).
    pub root: Entity,
    /// Centre and radius of a sphere bounding every mesh of the scene, world space.
    pub bounds: (Vec3, f32),
    /// How many meshes it has.
    pub meshes: usize,
}

/// Loads `file` (a `.gltf` or `.glb` path relative to the app's asset root), spawns its
/// default scene (its first if it names none) at `transform` with `look` converting every
/// mesh, and runs frames until the model, its textures and the conversion are done.
pub fn spawn_gltf_scene(
    app: &mut Headless,
    file: &str,
    look: BadfScene,
    transform: Transform,
) -> Result<GltfScene, String> {
    if !(file.ends_with(".gltf") || file.ends_with(".glb")) {
        return Err(format!("`{file}` is not a .gltf or .glb file"));
    }
    let gltf: Handle<Gltf> = app.world().resource::<AssetServer>().load(file.to_owned());
    let mut failed = None;
    app.run_until(&format!("{file} loading"), |world| {
        let server = world.resource::<AssetServer>();
        if let LoadState::Failed(e) = server.load_state(&gltf) {
            failed = Some(format!("{file}: {e}"));
        }
        failed.is_some() || server.is_loaded_with_dependencies(&gltf)
    })
    .map_err(|e| e.to_string())?;
    if let Some(e) = failed {
        return Err(e);
    }
    let scene = {
        let gltfs = app.world().resource::<Assets<Gltf>>();
        let g = gltfs
            .get(&gltf)
            .ok_or(format!("{file}: loaded but missing"))?;
        g.default_scene
            .clone()
            .or_else(|| g.scenes.first().cloned())
            .ok_or(format!("{file}: has no scene"))?
    };
    let root = app
        .world_mut()
        .spawn((WorldAssetRoot(scene), look, transform))
        .id();
    let mut done = None;
    app.run_until(&format!("{file}'s scene converting"), |world| {
        done = converted(world, root);
        done.is_some()
    })
    .map_err(|e| e.to_string())?;
    done.ok_or_else(|| format!("{file}: its scene was not converted"))
}

/// The scene below `root` once every mesh has a BADF material (and none is left
/// `StandardMaterial`), with its bounds; `None` before.
fn converted(world: &mut World, root: Entity) -> Option<GltfScene> {
    let mut children = world.query::<&Children>();
    let mut below = Vec::new();
    let mut stack = vec![root];
    while let Some(e) = stack.pop() {
        below.push(e);
        if let Ok(c) = children.get(world, e) {
            stack.extend(c.iter());
        }
    }
    let mut q = world.query::<(
        &Mesh3d,
        Option<&MeshMaterial3d<BadfMaterial>>,
        &GlobalTransform,
    )>();
    let mut points = Vec::new();
    let mut meshes = 0;
    for entity in below {
        let Ok((mesh, badf, transform)) = q.get(world, entity) else {
            continue;
        };
        badf?;
        meshes += 1;
        let Some(VertexAttributeValues::Float32x3(p)) = world
            .resource::<Assets<Mesh>>()
            .get(&mesh.0)
            .and_then(|m| m.attribute(Mesh::ATTRIBUTE_POSITION))
        else {
            continue;
        };
        points.extend(p.iter().map(|&p| transform.transform_point(Vec3::from(p))));
    }
    if meshes == 0 || points.is_empty() {
        return None;
    }
    let sphere = BoundingSphere::from_point_cloud(Isometry3d::IDENTITY, &points);
    Some(GltfScene {
        root,
        bounds: (sphere.center.into(), sphere.radius().max(1e-3)),
        meshes,
    })
}
