//! GPU tests of directional control: keyed BADFs rendered on the Vulkan device match the f64
//! reference (KeyedBadf) at the keys and in between, for each key source.

use crate::common;

use core::f64::consts::PI;

use bevy::math::{DQuat, DVec3};
use bevy::prelude::*;
use bevy_badf::headless::{Headless, SwatchSheet};
use bevy_badf::keys::KeyedBadf;
use bevy_badf::material::{BadfKeys, BadfMaterial, KeyWeightImages};
use bevy_badf::model::*;
use common::{base, front_back};

const TOL: f64 = 2.0 / 255.0;

fn check(image: &Image, sheet: &SwatchSheet, refs: &[(Badf, EvalContext)]) {
    common::check_sheet("keyed", image, sheet, refs);
}

/// The reference of each frame for `LightInView` keys: the keyed BADF at the frame's main light.
fn light_key_refs(keyed: &KeyedBadf, frames: &[IlluminationFrame]) -> Vec<(Badf, EvalContext)> {
    frames
        .iter()
        .map(|f| {
            let ctx = EvalContext {
                frame: *f,
                ..Default::default()
            };
            let omega = bevy_badf::keys::key_direction(
                KeySource::LightInView,
                DVec3::Z,
                &ctx,
                DQuat::IDENTITY,
            );
            (keyed.at(omega), ctx)
        })
        .collect()
}

/// Light keys follow each entity's own frame: one keyed material shared by four entities,
/// each with an `IlluminationFrameSource` turned to the front key, the back key and in between
/// (the draw's frame reaches the vertex stage's ω through the scene table).
#[test]
fn light_keys_follow_each_entitys_own_frame_on_a_shared_material() {
    use bevy_badf::frame::IlluminationFrameSource;
    let keys = front_back(KeySource::LightInView);
    let keyed = KeyedBadf::new(base(), keys.clone()).unwrap();
    let angles = [0.0, PI, PI / 2.0, 2.2];
    let sheet = SwatchSheet::for_count(angles.len(), 64);
    let mut app = Headless::quiet();
    let shared = app
        .world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .add(BadfMaterial::new(base()).unwrap().with_keys(keys).unwrap());
    let scene = sheet.spawn_handles(app.world_mut(), vec![shared; angles.len()]);
    for (entity, a) in scene.swatches.iter().zip(angles) {
        app.world_mut()
            .entity_mut(*entity)
            .insert(IlluminationFrameSource::World(Quat::from_rotation_y(
                a as f32,
            )));
    }
    let image = app.capture(&scene.target).unwrap();
    let frames: Vec<IlluminationFrame> = angles
        .iter()
        .map(|a| IlluminationFrame::world(Quat::from_rotation_y(*a as f32).as_dquat()))
        .collect();
    let refs = light_key_refs(&keyed, &frames);
    assert!((refs[1].0.layers[0].profile.fall_off - 1.2).abs() < 1e-4);
    check(&image, &sheet, &refs);
}

/// Light keyed in view space: the frame turned so its main light is at the front key, the back
/// key, and in between.
#[test]
fn light_keys_show_each_key_and_blend_between() {
    let keys = front_back(KeySource::LightInView);
    let keyed = KeyedBadf::new(base(), keys.clone()).unwrap();
    let frames =
        [0.0, PI, PI / 2.0, 2.2].map(|a| IlluminationFrame::world(DQuat::from_rotation_y(a)));
    let sheet = SwatchSheet::for_count(frames.len(), 64);
    let mut app = Headless::quiet();
    let materials = frames
        .iter()
        .map(|f| {
            BadfMaterial::new(base())
                .unwrap()
                .with_frame(*f)
                .with_keys(keys.clone())
                .unwrap()
        })
        .collect();
    let scene = sheet.spawn(app.world_mut(), materials);
    let image = app.capture(&scene.target).unwrap();
    let refs = light_key_refs(&keyed, &frames);
    // The front and back swatches are the keys' looks; the others blend.
    assert!((refs[0].0.layers[0].profile.fall_off - PI / 2.0).abs() < 1e-5);
    assert!((refs[1].0.layers[0].profile.fall_off - 1.2).abs() < 1e-5);
    let mid = refs[2].0.layers[0].profile.fall_off;
    assert!(mid > 1.2 + 1e-3 && mid < PI / 2.0 - 1e-3, "{mid}");
    check(&image, &sheet, &refs);
}

