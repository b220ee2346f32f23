//! GPU tests of the ECS face: illumination-frame sources (a DirectionalLight rig, the camera),
//! several cameras, shared (instanced), skinned and morphed meshes, and invalid edits that must
//! not lose the last good look.

use crate::common;

use bevy::camera::visibility::NoFrustumCulling;
use bevy::math::{DQuat, DVec3};
use bevy::mesh::VertexAttributeValues;
use bevy::mesh::morph::{MeshMorphWeights, MorphAttributes};
use bevy::mesh::skinning::{SkinnedMesh, SkinnedMeshInverseBindposes};
use bevy::prelude::*;
use bevy_badf::headless::{Headless, SwatchSheet};
use bevy_badf::material::BadfMaterial;
use bevy_badf::model::*;
use bevy_badf::prelude::IlluminationFrameSource;

const TOL: f64 = 2.0 / 255.0;

fn toon() -> Badf {
    Badf::new(
        Rgba::rgb(0.1, 0.1, 0.2),
        vec![
            Layer::new(
                DVec3::Z,
                ShadingType::Diffuse,
                Profile::HALF_LAMBERT,
                Rgba::rgb(0.9, 0.6, 0.3),
                Blend::Add,
            )
            .unwrap(),
            Layer::new(
                DVec3::new(0.3, 0.3, 1.0),
                ShadingType::Specular,
                Profile::new(0.0, 0.2, 0.4).unwrap(),
                Rgba::WHITE,
                Blend::Alpha,
            )
            .unwrap(),
        ],
    )
    .unwrap()
}

fn assert_matches(
    image: &Image,
    sheet: &SwatchSheet,
    reference: impl Fn(u32) -> Option<(Badf, EvalContext)>,
) -> f64 {
    let cmp = common::compare_sheet(image, sheet, 0.95, 3e-3, TOL, &reference).unwrap();
    let referenced = (0..sheet.cols * sheet.rows)
        .filter(|i| reference(*i).is_some())
        .count();
    cmp.assert_clean(referenced * sheet.interior_pixels(0.95));
    cmp.max_err
}

/// A `DirectionalLight` drives the frame: the frame is the light's rotation, and turning the
/// light turns the shading on the next capture.
#[test]
fn a_directional_light_drives_the_illumination_frame() {
    let sheet = SwatchSheet::single(96);
    let mut app = Headless::quiet();
    let scene = sheet.spawn(app.world_mut(), vec![BadfMaterial::new(toon()).unwrap()]);
    let q1 = Quat::from_euler(EulerRot::YXZ, -0.6, 0.5, 0.0);
    let sun = app
        .world_mut()
        .spawn((DirectionalLight::default(), Transform::from_rotation(q1)))
        .id();
    app.world_mut()
        .entity_mut(scene.swatches[0])
        .insert(IlluminationFrameSource::light(sun));
    let image = app.capture(&scene.target).unwrap();
    let ctx = |q: Quat| EvalContext {
        frame: IlluminationFrame::world(q.as_dquat()),
        ..Default::default()
    };
    assert_matches(&image, &sheet, |_| Some((toon(), ctx(q1))));
    // Turn the sun.
    let q2 = Quat::from_euler(EulerRot::YXZ, 0.9, -0.3, 0.0);
    app.world_mut()
        .entity_mut(sun)
        .insert(Transform::from_rotation(q2));
    let image = app.capture(&scene.target).unwrap();
    assert_matches(&image, &sheet, |_| Some((toon(), ctx(q2))));
}

