//! The scene-light GPU tests' shared pieces: layers bound to a light, the per-pixel check
//! against `Badf::eval_lit`, the swatch geometry and an occluding plate.

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_badf::headless::{
    Headless, SheetLights, SwatchScene, SwatchSheet, Tolerance, compare_lit,
};
use bevy_badf::model::*;

pub const TOL: f64 = 2.0 / 255.0;

/// How many captures a test app made.
#[derive(Resource, Default)]
pub struct Captures(u32);

/// A quiet headless app that counts its captures (see [`check`]).
pub fn app() -> Headless {
    let mut app = Headless::quiet();
    app.world_mut().init_resource::<Captures>();
    app
}

/// A Bevy colour as the reference's linear RGB.
pub fn linear(c: Color) -> [f64; 3] {
    let l = c.to_linear();
    [l.red, l.green, l.blue].map(f64::from)
}

/// A diffuse layer of `profile` lit by `source` with the given response.
pub fn lit_layer(source: LightSource, profile: Profile, tint: bool, intensity: bool) -> Layer {
    let mut layer = Layer::new(
        DVec3::Z,
        ShadingType::Diffuse,
        profile,
        Rgba::rgb(0.9, 0.85, 0.8),
        Blend::Add,
    )
    .unwrap();
    layer.scene = SceneLight {
        source,
        tint,
        intensity,
        shadows: true,
        ..SceneLight::default()
    };
    layer
}

/// A BADF of `layer` over a dark background.
pub fn one_layer(layer: Layer) -> Badf {
    Badf::new(Rgba::rgb(0.08, 0.07, 0.1), vec![layer]).unwrap()
}

/// The unit sphere's normal (x, y, z ≥ 0) under pixel (px, py) of its swatch; z = 0 outside
/// the disc.
pub fn swatch_normal(sheet: &SwatchSheet, px: u32, py: u32) -> DVec3 {
    let cell = f64::from(sheet.cell);
    let x = ((px % sheet.cell) as f64 + 0.5) / cell * 2.0 - 1.0;
    let y = 1.0 - ((py % sheet.cell) as f64 + 0.5) / cell * 2.0;
    DVec3::new(x, y, (1.0 - x * x - y * y).max(0.0).sqrt())
}

/// The centre (z = 0) of the swatch in a row of `centres` nearest the world point `p`.
pub fn nearest_centre(centres: &[Vec2], p: DVec3) -> DVec3 {
    let c = centres
        .iter()
        .min_by(|a, b| {
            (f64::from(a.x) - p.x)
                .abs()
                .total_cmp(&(f64::from(b.x) - p.x).abs())
        })
        .expect("a swatch");
    DVec3::new(f64::from(c.x), f64::from(c.y), 0.0)
}

/// Compares every interior pixel of every swatch with a reference (`badfs[i]` lit by
/// `lights`), except where `include` says no; returns the comparison after asserting it.
pub fn check(
    app: &mut Headless,
    scene: &SwatchScene,
    sheet: &SwatchSheet,
    badfs: &[Badf],
    lights: &SheetLights,
    include: impl Fn(u32, u32) -> bool,
    min_pixels: usize,
) -> f64 {
    // The first capture waits for the pipelines (and reports a shader error); later ones take
    // the very next frame.
    let image = if app.world().resource::<Captures>().0 == 0 {
        app.capture(&scene.target).unwrap()
    } else {
        app.capture_next(&scene.target).unwrap()
    };
    app.world_mut().resource_mut::<Captures>().0 += 1;
    let tolerance = Tolerance {
        max_r: 0.95,
        delta: 3e-3,
        color: TOL,
    };
    let cmp = compare_lit(&image, sheet, tolerance, &[], include, Some(lights), |i| {
        badfs
            .get(i as usize)
            .map(|b| (b.clone(), EvalContext::default()))
    })
    .unwrap();
    cmp.assert_clean(min_pixels);
    cmp.max_err
}

/// [`check`] over every interior pixel (r ≤ 0.95) of every swatch of `badfs`, and at least
/// that many compared.
pub fn check_all(
    app: &mut Headless,
    scene: &SwatchScene,
    sheet: &SwatchSheet,
    badfs: &[Badf],
    lights: &SheetLights,
) -> f64 {
    let min_pixels = badfs.len() * sheet.interior_pixels(0.95);
    check(app, scene, sheet, badfs, lights, |_, _| true, min_pixels)
}

/// The reference's directional light for a Bevy sun of `rotation`, `color`, `illuminance`.
pub fn sun_light(rotation: Quat, color: Color, illuminance: f32) -> ModelLight {
    ModelLight {
        kind: LightKind::Directional {
            direction_to_light: (rotation * Vec3::Z).as_dvec3(),
        },
        color: linear(color),
        intensity: f64::from(illuminance),
    }
}

/// A thin plate (`width` × 0.1 × 6, StandardMaterial) at height 3 whose right edge is at
/// x = `edge_x`: it shadows x < `edge_x` of a swatch below from a light straight above the
/// edge, outside the camera's view (the swatches span y ∈ [−1, 1]).
pub fn plate_left_of(world: &mut World, edge_x: f32, width: f32) -> Entity {
    let mesh = world
        .resource_mut::<Assets<Mesh>>()
        .add(Cuboid::new(width, 0.1, 6.0));
    let material = world
        .resource_mut::<Assets<StandardMaterial>>()
        .add(StandardMaterial::default());
    world
        .spawn((
            Mesh3d(mesh),
            MeshMaterial3d(material),
            Transform::from_xyz(edge_x - width / 2.0, 3.0, 0.0),
        ))
        .id()
}