/// View keyed in the object's space, set through the `BadfKeys` component: rotating the object
/// changes its look, as the reference says.
#[test]
fn object_space_view_keys_follow_the_object() {
    let keys = front_back(KeySource::ViewInObject);
    let keyed = KeyedBadf::new(base(), keys.clone()).unwrap();
    let rotations = [0.0, PI, 1.3].map(DQuat::from_rotation_y);
    let sheet = SwatchSheet::for_count(rotations.len(), 64);
    let mut app = Headless::quiet();
    let materials = rotations
        .iter()
        .map(|_| BadfMaterial::new(base()).unwrap())
        .collect();
    let scene = sheet.spawn(app.world_mut(), materials);
    for (e, q) in scene.swatches.iter().zip(rotations) {
        let mut entity = app.world_mut().entity_mut(*e);
        entity.insert(BadfKeys(keys.clone()));
        entity.get_mut::<Transform>().unwrap().rotation = q.as_quat();
    }
    let image = app.capture(&scene.target).unwrap();
    let refs: Vec<(Badf, EvalContext)> = rotations
        .iter()
        .map(|q| {
            let ctx = EvalContext::default();
            let omega = bevy_badf::keys::key_direction(KeySource::ViewInObject, DVec3::Z, &ctx, *q);
            (keyed.at(omega), ctx)
        })
        .collect();
    check(&image, &sheet, &refs);
}

/// A material without keys keeps running the unkeyed shader (no BADF_KEYS), and an invalid key
/// set (keys too close) is rejected and the last good state kept.
#[test]
fn invalid_keys_keep_the_last_good_state() {
    let sheet = SwatchSheet::single(48);
    let mut app = Headless::quiet();
    let keys = front_back(KeySource::LightInView);
    let scene = sheet.spawn(
        app.world_mut(),
        vec![
            BadfMaterial::new(base())
                .unwrap()
                .with_keys(keys.clone())
                .unwrap(),
        ],
    );
    app.capture(&scene.target).unwrap();
    let handle = scene.materials[0].clone();
    let solved = |app: &mut Headless, keys: &Keys| {
        app.world_mut()
            .resource::<KeyWeightImages>()
            .get(keys)
            .is_some()
    };
    assert!(solved(&mut app, &keys));
    let mut bad = keys.clone();
    bad.keys[1].direction = DVec3::new(0.0, 0.001, 1.0); // ~0.06° from key 0
    app.world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .get_mut(&handle)
        .unwrap()
        .keys = bad;
    app.capture(&scene.target).unwrap();
    let m = app
        .world_mut()
        .resource::<Assets<BadfMaterial>>()
        .get(&handle)
        .unwrap()
        .clone();
    assert_eq!(m.keys, keys);
    assert!(solved(&mut app, &m.keys));
}

