//! Scalar key axes on the GPU against the f64 reference, pixel by pixel under a perspective
//! camera: `Depth` (per pixel, alone and as a tensor product with per-pixel or per-draw key
//! directions),
//! `Time` (per draw, at fixed timestamps, looped) and `Value` (per draw, one value per entity,
//! with per-draw key directions).

use std::time::Duration;

use bevy::camera::RenderTarget;
use bevy::core_pipeline::tonemapping::{DebandDither, Tonemapping};
use bevy::math::{DQuat, DVec3};
use bevy::prelude::*;
use bevy_badf::headless::{Headless, target_image};
use bevy_badf::keys::{BadfValue, KeyObject, KeyedBadf};
use bevy_badf::material::BadfMaterial;
use bevy_badf::model::*;
use core::f64::consts::PI;

const TOL: f64 = 2.0 / 255.0;
const W: u32 = 320;
const H: u32 = 160;
const FOV: f64 = 0.9;

/// A fill layer (ρ = 1 everywhere: its colour alone) under a Lambert layer lit from the
/// camera's side.
fn two_layers() -> Badf {
    Badf::new(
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
            Layer::new(
                DVec3::new(0.3, 0.4, 1.0),
                ShadingType::Diffuse,
                Profile::LAMBERT,
                Rgba::new(1.0, 1.0, 0.8, 0.7),
                Blend::Alpha,
            )
            .unwrap(),
        ],
    )
    .unwrap()
}

/// An axis of `source` with keys at `at` giving the Lambert layer `colors` and `cut_offs` (and
/// half of each as its fall-off); the key directions key the fill layer, so each part of the
/// tensor product shows.
fn axis(source: AxisSource, at: &[f64], colors: &[Rgba], cut_offs: &[f64]) -> KeyAxis {
    KeyAxis {
        source,
        keys: at
            .iter()
            .enumerate()
            .map(|(m, &at)| AxisKey {
                at,
                layers: vec![
                    LayerKey::default(),
                    LayerKey {
                        color: Some(colors[m]),
                        fall_off: Some(cut_offs[m] * 0.5),
                        cut_off: Some(cut_offs[m]),
                        ..Default::default()
                    },
                ],
            })
            .collect(),
    }
}

/// Two key directions: +Z, and +X with a green fill and a wider offset.
fn directions() -> Vec<Key> {
    vec![
        Key {
            direction: DVec3::Z,
            layers: vec![],
        },
        Key {
            direction: DVec3::X,
            layers: vec![LayerKey {
                color: Some(Rgba::rgb(0.1, 0.8, 0.3)),
                offset: Some(0.4),
                ..Default::default()
            }],
        },
    ]
}

/// One ball of a scene: its centre, radius, material, reference and what it reads on its axis.
struct Ball {
    centre: DVec3,
    radius: f64,
    keyed: KeyedBadf,
    /// The axis input at a point at distance d from the eye (Depth: d; else a constant).
    input: Box<dyn Fn(f64) -> Option<f64>>,
}

/// A perspective camera at `eye` turned by `rotation` into a `W`×`H` image, and the balls'
/// entities (with their materials).
fn spawn_scene(
    app: &mut Headless,
    eye: DVec3,
    rotation: DQuat,
    balls: &[Ball],
) -> (Handle<Image>, Vec<Entity>) {
    let world = app.world_mut();
    let target = world
        .resource_mut::<Assets<Image>>()
        .add(target_image(W, H));
    let mesh = world
        .resource_mut::<Assets<Mesh>>()
        .add(bevy_badf::meshes::sphere(96, 64));
    let mut entities = Vec::new();
    for ball in balls {
        let material = BadfMaterial::new(ball.keyed.badf.clone())
            .unwrap()
            .with_keys(ball.keyed.keys.clone())
            .unwrap();
        let material = world.resource_mut::<Assets<BadfMaterial>>().add(material);
        entities.push(
            world
                .spawn((
                    Mesh3d(mesh.clone()),
                    MeshMaterial3d(material),
                    Transform::from_translation(ball.centre.as_vec3())
                        .with_scale(Vec3::splat(ball.radius as f32)),
                ))
                .id(),
        );
    }
    world.spawn((
        Camera3d::default(),
        Camera {
            clear_color: ClearColorConfig::Custom(Color::BLACK),
            ..default()
        },
        RenderTarget::Image(target.clone().into()),
        Projection::from(PerspectiveProjection {
            fov: FOV as f32,
            far: 1000.0,
            ..default()
        }),
        Transform::from_translation(eye.as_vec3()).with_rotation(rotation.as_quat()),
        Tonemapping::None,
        DebandDither::Disabled,
        Msaa::Off,
    ));
    (target, entities)
}

