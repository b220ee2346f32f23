//! Scalar key axes on the GPU against the f64 reference, pixel by pixel under a perspective
//! camera: `Depth` (per pixel, alone and as a tensor product with per-pixel or per-draw key
//! directions), `Time` (per draw, at fixed timestamps, looped) and `Value` (per draw, one value
//! per entity, with per-draw key directions). Fixtures: `common::axes`.

use std::time::Duration;

use bevy::math::{DQuat, DVec3};
use bevy::prelude::*;
use bevy_badf::headless::Headless;
use bevy_badf::keys::{BadfValue, KeyedBadf};
use bevy_badf::material::BadfMaterial;
use bevy_badf::model::*;
use core::f64::consts::PI;

use crate::common::axes::{Ball, H, W, axis, compare, directions, spawn_scene, two_layers};

/// A `Depth` axis across a row of balls from 3 to 24 units away (near 3, far 24): alone (top
/// row) and as a tensor product with two per-pixel key directions (bottom row). Each pixel's s
/// comes from its own distance, so the look varies across each ball as well as along the row;
/// the same pixels as the f64 reference.
#[test]
fn depth_keys_follow_each_pixels_distance() {
    let depth = AxisSource::Depth {
        near: 3.0,
        far: 24.0,
    };
    let colors = [
        Rgba::rgb(0.95, 0.2, 0.1),
        Rgba::rgb(0.5, 0.9, 0.2),
        Rgba::rgb(0.1, 0.3, 0.95),
    ];
    let alone = Keys {
        axis: Some(axis(depth, &[0.0, 0.45, 1.0], &colors, &[1.0, 2.2, PI])),
        ..Keys::default()
    };
    let tensor = Keys {
        source: KeySource::ViewInWorldPerPixel,
        level: 4,
        keys: directions(),
        axis: Some(axis(depth, &[0.0, 1.0], &colors[..2], &[1.0, 2.6])),
    };
    let mut balls = Vec::new();
    for (row, keys) in [(0.55, &alone), (-0.55, &tensor)] {
        for j in 0..4 {
            let z = [2.6, 6.5, 12.0, 22.0][j];
            let x = [-1.5, -0.5, 0.5, 1.5][j] * 0.42 * z;
            balls.push(Ball {
                centre: DVec3::new(x * 0.9, row * 0.36 * z, -z),
                radius: 0.17 * z,
                keyed: KeyedBadf::new(two_layers(), keys.clone()).unwrap(),
                input: Box::new(Some),
            });
        }
    }
    let (eye, rotation) = (DVec3::ZERO, DQuat::IDENTITY);
    let mut app = Headless::quiet();
    let (target, _) = spawn_scene(&mut app, eye, rotation, &balls);
    let image = app.capture(&target).unwrap();
    let m = compare(&image, eye, rotation, &balls);
    m.assert_within("depth keys", 300);
    let (compared, moved) = (&m.compared, &m.moved);
    // In each row the nearest ball is at the first key and the farther ones move away from it.
    for row in [0, 4] {
        assert!(moved[row] * 10 < compared[row], "{moved:?} of {compared:?}");
        for j in row + 1..row + 4 {
            assert!(moved[j] * 2 > compared[j], "{moved:?} of {compared:?}");
        }
    }
}

