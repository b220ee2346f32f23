//! The scalar key axis tests' fixtures: a two-layer BADF, axis and direction keys on different
//! layers, balls under a perspective camera, and their comparison with the f64 reference pixel by
//! pixel (the ray through each pixel centre).

use bevy::camera::RenderTarget;
use bevy::core_pipeline::tonemapping::{DebandDither, Tonemapping};
use bevy::math::{DQuat, DVec3};
use bevy::prelude::*;
use bevy_badf::headless::{Headless, target_image};
use bevy_badf::keys::{KeyObject, KeyedBadf};
use bevy_badf::material::BadfMaterial;
use bevy_badf::model::*;
use core::f64::consts::PI;

pub const TOL: f64 = 2.0 / 255.0;
pub const W: u32 = 320;
pub const H: u32 = 160;
pub const FOV: f64 = 0.9;

/// A fill layer (ρ = 1 everywhere: its colour alone) under a Lambert layer lit from the
/// camera's side.
pub fn two_layers() -> Badf {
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
pub fn axis(source: AxisSource, at: &[f64], colors: &[Rgba], cut_offs: &[f64]) -> KeyAxis {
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
pub fn directions() -> Vec<Key> {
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
pub struct Ball {
    pub centre: DVec3,
    pub radius: f64,
    pub keyed: KeyedBadf,
    /// The axis input at a point at distance d from the eye (Depth: d; else a constant).
    pub input: Box<dyn Fn(f64) -> Option<f64>>,
}

/// A perspective camera at `eye` turned by `rotation` into a `W`×`H` image, and the balls'
/// entities (with their materials).
pub fn spawn_scene(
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
pub fn compare(image: &Image, eye: DVec3, rotation: DQuat, balls: &[Ball]) -> Matched {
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
    Matched {
        compared,
        max_err,
        moved,
    }
}

/// What [`compare`] found: pixels compared per ball, the max error, and per ball the pixels
/// the axis moves.
#[derive(Debug)]
pub struct Matched {
    pub compared: Vec<usize>,
    pub max_err: f64,
    pub moved: Vec<usize>,
}

impl Matched {
    /// Prints the comparison under `label` and asserts that every ball had at least
    /// `min_pixels` compared and the max error is within [`TOL`].
    pub fn assert_within(&self, label: &str, min_pixels: usize) {
        println!(
            "{label}: {:?} pixels, max error {:.3}/255, moved by the axis {:?}",
            self.compared,
            self.max_err * 255.0,
            self.moved
        );
        assert!(
            self.compared.iter().all(|&c| c >= min_pixels),
            "{label}: {:?}",
            self.compared
        );
        assert!(
            self.max_err <= TOL,
            "{label}: max error {:.3}/255",
            self.max_err * 255.0
        );
    }
}