/// Entities that share one material each follow their own frame — a world frame, a light,
/// the camera, none (the material's own frame, not the identity) — each against the reference
/// under its frame; turning the light turns only its entity, and writes no material.
#[test]
fn entities_sharing_a_material_follow_their_own_frames() {
    let sheet = SwatchSheet {
        cols: 4,
        rows: 1,
        cell: 64,
    };
    let mut app = Headless::quiet();
    let own = IlluminationFrame::world(DQuat::from_rotation_z(0.5) * DQuat::from_rotation_x(0.3));
    let shared = app
        .world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .add(BadfMaterial::new(toon()).unwrap().with_frame(own));
    let scene = sheet.spawn_handles(app.world_mut(), vec![shared.clone(); 4]);
    let q_world = Quat::from_euler(EulerRot::YXZ, 0.8, -0.4, 0.0);
    let q_sun = Quat::from_euler(EulerRot::YXZ, -0.6, 0.5, 0.0);
    let q_camera = Quat::from_rotation_x(-0.7);
    let sun = app
        .world_mut()
        .spawn((DirectionalLight::default(), Transform::from_rotation(q_sun)))
        .id();
    let sources = [
        IlluminationFrameSource::World(q_world),
        IlluminationFrameSource::light(sun),
        IlluminationFrameSource::Camera(q_camera),
    ];
    for (entity, source) in scene.swatches.iter().zip(sources) {
        app.world_mut().entity_mut(*entity).insert(source);
    }
    // The sheet's camera looks down −Z unrotated: view space is world space turned by nothing.
    let frames = |sun: Quat| {
        [
            IlluminationFrame::world(q_world.as_dquat()),
            IlluminationFrame::world(sun.as_dquat()),
            IlluminationFrame::view(q_camera.as_dquat()),
            own,
        ]
    };
    let reference = |sun: Quat| {
        move |i: u32| {
            frames(sun).get(i as usize).map(|f| {
                (
                    toon(),
                    EvalContext {
                        frame: *f,
                        ..Default::default()
                    },
                )
            })
        }
    };
    let image = app.capture(&scene.target).unwrap();
    let first = assert_matches(&image, &sheet, reference(q_sun));
    let q_turned = Quat::from_euler(EulerRot::YXZ, 0.9, -0.3, 0.0);
    app.world_mut()
        .entity_mut(sun)
        .insert(Transform::from_rotation(q_turned));
    let image = app.capture(&scene.target).unwrap();
    let second = assert_matches(&image, &sheet, reference(q_turned));
    println!(
        "own frames: max error {:.3}/255, then {:.3}/255",
        first, second
    );
    let material = app
        .world()
        .resource::<Assets<BadfMaterial>>()
        .get(&shared)
        .unwrap();
    assert_eq!(
        material.frame, own,
        "no entity's frame is written into the material"
    );
}

/// A camera-attached frame follows each camera: two cameras on opposite sides see the same
/// shading, while a world frame gives them different images.
#[test]
fn a_camera_frame_follows_each_camera() {
    let sheet = SwatchSheet::single(64);
    let mut app = Headless::quiet();
    let front = sheet.spawn(app.world_mut(), vec![BadfMaterial::new(toon()).unwrap()]);
    let swatch = front.swatches[0];
    app.world_mut()
        .entity_mut(swatch)
        .insert(IlluminationFrameSource::Camera(Quat::IDENTITY));
    // A second camera looking at the same sphere from +X, into its own target.
    let side_target = app
        .world_mut()
        .resource_mut::<Assets<Image>>()
        .add(bevy_badf::headless::target_image(64, 64));
    let side_cam = app
        .world_mut()
        .spawn(sheet.camera(side_target.clone()))
        .id();
    app.world_mut()
        .entity_mut(side_cam)
        .insert(Transform::from_xyz(5.0, 0.0, 0.0).looking_at(Vec3::ZERO, Vec3::Y));
    let ctx = EvalContext {
        frame: IlluminationFrame::view(DQuat::IDENTITY),
        ..Default::default()
    };
    let a = app.capture(&front.target).unwrap();
    let b = app.capture(&side_target).unwrap();
    // From either camera the sphere looks like the identity-view reference.
    assert_matches(&a, &sheet, |_| Some((toon(), ctx)));
    assert_matches(&b, &sheet, |_| Some((toon(), ctx)));
    // With the frame fixed in world space the side view differs from the front view.
    app.world_mut()
        .entity_mut(swatch)
        .insert(IlluminationFrameSource::World(Quat::IDENTITY));
    let a = app.capture(&front.target).unwrap();
    let b = app.capture(&side_target).unwrap();
    let differ = a
        .data
        .as_ref()
        .unwrap()
        .iter()
        .zip(b.data.as_ref().unwrap())
        .filter(|(x, y)| x.abs_diff(**y) > 8)
        .count();
    assert!(
        differ > 500,
        "world frame: front and side views should differ ({differ})"
    );
    // The side view matches the reference with the camera rotated.
    let cam = Transform::from_xyz(5.0, 0.0, 0.0)
        .looking_at(Vec3::ZERO, Vec3::Y)
        .rotation
        .as_dquat();
    let side = EvalContext {
        frame: IlluminationFrame::WORLD,
        world_from_view: cam,
    };
    // The reference's camera rotation carries the sheet's view-space normals into world space.
    assert_matches(&b, &sheet, |_| Some((toon(), side)));
}