/// Compares `image` with the balls' references, pixel by pixel (the ray through each pixel
/// centre; silhouettes, n·v < 0.3, left out): pixels compared per ball, the max error, and
/// per ball how many of its pixels the axis moves (the reference more than 10/255 from the
/// axis' first key there: what a shader that ignored the axis would draw).
fn compare(
    image: &Image,
    eye: DVec3,
    rotation: DQuat,
    balls: &[Ball],
) -> (Vec<usize>, f64, Vec<usize>) {
    let data = image.data.as_deref().unwrap();
    let ctx = EvalContext {
        world_from_view: rotation,
        ..Default::default()
    };
    let (tan, aspect) = ((FOV / 2.0).tan(), f64::from(W) / f64::from(H));
    let mut compared = vec![0usize; balls.len()];
    let mut moved = vec![0usize; balls.len()];
    let mut max_err = 0f64;
    for py in 0..H {
        for px in 0..W {
            let x = ((f64::from(px) + 0.5) / f64::from(W) * 2.0 - 1.0) * tan * aspect;
            let y = (1.0 - (f64::from(py) + 0.5) / f64::from(H) * 2.0) * tan;
            let dir = (rotation * DVec3::new(x, y, -1.0)).normalize();
            let hit = balls
                .iter()
                .enumerate()
                .filter_map(|(i, b)| {
                    let oc = eye - b.centre;
                    let q = oc.dot(dir);
                    let disc = q * q - (oc.length_squared() - b.radius * b.radius);
                    (disc > 0.0).then(|| (i, -q - disc.sqrt()))
                })
                .min_by(|a, b| a.1.total_cmp(&b.1));
            let Some((i, t)) = hit else { continue };
            let ball = &balls[i];
            let p = eye + dir * t;
            let n = (p - ball.centre) / ball.radius;
            let v = (eye - p).normalize();
            if n.dot(v) < 0.3 {
                continue;
            }
            let object = KeyObject {
                axis: (ball.input)((p - eye).length()),
                ..KeyObject::default()
            };
            let want = ball.keyed.eval(n, v, &ctx, object);
            let o = ((py * W + px) * 4) as usize;
            for ch in 0..3 {
                let got = f64::from(data[o + ch]) / 255.0;
                max_err = max_err.max((got - want[ch]).abs());
            }
            let first = ball.keyed.eval(n, v, &ctx, KeyObject::default());
            if (0..3).any(|ch| (first[ch] - want[ch]).abs() > 10.0 / 255.0) {
                moved[i] += 1;
            }
            compared[i] += 1;
        }
    }
    (compared, max_err, moved)
}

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
    let (compared, max_err, moved) = compare(&image, eye, rotation, &balls);
    println!(
        "depth keys: {compared:?} pixels, max error {:.3}/255, moved by the axis {moved:?}",
        max_err * 255.0
    );
    assert!(compared.iter().all(|&c| c >= 300), "{compared:?}");
    assert!(max_err <= TOL, "max error {:.3}/255", max_err * 255.0);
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
    let (compared, max_err, moved) = compare(&image, eye, rotation, &balls);
    println!(
        "depth × per-draw keys: {compared:?} pixels, max error {:.3}/255, moved {moved:?}",
        max_err * 255.0
    );
    assert!(compared.iter().all(|&c| c >= 300), "{compared:?}");
    assert!(max_err <= TOL, "max error {:.3}/255", max_err * 255.0);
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
        let (compared, max_err, moved) = compare(&image, eye, rotation, &balls);
        println!(
            "time keys at {t} s: {compared:?} pixels, max error {:.3}/255, moved {moved:?}",
            max_err * 255.0
        );
        assert!(moved.iter().all(|&m| m > 1000), "{moved:?}");
        assert!(compared.iter().all(|&c| c >= 3000), "{compared:?}");
        assert!(
            max_err <= TOL,
            "at {t} s: max error {:.3}/255",
            max_err * 255.0
        );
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
    let (compared, max_err, moved) = compare(&image, eye, rotation, &balls);
    println!(
        "value keys: {compared:?} pixels, max error {:.3}/255, moved {moved:?}",
        max_err * 255.0
    );
    // Balls 1 and 2 lie past the first key; ball 0 below it and ball 3 without a value take it.
    assert!(moved[1] > 1000 && moved[2] > 1000, "{moved:?}");
    assert_eq!((moved[0], moved[3]), (0, 0));
    assert!(compared.iter().all(|&c| c >= 1500), "{compared:?}");
    assert!(max_err <= TOL, "max error {:.3}/255", max_err * 255.0);
    // Ball 1 (value 3) changes to 8: only its look moves.
    app.world_mut()
        .entity_mut(entities[1])
        .insert(BadfValue(8.0));
    balls[1].input = Box::new(|_| Some(8.0));
    let next = app.capture_next(&target).unwrap();
    let (compared, max_err, _) = compare(&next, eye, rotation, &balls);
    assert!(compared.iter().all(|&c| c >= 1500), "{compared:?}");
    assert!(
        max_err <= TOL,
        "after the change: max error {:.3}/255",
        max_err * 255.0
    );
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
