//! GPU tests of directional control: keyed BADFs rendered on the Vulkan device match the f64
//! reference (KeyedBadf) at the keys and in between, for each key source.

mod common;

use core::f64::consts::PI;

use bevy::math::{DQuat, DVec3};
use bevy::prelude::*;
use bevy_badf::headless::{Headless, SwatchSheet};
use bevy_badf::keys::KeyedBadf;
use bevy_badf::material::{BadfKeys, BadfMaterial};
use bevy_badf::model::*;
use common::{base, front_back};

const TOL: f64 = 2.0 / 255.0;

fn check(image: &Image, sheet: &SwatchSheet, refs: &[(Badf, EvalContext)]) {
    let cmp = common::compare_sheet(image, sheet, 0.95, 3e-3, TOL, |i| {
        refs.get(i as usize).cloned()
    })
    .unwrap();
    println!(
        "keyed: {} pixels, max error {:.3}/255",
        cmp.pixels, cmp.max_err
    );
    cmp.assert_clean(refs.len() * sheet.interior_pixels(0.95));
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
    let refs: Vec<(Badf, EvalContext)> = frames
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
        .collect();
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
    assert!(
        app.world_mut()
            .resource::<Assets<BadfMaterial>>()
            .get(&handle)
            .unwrap()
            .keys_ready()
    );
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
    assert!(m.keys_ready());
}