/// One material shared by many swatches (drawn instanced) and several materials at once.
#[test]
fn shared_and_several_materials_in_one_scene() {
    let sheet = SwatchSheet::for_count(9, 48);
    let mut app = Headless::quiet();
    let mut badfs = Vec::new();
    let mut handles = Vec::new();
    let shared = app
        .world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .add(BadfMaterial::new(toon()).unwrap());
    for i in 0..9 {
        if i % 3 == 0 {
            let mut b = toon();
            b.layers[0].color = Rgba::rgb(0.2, 0.4 + 0.05 * i as f64, 0.9);
            handles.push(
                app.world_mut()
                    .resource_mut::<Assets<BadfMaterial>>()
                    .add(BadfMaterial::new(b.clone()).unwrap()),
            );
            badfs.push(b);
        } else {
            handles.push(shared.clone());
            badfs.push(toon());
        }
    }
    let scene = sheet.spawn_handles(app.world_mut(), handles);
    let image = app.capture(&scene.target).unwrap();
    assert_matches(&image, &sheet, |i| {
        badfs
            .get(i as usize)
            .map(|b| (b.clone(), EvalContext::default()))
    });
}

/// Skinned and morphed meshes go through Bevy's vertex shader: a sphere moved one swatch to
/// the right by its joint, and one moved by a morph target, shade like the reference there.
#[test]
fn skinned_and_morphed_meshes() {
    let sheet = SwatchSheet {
        cols: 3,
        rows: 1,
        cell: 64,
    };
    let mut app = Headless::quiet();
    let scene = sheet.spawn(app.world_mut(), vec![BadfMaterial::new(toon()).unwrap()]);
    let material = MeshMaterial3d(scene.materials[0].clone());
    let (sectors, stacks) = sheet.tessellation();
    let base = bevy_badf::meshes::sphere(sectors, stacks);
    let count = base.count_vertices();
    let left = sheet.center(0);
    // Skinned: every vertex on joint 0, which sits 2 units (one swatch) to the right.
    let skinned = base
        .clone()
        .with_inserted_attribute(
            Mesh::ATTRIBUTE_JOINT_INDEX,
            VertexAttributeValues::Uint16x4(vec![[0; 4]; count]),
        )
        .with_inserted_attribute(
            Mesh::ATTRIBUTE_JOINT_WEIGHT,
            vec![[1.0f32, 0.0, 0.0, 0.0]; count],
        );
    let world = app.world_mut();
    let skinned = world.resource_mut::<Assets<Mesh>>().add(skinned);
    let bindposes = world
        .resource_mut::<Assets<SkinnedMeshInverseBindposes>>()
        .add(vec![Mat4::IDENTITY]);
    let joint = world
        .spawn(Transform::from_xyz(left.x + 2.0, left.y, 0.0))
        .id();
    world.spawn((
        Mesh3d(skinned),
        material.clone(),
        SkinnedMesh {
            inverse_bindposes: bindposes,
            joints: vec![joint],
        },
        Transform::from_xyz(left.x, left.y, 0.0),
        NoFrustumCulling,
    ));
    // Morphed: one target that moves every vertex 4 units (two swatches) to the right.
    let morphed = base.with_morph_targets(vec![
        MorphAttributes::new(
            Vec3::X * 4.0,
            Vec3::ZERO,
            Vec3::ZERO
        );
        count
    ]);
    let morphed = world.resource_mut::<Assets<Mesh>>().add(morphed);
    world.spawn((
        Mesh3d(morphed),
        material,
        MeshMorphWeights::Value { weights: vec![1.0] },
        Transform::from_xyz(left.x, left.y, 0.0),
        NoFrustumCulling,
    ));
    let image = app.capture(&scene.target).unwrap();
    // All three swatches were drawn and compared (an undrawn one would be black and fail).
    assert_matches(&image, &sheet, |_| Some((toon(), EvalContext::default())));
}