/// A `Depth` axis with per-draw key directions (`ViewInWorld`, the camera turned between the
/// +Z and +X keys): the directions' weights are found once per view × draw on the CPU and read
/// from the draw's keyed entry, the axis' weights per pixel; four balls along the view at 3 to
/// 22 units, each pixel as the reference (ω the camera's direction, s its own distance).
#[test]
fn depth_keys_with_per_draw_directions_take_the_draws_weights() {
    let colors = [Rgba::rgb(0.95, 0.2, 0.1), Rgba::rgb(0.1, 0.3, 0.95)];
    let keys = Keys {
        source: KeySource::ViewInWorld,
        level: 4,
        keys: directions(),
        axis: Some(axis(
            AxisSource::Depth {
                near: 3.0,
                far: 24.0,
            },
            &[0.0, 1.0],
            &colors,
            &[1.0, 2.6],
        )),
    };
    let rotation = DQuat::from_rotation_y(0.5);
    let eye = DVec3::ZERO;
    let (forward, right) = (rotation * -DVec3::Z, rotation * DVec3::X);
    let balls: Vec<Ball> = [2.6, 6.5, 12.0, 22.0]
        .iter()
        .enumerate()
        .map(|(j, &z)| Ball {
            centre: forward * z + right * ([-1.5, -0.5, 0.5, 1.5][j] * 0.38 * z),
            radius: 0.17 * z,
            keyed: KeyedBadf::new(two_layers(), keys.clone()).unwrap(),
            input: Box::new(Some),
        })
        .collect();
    // ω is the camera's direction, between the keys: both weigh in.
    let omega = bevy_badf::keys::key_direction(
        KeySource::ViewInWorld,
        DVec3::Z,
        &EvalContext {
            world_from_view: rotation,
            ..Default::default()
        },
        DQuat::IDENTITY,
    );
    let w = balls[0].keyed.weights.eval(omega);
    assert!(w.iter().all(|&x| x > 0.1), "{w:?}");
    let mut app = Headless::quiet();
    let (target, _) = spawn_scene(&mut app, eye, rotation, &balls);
    let image = app.capture(&target).unwrap();
    let m = compare(&image, eye, rotation, &balls);
    m.assert_within("depth × per-draw keys", 300);
    let (compared, moved) = (&m.compared, &m.moved);
    assert!(
        moved[0] * 10 < compared[0] && moved[3] * 2 > compared[3],
        "{moved:?}"
    );
}

/// A `Time` axis (period 2 s: a pulse from red to blue and back) at fixed timestamps of
/// Bevy's virtual clock (paused and set): each frame as the reference at that time says, and
/// a timestamp one period later draws the same picture.
#[test]
fn time_keys_follow_the_clock_and_loop() {
    let colors = [
        Rgba::rgb(0.95, 0.2, 0.1),
        Rgba::rgb(0.1, 0.3, 0.95),
        Rgba::rgb(0.95, 0.2, 0.1),
    ];
    let keys = Keys {
        axis: Some(axis(
            AxisSource::Time { period: Some(2.0) },
            &[0.0, 1.0, 2.0],
            &colors,
            &[1.0, 2.4, 1.0],
        )),
        ..Keys::default()
    };
    let ball = |x: f64| Ball {
        centre: DVec3::new(x, 0.0, -4.0),
        radius: 0.9,
        keyed: KeyedBadf::new(two_layers(), keys.clone()).unwrap(),
        input: Box::new(|_| None),
    };
    let mut balls = vec![ball(-1.0), ball(1.0)];
    let (eye, rotation) = (DVec3::ZERO, DQuat::IDENTITY);
    let mut app = Headless::quiet();
    let (target, _) = spawn_scene(&mut app, eye, rotation, &balls);
    app.world_mut().resource_mut::<Time<Virtual>>().pause();
    let mut pictures = Vec::new();
    for t in [0.3, 1.45, 2.3] {
        app.world_mut()
            .resource_mut::<Time<Virtual>>()
            .advance_to(Duration::from_secs_f64(t));
        let image = if pictures.is_empty() {
            app.capture(&target).unwrap()
        } else {
            app.capture_next(&target).unwrap()
        };
        let seconds = app.world().resource::<Time>().elapsed_secs_f64();
        assert!(
            (seconds - t).abs() < 1e-6,
            "the clock reads {seconds}, set to {t}"
        );
        for b in &mut balls {
            b.input = Box::new(move |_| Some(seconds));
        }
        let m = compare(&image, eye, rotation, &balls);
        m.assert_within(&format!("time keys at {t} s"), 3000);
        assert!(m.moved.iter().all(|&n| n > 1000), "{:?}", m.moved);
        pictures.push(image.data.unwrap());
    }
    let differs = |a: &[u8], b: &[u8]| a.iter().zip(b).filter(|(x, y)| x.abs_diff(**y) > 1).count();
    assert!(
        differs(&pictures[0], &pictures[1]) > 5000,
        "the look moves with the clock"
    );
    assert_eq!(
        differs(&pictures[0], &pictures[2]),
        0,
        "one period later, the same picture"
    );
}