/// Under a perspective camera, turned so that its direction lies between two keys: the per-draw
/// sources give each object one look (ω = the camera's direction, found in the vertex stage),
/// the per-pixel ones a look that follows the view vector across the object — each as the f64
/// reference says, pixel by pixel (the ray through each pixel centre hits the sphere at the
/// point whose v the reference takes).
#[test]
fn perspective_keys_per_draw_and_per_pixel_match_the_reference() {
    use bevy::camera::RenderTarget;
    use bevy::core_pipeline::tonemapping::{DebandDither, Tonemapping};
    use bevy_badf::headless::target_image;

    // One fill layer (ρ = 1 for every u) whose colour is keyed: a pixel shows c(ω) alone.
    let fill = Badf::new(
        Rgba::rgb(0.0, 0.0, 0.0),
        vec![
            Layer::new(
                DVec3::Z,
                ShadingType::Diffuse,
                Profile::new(PI, PI, PI).unwrap(),
                Rgba::rgb(0.9, 0.2, 0.1),
                Blend::Alpha,
            )
            .unwrap(),
        ],
    )
    .unwrap();
    let keys = |source| Keys {
        source,
        level: 5,
        keys: vec![
            Key {
                direction: DVec3::Z,
                layers: vec![],
            },
            Key {
                direction: DVec3::X,
                layers: vec![LayerKey {
                    color: Some(Rgba::rgb(0.1, 0.8, 0.3)),
                    ..Default::default()
                }],
            },
        ],
        axis: None,
    };
    let sources = [KeySource::ViewInWorld, KeySource::ViewInWorldPerPixel];
    let (w, h) = (320u32, 160u32);
    let fov = 50f64.to_radians();
    let angle = 0.6f64; // the camera's direction: 34° from the +Z key towards the +X key
    let rotation = DQuat::from_rotation_y(angle);
    let eye = rotation * DVec3::new(0.0, 0.0, 4.0);
    let right = rotation * DVec3::X;
    let centres = [-1.05, 1.05].map(|s| right * s);
    let radius = 0.95;

    let mut app = Headless::quiet();
    let world = app.world_mut();
    let target = world
        .resource_mut::<Assets<Image>>()
        .add(target_image(w, h));
    let mesh = world
        .resource_mut::<Assets<Mesh>>()
        .add(bevy_badf::meshes::sphere(96, 64));
    for (source, c) in sources.iter().zip(centres) {
        let material = BadfMaterial::new(fill.clone())
            .unwrap()
            .with_keys(keys(*source))
            .unwrap();
        let material = world.resource_mut::<Assets<BadfMaterial>>().add(material);
        world.spawn((
            Mesh3d(mesh.clone()),
            MeshMaterial3d(material),
            Transform::from_translation(c.as_vec3()).with_scale(Vec3::splat(radius as f32)),
        ));
    }
    world.spawn((
        Camera3d::default(),
        Camera {
            clear_color: ClearColorConfig::Custom(Color::BLACK),
            ..default()
        },
        RenderTarget::Image(target.clone().into()),
        Projection::from(PerspectiveProjection {
            fov: fov as f32,
            ..default()
        }),
        Transform::from_translation(eye.as_vec3()).looking_at(Vec3::ZERO, Vec3::Y),
        Tonemapping::None,
        DebandDither::Disabled,
        Msaa::Off,
    ));
    let image = app.capture(&target).unwrap();
    let data = image.data.as_deref().unwrap();

    let ctx = EvalContext {
        world_from_view: rotation,
        ..Default::default()
    };
    let keyed = sources.map(|s| KeyedBadf::new(fill.clone(), keys(s)).unwrap());
    let (tan, aspect) = ((fov / 2.0).tan(), f64::from(w) / f64::from(h));
    let mut compared = [0usize; 2];
    let mut max_err = 0f64;
    let mut range = [(f64::MAX, f64::MIN); 2];
    for py in 0..h {
        for px in 0..w {
            let x = ((f64::from(px) + 0.5) / f64::from(w) * 2.0 - 1.0) * tan * aspect;
            let y = (1.0 - (f64::from(py) + 0.5) / f64::from(h) * 2.0) * tan;
            let dir = (rotation * DVec3::new(x, y, -1.0)).normalize();
            // The nearest sphere the ray hits, and where.
            let hit = centres
                .iter()
                .enumerate()
                .filter_map(|(i, c)| {
                    let oc = eye - *c;
                    let b = oc.dot(dir);
                    let disc = b * b - (oc.length_squared() - radius * radius);
                    (disc > 0.0).then(|| (i, -b - disc.sqrt()))
                })
                .min_by(|a, b| a.1.total_cmp(&b.1));
            let Some((i, t)) = hit else { continue };
            let p = eye + dir * t;
            let n = (p - centres[i]) / radius;
            let v = (eye - p).normalize();
            if n.dot(v) < 0.3 {
                continue; // near the silhouette, where the tessellated sphere differs
            }
            let want = keyed[i].eval(n, v, &ctx, DQuat::IDENTITY);
            let o = ((py * w + px) * 4) as usize;
            for ch in 0..3 {
                let got = f64::from(data[o + ch]) / 255.0;
                max_err = max_err.max((got - want[ch]).abs());
            }
            let g = f64::from(data[o + 1]) / 255.0;
            range[i] = (range[i].0.min(g), range[i].1.max(g));
            compared[i] += 1;
        }
    }
    println!(
        "perspective keys: {compared:?} pixels (per draw, per pixel), max error {:.3}/255, green range per draw {:.3}–{:.3}, per pixel {:.3}–{:.3}",
        max_err * 255.0,
        range[0].0,
        range[0].1,
        range[1].0,
        range[1].1
    );
    assert!(compared.iter().all(|&c| c >= 4000), "{compared:?}");
    assert!(max_err <= TOL, "max error {:.3}/255", max_err * 255.0);
    // Per draw one look; per pixel a look that varies across the sphere.
    assert!(range[0].1 - range[0].0 <= 1.0 / 255.0, "{:?}", range[0]);
    assert!(range[1].1 - range[1].0 >= 0.1, "{:?}", range[1]);
}