/// An invalid edit (NaN, f > c, too many layers) is logged and undone: the material keeps its
/// last valid BADF and the image does not change; the next valid edit shows.
#[test]
fn invalid_edits_keep_the_last_good_look() {
    let sheet = SwatchSheet::single(64);
    let mut app = Headless::quiet();
    let scene = sheet.spawn(app.world_mut(), vec![BadfMaterial::new(toon()).unwrap()]);
    let before = app.capture(&scene.target).unwrap();
    let handle = scene.materials[0].clone();
    let edits: [fn(&mut Badf); 3] = [
        |b| b.layers[0].profile.cut_off = f64::NAN,
        |b| b.layers[1].profile.fall_off = 3.0,
        |b| b.layers = vec![b.layers[0].clone(); MAX_LAYERS + 1],
    ];
    for edit in edits {
        edit(
            &mut app
                .world_mut()
                .resource_mut::<Assets<BadfMaterial>>()
                .get_mut(&handle)
                .unwrap()
                .badf,
        );
        let after = app.capture(&scene.target).unwrap();
        assert_eq!(
            app.world_mut()
                .resource::<Assets<BadfMaterial>>()
                .get(&handle)
                .unwrap()
                .badf,
            toon()
        );
        assert_eq!(before.data, after.data, "an invalid edit changed the image");
    }
    // A valid edit applies.
    let mut recolored = toon();
    recolored.layers[0].color = Rgba::rgb(0.2, 0.9, 0.4);
    app.world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .get_mut(&handle)
        .unwrap()
        .badf = recolored.clone();
    let after = app.capture(&scene.target).unwrap();
    assert_matches(&after, &sheet, |_| {
        Some((recolored.clone(), EvalContext::default()))
    });
}

/// Edits to the asset and to the frame's light show in the very next rendered frame.
#[test]
fn changes_show_on_the_next_frame() {
    let sheet = SwatchSheet::single(64);
    let mut app = Headless::quiet();
    let scene = sheet.spawn(app.world_mut(), vec![BadfMaterial::new(toon()).unwrap()]);
    let q1 = Quat::from_rotation_y(-0.5);
    let sun = app
        .world_mut()
        .spawn((DirectionalLight::default(), Transform::from_rotation(q1)))
        .id();
    app.world_mut()
        .entity_mut(scene.swatches[0])
        .insert(IlluminationFrameSource::light(sun));
    app.capture(&scene.target).unwrap();
    let ctx = |q: Quat| EvalContext {
        frame: IlluminationFrame::world(q.as_dquat()),
        ..Default::default()
    };
    // Edit the asset: one frame later the new colour is on screen.
    let handle = scene.materials[0].clone();
    let mut edited = toon();
    edited.layers[0].color = Rgba::rgb(0.3, 0.8, 0.5);
    app.world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .get_mut(&handle)
        .unwrap()
        .badf = edited.clone();
    let image = app.capture_next(&scene.target).unwrap();
    assert_matches(&image, &sheet, |_| Some((edited.clone(), ctx(q1))));
    // Turn the sun: one frame later the shading has turned.
    let q2 = Quat::from_rotation_x(0.6);
    app.world_mut()
        .entity_mut(sun)
        .insert(Transform::from_rotation(q2));
    let image = app.capture_next(&scene.target).unwrap();
    assert_matches(&image, &sheet, |_| Some((edited.clone(), ctx(q2))));
}

/// An HDR camera writes the same authored colours (linear HDR target, no tonemapping).
#[test]
fn hdr_cameras_keep_authored_colours() {
    let sheet = SwatchSheet::single(64);
    let mut app = Headless::quiet();
    let scene = sheet.spawn(app.world_mut(), vec![BadfMaterial::new(toon()).unwrap()]);
    app.world_mut()
        .entity_mut(scene.camera)
        .insert(bevy::camera::Hdr);
    let image = app.capture(&scene.target).unwrap();
    assert_matches(&image, &sheet, |_| Some((toon(), EvalContext::default())));
}
