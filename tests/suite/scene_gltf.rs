//! The glTF workflow: a spawned glTF scene with [`BadfScene`] gets BADF materials on every
//! mesh, each on its `StandardMaterial`'s surface, its diffuse layers taking the base colour
//! (the showcase example renders one).

use bevy::prelude::*;
use bevy::world_serialization::WorldAssetRoot;
use bevy_badf::frame::IlluminationFrameSource;
use bevy_badf::headless::Headless;
use bevy_badf::material::BadfMaterial;
use bevy_badf::model::{Blend, ColorSource, Rgba};
use bevy_badf::preset::parse_preset;
use bevy_badf::scene::{BadfScene, BaseColorLayers};

/// The base colour factors `assets/models/toy.gltf` gives its two parts: linear, as glTF
/// defines them (the surface's factor; the shader takes its sRGB encoding).
const BODY: [f32; 3] = [0.80, 0.22, 0.16];
const HEAD: [f32; 3] = [0.16, 0.55, 0.70];

#[test]
fn a_gltf_scene_gets_badf_materials_with_its_base_colours() {
    let text = std::fs::read_to_string("assets/presets/game_toon.badf.ron").unwrap();
    let preset = parse_preset(&text, "game_toon.badf.ron").unwrap();
    let mut app = Headless::with_asset_root("assets");
    let sun = app
        .world_mut()
        .spawn((DirectionalLight::default(), Transform::default()))
        .id();
    let scene = app
        .world()
        .resource::<AssetServer>()
        .load(GltfAssetLabel::Scene(0).from_asset("models/toy.gltf"));
    let root = app
        .world_mut()
        .spawn((
            WorldAssetRoot(scene),
            BadfScene::from_preset(&preset),
            IlluminationFrameSource::light(sun),
        ))
        .id();
    let mut converted = Vec::new();
    app.run_until("the toy's two parts converted", |world| {
        let mut q = world.query::<(Entity, &MeshMaterial3d<BadfMaterial>, &ChildOf)>();
        converted = q.iter(world).map(|(e, m, _)| (e, m.0.clone())).collect();
        converted.len() == 2
    })
    .unwrap();
    assert_eq!(converted.len(), 2, "both parts converted");
    let world = app.world_mut();
    let left = world
        .query::<&MeshMaterial3d<StandardMaterial>>()
        .iter(world)
        .count();
    assert_eq!(left, 0, "no StandardMaterial left");
    let materials = app.world().resource::<Assets<BadfMaterial>>();
    let mut seen = Vec::new();
    for (entity, handle) in &converted {
        let m = materials.get(handle).unwrap();
        assert_eq!(m.badf.layers.len(), preset.badf.layers.len());
        // The two diffuse alpha layers take the base colour (× their own colour, which is
        // kept), the rest do not.
        for (i, (got, template)) in m.badf.layers.iter().zip(&preset.badf.layers).enumerate() {
            let takes = BaseColorLayers::Diffuse.applies(&preset.badf, i);
            assert_eq!(takes, i < 2 && template.blend == Blend::Alpha, "layer {i}");
            let source = if takes {
                ColorSource::TimesBase
            } else {
                ColorSource::Own
            };
            assert_eq!(got.color_source, source, "layer {i}");
            assert_eq!(got.color, template.color, "layer {i} keeps its colour");
        }
        // The base colour factor is the surface's, linear as glTF gives it.
        seen.push(m.surface.base_color.to_linear().to_f32_array());
        assert!(
            app.world()
                .get::<IlluminationFrameSource>(*entity)
                .is_some(),
            "the root's frame source is copied"
        );
    }
    for part in [BODY, HEAD] {
        assert!(
            seen.iter().any(|c| c[..3] == part[..] && c[3] == 1.0),
            "{part:?} in {seen:?}"
        );
    }
    let _ = root;
}

#[test]
fn a_hierarchy_already_spawned_is_converted_when_the_component_is_added() {
    let mut app = Headless::quiet();
    let world = app.world_mut();
    let mesh = world
        .resource_mut::<Assets<Mesh>>()
        .add(bevy_badf::meshes::sphere(16, 8));
    let red = world
        .resource_mut::<Assets<StandardMaterial>>()
        .add(StandardMaterial::from(Color::srgb(1.0, 0.0, 0.0)));
    let root = world.spawn(Transform::default()).id();
    for _ in 0..3 {
        let child = world
            .spawn((Mesh3d(mesh.clone()), MeshMaterial3d(red.clone())))
            .id();
        world.entity_mut(root).add_child(child);
    }
    app.update();
    let badf = bevy_badf::model::Badf {
        background: Rgba::BLACK,
        layers: vec![bevy_badf::model::Layer::fill(Rgba::WHITE)],
    };
    app.world_mut()
        .entity_mut(root)
        .insert(BadfScene::new(badf));
    app.update();
    let world = app.world_mut();
    let handles: Vec<_> = world
        .query::<&MeshMaterial3d<BadfMaterial>>()
        .iter(world)
        .map(|m| m.0.id())
        .collect();
    assert_eq!(handles.len(), 3);
    assert!(
        handles.iter().all(|h| *h == handles[0]),
        "one shared material"
    );
    let m = app
        .world()
        .resource::<Assets<BadfMaterial>>()
        .get(handles[0])
        .unwrap();
    assert_eq!(m.badf.layers[0].color, Rgba::WHITE);
    assert_eq!(m.badf.layers[0].color_source, ColorSource::TimesBase);
    assert_eq!(m.surface.base_color, Color::srgb(1.0, 0.0, 0.0));
}