/// A `Value` axis with per-draw key directions (`ViewInWorld`, the camera turned between the
/// +Z and +X keys): four balls on one shared material, three with their own `BadfValue` and
/// one without (the first key), each as the reference; a value changed between frames moves
/// that ball's look alone.
#[test]
fn value_keys_follow_each_entitys_value() {
    let colors = [
        Rgba::rgb(0.95, 0.2, 0.1),
        Rgba::rgb(0.9, 0.9, 0.2),
        Rgba::rgb(0.1, 0.3, 0.95),
    ];
    let keys = Keys {
        source: KeySource::ViewInWorld,
        level: 4,
        keys: directions(),
        axis: Some(axis(
            AxisSource::Value,
            &[-1.0, 0.0, 10.0],
            &colors,
            &[0.9, 1.8, 2.8],
        )),
    };
    let values = [Some(-3.0), Some(3.0), Some(25.0), None];
    let rotation = DQuat::from_rotation_y(0.5);
    let eye = rotation * DVec3::new(0.0, 0.0, 6.0);
    let right = rotation * DVec3::X;
    let mut balls: Vec<Ball> = values
        .iter()
        .enumerate()
        .map(|(i, &value)| Ball {
            centre: right * (i as f64 - 1.5) * 1.9,
            radius: 0.85,
            keyed: KeyedBadf::new(two_layers(), keys.clone()).unwrap(),
            input: Box::new(move |_| value),
        })
        .collect();
    let mut app = Headless::quiet();
    // One shared material: spawn_scene gives each ball its own; share the first's.
    let (target, entities) = spawn_scene(&mut app, eye, rotation, &balls);
    let shared = app
        .world()
        .get::<MeshMaterial3d<BadfMaterial>>(entities[0])
        .unwrap()
        .clone();
    for (e, value) in entities.iter().zip(values) {
        let mut entity = app.world_mut().entity_mut(*e);
        entity.insert(shared.clone());
        if let Some(v) = value {
            entity.insert(BadfValue(v as f32));
        }
    }
    let image = app.capture(&target).unwrap();
    let m = compare(&image, eye, rotation, &balls);
    m.assert_within("value keys", 1500);
    // Balls 1 and 2 lie past the first key; ball 0 below it and ball 3 without a value take it.
    let moved = &m.moved;
    assert!(moved[1] > 1000 && moved[2] > 1000, "{moved:?}");
    assert_eq!((moved[0], moved[3]), (0, 0));
    // Ball 1 (value 3) changes to 8: only its look moves.
    app.world_mut()
        .entity_mut(entities[1])
        .insert(BadfValue(8.0));
    balls[1].input = Box::new(|_| Some(8.0));
    let next = app.capture_next(&target).unwrap();
    compare(&next, eye, rotation, &balls).assert_within("value keys after the change", 1500);
    let (a, b) = (image.data.unwrap(), next.data.unwrap());
    let changed: Vec<usize> = (0..W as usize)
        .filter(|&x| {
            (0..H as usize)
                .any(|y| a[(y * W as usize + x) * 4].abs_diff(b[(y * W as usize + x) * 4]) > 2)
        })
        .collect();
    assert!(!changed.is_empty(), "the changed value moved the look");
    // Every changed column is within ball 1's part of the picture (the second quarter).
    let quarter = W as usize / 4;
    assert!(
        changed
            .iter()
            .all(|&x| (quarter - 8..2 * quarter + 8).contains(&x)),
        "columns {}..={}",
        changed[0],
        changed[changed.len() - 1]
    );
}