/// Two cameras see one keyed entity: each view draws the keyed layers blended for its own
/// rotation (the vertex stage picks the view's entry of the entity's keyed slot by the view's
/// rotation). The second camera is the first rolled by π about its axis (the sheet's
/// comparison takes each pixel's normal in view space, so both pictures compare as they are);
/// keys on ±X of view space make the two views see different keys (the main light is at +X in
/// one view and at −X in the other).
#[test]
fn each_camera_draws_the_keys_of_its_own_view() {
    use bevy::camera::RenderTarget;
    let mut keys = front_back(KeySource::LightInView);
    keys.keys[0].direction = DVec3::X;
    keys.keys[1].direction = -DVec3::X;
    let keyed = KeyedBadf::new(base(), keys.clone()).unwrap();
    let frame = IlluminationFrame::world(DQuat::from_rotation_y(1.1));
    let sheet = SwatchSheet::for_count(2, 64);
    let mut app = Headless::quiet();
    let material = BadfMaterial::new(base())
        .unwrap()
        .with_frame(frame)
        .with_keys(keys)
        .unwrap();
    let scene = sheet.spawn(app.world_mut(), vec![material.clone(), material]);
    let (w, h) = sheet.size();
    let rolled_target = app
        .world_mut()
        .resource_mut::<Assets<Image>>()
        .add(bevy_badf::headless::target_image(w, h));
    let roll = Quat::from_rotation_z(core::f32::consts::PI);
    let rolled = app
        .world_mut()
        .spawn(sheet.camera(rolled_target.clone()))
        .id();
    let mut e = app.world_mut().entity_mut(rolled);
    e.get_mut::<Transform>().unwrap().rotation = roll;
    e.get_mut::<Camera>().unwrap().order = 1;
    let image = app.capture(&scene.target).unwrap();
    let rolled_image = app.capture(&rolled_target).unwrap();
    assert!(matches!(
        app.world().get::<RenderTarget>(rolled),
        Some(RenderTarget::Image(t)) if t.handle == rolled_target
    ));
    let refs_for = |world_from_view: DQuat| -> Vec<(Badf, EvalContext)> {
        let ctx = EvalContext {
            frame,
            world_from_view,
        };
        let omega =
            bevy_badf::keys::key_direction(KeySource::LightInView, DVec3::Z, &ctx, DQuat::IDENTITY);
        vec![(keyed.at(omega), ctx); 2]
    };
    let front = refs_for(DQuat::IDENTITY);
    let back = refs_for(roll.as_dquat());
    assert!(
        (front[0].0.layers[0].profile.fall_off - back[0].0.layers[0].profile.fall_off).abs() > 0.2,
        "the two views see different keys"
    );
    check(&image, &sheet, &front);
    check(&rolled_image, &sheet, &back);
}
