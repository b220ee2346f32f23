//! Degenerate scenes render without panics or NaN: zero and missing normals, degenerate
//! triangles, cameras added and removed at run time, materials swapped and removed mid-frame
//! (also while their key weights are still being solved), zero and the maximum number of
//! layers, the maximum number of keys.

use crate::common;

use bevy::asset::RenderAssetUsages;
use bevy::math::DVec3;
use bevy::mesh::{Indices, PrimitiveTopology};
use bevy::prelude::*;
use bevy_badf::curvature::CurvatureSettings;
use bevy_badf::headless::{Headless, SwatchSheet};
use bevy_badf::material::BadfMaterial;
use bevy_badf::model::*;

fn layer(i: usize) -> Layer {
    let shading = ShadingType::ALL[i % 3];
    let layer = Layer::new(
        DVec3::new((i as f64).sin(), 0.5, (i as f64).cos()),
        shading,
        Profile::new(0.05 * i as f64, 0.1 * i as f64 + 0.2, 0.15 * i as f64 + 0.5).unwrap(),
        Rgba::new(0.1 + 0.05 * i as f64, 0.5, 0.9 - 0.05 * i as f64, 0.7),
        Blend::ALL[i % 4],
    )
    .unwrap();
    // Every other layer has shape features, so the curvature pass sees the broken meshes too.
    if i % 2 == 1 {
        layer.with_shape(Shape {
            slope: 0.5 * i as f64,
            offset: 0.3,
            convex: Rgba::rgb(0.9, 0.8, 0.2),
            concave: Rgba::new(0.1, 0.2, 0.7, 0.8),
        })
    } else {
        layer
    }
}

/// A mesh with zero-length normals, NaN normals and degenerate (zero-area) triangles.
fn broken_mesh() -> Mesh {
    let positions = vec![
        [-1.0f32, -1.0, 0.0],
        [1.0, -1.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.5, 0.5, 0.0],
    ];
    let normals = vec![
        [0.0f32, 0.0, 0.0],
        [f32::NAN, 0.0, 1.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 1e-30],
    ];
    Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::default(),
    )
    .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
    .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, normals)
    .with_inserted_indices(Indices::U32(vec![0, 1, 2, 2, 3, 4, 0, 0, 0]))
}

#[test]
fn degenerate_meshes_and_extreme_layer_counts() {
    let max = Badf::new(
        Rgba::rgb(0.2, 0.2, 0.2),
        (0..MAX_LAYERS).map(layer).collect(),
    )
    .unwrap();
    let none = Badf::new(Rgba::rgb(0.3, 0.6, 0.1), vec![]).unwrap();
    let keys = Keys {
        keys: (0..MAX_KEYS)
            .map(|k| {
                let a = k as f64 * core::f64::consts::TAU / MAX_KEYS as f64;
                Key {
                    direction: DVec3::new(a.cos(), 0.3, a.sin()),
                    layers: vec![LayerKey {
                        color: Some(Rgba::rgb(k as f64 / 8.0, 0.2, 0.5)),
                        ..Default::default()
                    }],
                }
            })
            .collect(),
        level: 4,
        ..Default::default()
    };
    let keyed = BadfMaterial::new(max.clone())
        .unwrap()
        .with_keys(keys.clone())
        .unwrap();
    let sheet = SwatchSheet::for_count(3, 48);
    let mut app = Headless::quiet();
    let scene = sheet.spawn(
        app.world_mut(),
        vec![
            BadfMaterial::new(max.clone()).unwrap(),
            BadfMaterial::new(none.clone()).unwrap(),
            keyed,
        ],
    );
    // A mesh with broken normals and one without normals at all, in the sheet's empty fourth
    // cell: the curvature pass and the shader meet them while every pixel of the three
    // swatches is still compared.
    assert_eq!((sheet.cols, sheet.rows), (2, 2));
    let free = sheet.center(3);
    let world = app.world_mut();
    let broken = world.resource_mut::<Assets<Mesh>>().add(broken_mesh());
    let no_normals = world
        .resource_mut::<Assets<Mesh>>()
        .add(broken_mesh().with_removed_attribute(Mesh::ATTRIBUTE_NORMAL));
    let m = MeshMaterial3d(scene.materials[0].clone());
    world.spawn((
        Mesh3d(broken),
        m.clone(),
        Transform::from_xyz(free.x - 0.5, free.y, 2.0).with_scale(Vec3::splat(0.4)),
    ));
    world.spawn((
        Mesh3d(no_normals),
        m,
        Transform::from_xyz(free.x + 0.5, free.y, 2.0).with_scale(Vec3::splat(0.4)),
    ));
    let (image, kappa) =
        common::capture_with_curvature(&mut app, &sheet, &scene, CurvatureSettings::default());
    assert!(
        kappa.iter().all(|k| k.is_finite()),
        "non-finite κ near broken normals"
    );
    // Something was drawn in the free cell (the broken meshes), and the swatches match the
    // reference, every pixel of each.
    let (w, _) = sheet.size();
    let data = image.data.as_ref().unwrap();
    let drawn = (0..sheet.cell * sheet.cell)
        .filter(|i| {
            let (x, y) = (sheet.cell + i % sheet.cell, sheet.cell + i / sheet.cell);
            let o = ((y * w + x) * 4) as usize;
            data[o..o + 3] != [0, 0, 0]
        })
        .count();
    assert!(drawn > 100, "the broken meshes covered {drawn} pixels");
    let keyed_ref = bevy_badf::keys::KeyedBadf::new(max.clone(), keys).unwrap();
    let omega = bevy_badf::keys::key_direction(
        KeySource::LightInView,
        DVec3::Z,
        &EvalContext::default(),
        bevy::math::DQuat::IDENTITY,
    );
    let refs = [max.clone(), none.clone(), keyed_ref.at(omega)];
    let cmp =
        common::compare_sheet_with_curvature(&image, &sheet, 0.9, 3e-3, 2.0 / 255.0, &kappa, |i| {
            refs.get(i as usize)
                .map(|b| (b.clone(), EvalContext::default()))
        })
        .unwrap();
    cmp.assert_clean(refs.len() * sheet.interior_pixels(0.9));
    assert!(cmp.per_swatch.iter().take(3).all(|&n| n > 0), "{cmp:?}");
}

#[test]
fn cameras_and_materials_come_and_go() {
    let sheet = SwatchSheet::single(32);
    let mut app = Headless::quiet();
    let scene = sheet.spawn(
        app.world_mut(),
        vec![BadfMaterial::new(Badf::new(Rgba::BLACK, vec![layer(1)]).unwrap()).unwrap()],
    );
    app.capture(&scene.target).unwrap();
    // A second camera appears and disappears.
    let extra_target = app
        .world_mut()
        .resource_mut::<Assets<Image>>()
        .add(bevy_badf::headless::target_image(16, 16));
    let cam = app
        .world_mut()
        .spawn(sheet.camera(extra_target.clone()))
        .id();
    app.capture(&extra_target).unwrap();
    app.world_mut().despawn(cam);
    app.update();
    // Swap the material for a keyed one whose weights are still solving, then remove it mid-solve.
    let keyed = BadfMaterial::new(Badf::new(Rgba::BLACK, vec![layer(2)]).unwrap())
        .unwrap()
        .with_keys(Keys {
            keys: vec![
                Key {
                    direction: DVec3::Z,
                    layers: vec![],
                },
                Key {
                    direction: -DVec3::Z,
                    layers: vec![],
                },
            ],
            level: 7,
            ..Default::default()
        })
        .unwrap();
    let handle = app
        .world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .add(keyed);
    app.world_mut()
        .entity_mut(scene.swatches[0])
        .insert(MeshMaterial3d(handle.clone()));
    app.update();
    app.world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .remove(&handle);
    for _ in 0..5 {
        app.update();
    }
    // And back to a plain material: the frame still renders.
    let plain = app
        .world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .add(BadfMaterial::new(Badf::new(Rgba::WHITE, vec![]).unwrap()).unwrap());
    app.world_mut()
        .entity_mut(scene.swatches[0])
        .insert(MeshMaterial3d(plain));
    let image = app.capture(&scene.target).unwrap();
    let data = image.data.as_ref().unwrap();
    let center = ((16 * 32 + 16) * 4) as usize;
    assert_eq!(&data[center..center + 3], &[255, 255, 255]);
}

#[test]
fn tiny_targets_and_viewports_with_shape_features() {
    // A 1×1 target, and a 1×1 viewport inside a larger target (the smallest a minimised window
    // leaves): the curvature pass and the materials neither panic nor fail validation. (A
    // zero-size `Camera::viewport` is a wgpu validation error in Bevy 0.19's own main pass,
    // with any material; see the README's troubleshooting.)
    use bevy::camera::Viewport;
    let sheet = SwatchSheet::single(1);
    let mut app = Headless::quiet();
    let scene = sheet.spawn(
        app.world_mut(),
        vec![
            BadfMaterial::new(Badf::new(Rgba::rgb(0.6, 0.6, 0.6), vec![layer(1)]).unwrap())
                .unwrap(),
        ],
    );
    let world = app.world_mut();
    let target = world
        .resource_mut::<Assets<Image>>()
        .add(bevy_badf::headless::target_image(64, 64));
    let camera = world
        .spawn(SwatchSheet::single(64).camera(target.clone()))
        .id();
    world.get_mut::<Camera>(camera).unwrap().viewport = Some(Viewport {
        physical_position: UVec2::new(10, 10),
        physical_size: UVec2::ONE,
        ..default()
    });
    let tiny = app.capture(&scene.target).expect("1×1 target");
    assert_eq!(tiny.data.as_ref().unwrap().len(), 4);
    app.capture(&target).expect("1×1 viewport");
    // The viewport grows back to the whole target: it renders normally.
    app.world_mut().get_mut::<Camera>(camera).unwrap().viewport = None;
    let image = app.capture(&target).expect("full viewport");
    let data = image.data.as_ref().unwrap();
    let centre = ((32 * 64 + 32) * 4) as usize;
    assert!(
        data[centre..centre + 3].iter().any(|&b| b > 0),
        "the swatch is drawn"
    );
}
