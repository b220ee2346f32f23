//! Layers lit by the scene's lights, on the GPU against the f64 reference (`Badf::eval_lit`):
//! the sun with its colour and illuminance (tint and intensity on and off), following it from
//! one frame to the next; point and spot lights with Bevy's falloff and cone, per-light layers
//! and a channel; received shadows with analytic occluders; no acne at grazing light.

mod common;

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_badf::headless::{
    Headless, SheetLights, SwatchScene, SwatchSheet, Tolerance, compare_lit,
};
use bevy_badf::lights::{BadfLightChannel, BadfSun};
use bevy_badf::material::BadfMaterial;
use bevy_badf::model::*;

const TOL: f64 = 2.0 / 255.0;

/// How many captures a test app made.
#[derive(Resource, Default)]
struct Captures(u32);

fn app() -> Headless {
    let mut app = Headless::quiet();
    app.world_mut().init_resource::<Captures>();
    app
}

fn linear(c: Color) -> [f64; 3] {
    let l = c.to_linear();
    [l.red, l.green, l.blue].map(f64::from)
}

/// A diffuse layer of `profile` lit by `source` with the given response.
fn lit_layer(source: LightSource, profile: Profile, tint: bool, intensity: bool) -> Layer {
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
    };
    layer
}

fn one_layer(layer: Layer) -> Badf {
    Badf::new(Rgba::rgb(0.08, 0.07, 0.1), vec![layer]).unwrap()
}

/// The unit sphere's normal (x, y, z ≥ 0) under pixel (px, py) of its swatch; z = 0 outside
/// the disc.
fn swatch_normal(sheet: &SwatchSheet, px: u32, py: u32) -> DVec3 {
    let cell = f64::from(sheet.cell);
    let x = ((px % sheet.cell) as f64 + 0.5) / cell * 2.0 - 1.0;
    let y = 1.0 - ((py % sheet.cell) as f64 + 0.5) / cell * 2.0;
    DVec3::new(x, y, (1.0 - x * x - y * y).max(0.0).sqrt())
}

/// The centre (z = 0) of the swatch in a row of `centres` nearest the world point `p`.
fn nearest_centre(centres: &[Vec2], p: DVec3) -> DVec3 {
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
fn check(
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

fn sun_light(rotation: Quat, color: Color, illuminance: f32) -> ModelLight {
    ModelLight {
        kind: LightKind::Directional {
            direction_to_light: (rotation * Vec3::Z).as_dvec3(),
        },
        color: linear(color),
        intensity: f64::from(illuminance),
    }
}

/// The sun drives the bound layers: its direction, colour (tint) and illuminance (intensity),
/// each on and off; a day-to-dusk change shows on the next frame without touching a material.
#[test]
fn the_sun_lights_bound_layers_with_its_colour_and_illuminance() {
    let badfs: Vec<Badf> = [(true, true), (false, true), (true, false), (false, false)]
        .into_iter()
        .map(|(tint, intensity)| {
            one_layer(lit_layer(
                LightSource::Sun,
                Profile::HALF_LAMBERT,
                tint,
                intensity,
            ))
        })
        .collect();
    let sheet = SwatchSheet::for_count(badfs.len(), 64);
    let mut app = app();
    let scene = sheet.spawn(
        app.world_mut(),
        badfs
            .iter()
            .map(|b| BadfMaterial::new(b.clone()).unwrap())
            .collect(),
    );
    let noon = (
        Quat::from_euler(EulerRot::YXZ, -0.5, 0.6, 0.0),
        Color::srgb(1.0, 0.95, 0.9),
        6_000.0,
    );
    let dusk = (
        Quat::from_euler(EulerRot::YXZ, 0.9, 0.2, 0.0),
        Color::srgb(1.0, 0.5, 0.25),
        2_500.0,
    );
    let sun = app
        .world_mut()
        .spawn((
            DirectionalLight {
                color: noon.1,
                illuminance: noon.2,
                ..default()
            },
            Transform::from_rotation(noon.0),
        ))
        .id();
    let per = sheet.interior_pixels(0.95);
    let handles = scene.materials.clone();
    for (i, (rotation, color, lux)) in [noon, dusk].into_iter().enumerate() {
        if i == 1 {
            let mut e = app.world_mut().entity_mut(sun);
            e.insert(Transform::from_rotation(rotation));
            let mut light = e.get_mut::<DirectionalLight>().unwrap();
            light.color = color;
            light.illuminance = lux;
        }
        let lights = SheetLights {
            sun: Some(sun_light(rotation, color, lux)),
            ..default()
        };
        let max = check(
            &mut app,
            &scene,
            &sheet,
            &badfs,
            &lights,
            |_, _| true,
            4 * per,
        );
        println!(
            "sun {i}: max error {max:.3}/255 over {} swatches",
            badfs.len()
        );
    }
    // No material was written by the sun's change.
    let world = app.world_mut();
    let materials = world.resource::<Assets<BadfMaterial>>();
    for (h, b) in handles.iter().zip(&badfs) {
        assert_eq!(&materials.get(h).unwrap().badf, b);
    }
}

/// A sun marked `BadfSun` wins over a brighter one; without any directional light the bound
/// layer is unlit (a defined look, no panic).
#[test]
fn the_marked_sun_wins_and_no_sun_is_unlit() {
    let badf = one_layer(lit_layer(
        LightSource::Sun,
        Profile::HALF_LAMBERT,
        true,
        true,
    ));
    let sheet = SwatchSheet::single(64);
    let mut app = app();
    let scene = sheet.spawn(
        app.world_mut(),
        vec![BadfMaterial::new(badf.clone()).unwrap()],
    );
    let marked = (
        Quat::from_rotation_y(0.7),
        Color::srgb(0.4, 0.6, 1.0),
        8_000.0,
    );
    let world = app.world_mut();
    let bright = world
        .spawn((
            DirectionalLight {
                illuminance: 50_000.0,
                ..default()
            },
            Transform::from_rotation(Quat::from_rotation_x(-0.8)),
        ))
        .id();
    let chosen = world
        .spawn((
            DirectionalLight {
                color: marked.1,
                illuminance: marked.2,
                ..default()
            },
            Transform::from_rotation(marked.0),
            BadfSun,
        ))
        .id();
    let per = sheet.interior_pixels(0.95);
    let lights = SheetLights {
        sun: Some(sun_light(marked.0, marked.1, marked.2)),
        ..default()
    };
    check(
        &mut app,
        &scene,
        &sheet,
        std::slice::from_ref(&badf),
        &lights,
        |_, _| true,
        per,
    );
    app.world_mut().despawn(chosen);
    app.world_mut().despawn(bright);
    check(
        &mut app,
        &scene,
        &sheet,
        &[badf],
        &SheetLights::default(),
        |_, _| true,
        per,
    );
}

/// Two coloured point lights and a spot light, with Bevy's distance falloff, range and cone:
/// per-light layers (point, spot, all) add each light's contribution; a layer bound to a
/// channel follows its point light only.
#[test]
fn point_and_spot_lights_with_falloff_cone_and_channels() {
    let add = |source| lit_layer(source, Profile::HALF_LAMBERT, true, true);
    let badfs = vec![
        one_layer(add(LightSource::PointLights)),
        one_layer(add(LightSource::SpotLights)),
        one_layer(add(LightSource::AllLights)),
        one_layer(add(LightSource::Channel(1))),
        one_layer(lit_layer(
            LightSource::AllLights,
            Profile::LAMBERT,
            false,
            false,
        )),
        one_layer(lit_layer(
            LightSource::PointLights,
            Profile::new(0.0, 0.4, 1.2).unwrap(),
            true,
            false,
        )),
    ];
    let sheet = SwatchSheet::for_count(badfs.len(), 48);
    let mut app = app();
    let scene = sheet.spawn(
        app.world_mut(),
        badfs
            .iter()
            .map(|b| BadfMaterial::new(b.clone()).unwrap())
            .collect(),
    );
    let (w, h) = (sheet.cols as f32, sheet.rows as f32);
    let warm = (
        Vec3::new(-w * 0.6, h * 0.5, 2.5),
        Color::srgb(1.0, 0.6, 0.3),
        600_000.0,
        9.0,
    );
    let cool = (
        Vec3::new(w * 0.7, -h * 0.3, 2.0),
        Color::srgb(0.3, 0.6, 1.0),
        900_000.0,
        7.0,
    );
    let spot_at = Vec3::new(0.3, 0.8, 4.0);
    let spot_dir = (Vec3::new(0.0, -0.1, 0.0) - spot_at).normalize();
    let world = app.world_mut();
    for (i, (pos, color, lm, range)) in [warm, cool].into_iter().enumerate() {
        let mut e = world.spawn((
            PointLight {
                color,
                intensity: lm,
                range,
                ..default()
            },
            Transform::from_translation(pos),
        ));
        if i == 0 {
            e.insert(BadfLightChannel(1));
        }
    }
    world.spawn((
        SpotLight {
            color: Color::srgb(0.9, 1.0, 0.7),
            intensity: 2_000_000.0,
            range: 12.0,
            inner_angle: 0.25,
            outer_angle: 0.55,
            ..default()
        },
        Transform::from_translation(spot_at).looking_to(spot_dir, Vec3::Y),
    ));
    let point = |(pos, color, lm, range): (Vec3, Color, f32, f32)| ModelLight {
        kind: LightKind::Point {
            position: pos.as_dvec3(),
            range: f64::from(range),
        },
        color: linear(color),
        intensity: f64::from(lm),
    };
    let mut channels = [None; MAX_CHANNELS];
    channels[1] = Some(point(warm));
    let lights = SheetLights {
        channels,
        points: vec![point(warm), point(cool)],
        spots: vec![ModelLight {
            kind: LightKind::Spot {
                position: spot_at.as_dvec3(),
                direction: spot_dir.as_dvec3(),
                range: 12.0,
                inner_angle: 0.25,
                outer_angle: 0.55,
            },
            color: linear(Color::srgb(0.9, 1.0, 0.7)),
            intensity: 2_000_000.0,
        }],
        ..default()
    };
    let per = sheet.interior_pixels(0.95);
    let max = check(
        &mut app,
        &scene,
        &sheet,
        &badfs,
        &lights,
        |_, _| true,
        badfs.len() * per,
    );
    println!("point and spot lights: max error {max:.3}/255");
}

/// A plate above the left half of a swatch shadows it from a sun straight above: lit pixels
/// match the reference with V = 1, shadowed ones with V = 0 (a hard cartoon step stays a step);
/// a margin at the shadow's edge and the terminator is left out by geometry.
#[test]
fn a_plate_shadows_half_a_swatch() {
    let cartoon = Layer {
        profile: Profile::cartoon(1.0).unwrap(),
        ..lit_layer(LightSource::Sun, Profile::HALF_LAMBERT, false, false)
    };
    let badfs = vec![
        one_layer(lit_layer(
            LightSource::Sun,
            Profile::HALF_LAMBERT,
            false,
            false,
        )),
        one_layer(cartoon),
    ];
    let sheet = SwatchSheet::for_count(2, 96);
    let mut app = app();
    let scene = sheet.spawn(
        app.world_mut(),
        badfs
            .iter()
            .map(|b| BadfMaterial::new(b.clone()).unwrap())
            .collect(),
    );
    // The sun straight above (+Y); a plate above the sheet covers x < 0 of every swatch,
    // outside the camera's view (the swatches span y ∈ [−1, 1]).
    let up = Quat::from_rotation_arc(Vec3::Z, Vec3::Y);
    let world = app.world_mut();
    world.spawn((
        DirectionalLight {
            shadow_maps_enabled: true,
            ..default()
        },
        Transform::from_rotation(up),
    ));
    let plate = world
        .resource_mut::<Assets<Mesh>>()
        .add(Cuboid::new(1.0, 0.1, 6.0));
    let plate_material = world
        .resource_mut::<Assets<StandardMaterial>>()
        .add(StandardMaterial::default());
    for i in 0..2 {
        let c = sheet.center(i);
        world.spawn((
            Mesh3d(plate.clone()),
            MeshMaterial3d(plate_material.clone()),
            Transform::from_xyz(c.x - 0.5, 3.0, 0.0),
        ));
    }
    let centres: Vec<Vec2> = (0..2).map(|i| sheet.center(i)).collect();
    let lights = SheetLights {
        sun: Some(ModelLight {
            kind: LightKind::Directional {
                direction_to_light: DVec3::Y,
            },
            color: [1.0; 3],
            intensity: 10_000.0,
        }),
        visibility: Some(Box::new(move |_, p: DVec3| {
            // Lit unless under the plate (x < centre.x of the swatch) or facing away.
            let c = nearest_centre(&centres, p);
            let on_sphere = p - c;
            let under = p.x < c.x;
            if on_sphere.y < 0.0 || under { 0.0 } else { 1.0 }
        })),
        ..default()
    };
    // Compare the half that faces the sun (n·l = n.y > 0.12; the other half is in the
    // sphere's own shadow, which the shadow map's normal bias softens at the terminator),
    // the plate's shadow (x < −0.06) and the lit side (x > 0.06) separately, so each is
    // known to hold pixels; 6 % of the swatch around the shadow's edge (x = centre), where the
    // filter blurs, is left out.
    let region = move |shadowed: bool| {
        move |px: u32, py: u32| {
            let n = swatch_normal(&sheet, px, py);
            n.y > 0.12 && if shadowed { n.x < -0.06 } else { n.x > 0.06 }
        }
    };
    let min = 2 * sheet.interior_pixels(0.95) * 15 / 100;
    let shadowed = check(&mut app, &scene, &sheet, &badfs, &lights, region(true), min);
    let lit = check(
        &mut app,
        &scene,
        &sheet,
        &badfs,
        &lights,
        region(false),
        min,
    );
    let max = shadowed.max(lit);
    println!("shadowed plate: max error {max:.3}/255");
}

/// No shadow acne with Bevy's default bias: a sphere lit by a shadow-casting sun at grazing
/// angles, for three sun directions (the sun moved between frames), matches the reference
/// with V = 1 wherever n·l > 0.05 (3° above the terminator) — a cartoon step just below the
/// terminator and a half-Lambert fill, where any false shadow would show — and with V = 0
/// on the far side (n·l < −0.3), where the sphere shadows itself, so the shadows are read.
#[test]
fn no_shadow_acne_at_grazing_angles() {
    let badfs = vec![
        one_layer(lit_layer(
            LightSource::Sun,
            Profile::HALF_LAMBERT,
            false,
            false,
        )),
        one_layer(Layer {
            profile: Profile::cartoon(1.5).unwrap(),
            ..lit_layer(LightSource::Sun, Profile::HALF_LAMBERT, false, false)
        }),
    ];
    // Two swatches side by side; the suns have no x component beyond what keeps one sphere's
    // shadow off the other.
    let sheet = SwatchSheet::for_count(2, 128);
    let mut app = app();
    let scene = sheet.spawn(
        app.world_mut(),
        badfs
            .iter()
            .map(|b| BadfMaterial::new(b.clone()).unwrap())
            .collect(),
    );
    let sun = app
        .world_mut()
        .spawn((
            DirectionalLight {
                shadow_maps_enabled: true,
                ..default()
            },
            Transform::default(),
        ))
        .id();
    let centres: Vec<Vec2> = (0..2).map(|i| sheet.center(i)).collect();
    let mut worst: f64 = 0.0;
    for l in [
        DVec3::new(0.0, 1.0, 0.0),
        DVec3::new(0.0, 1.0, -0.6),
        DVec3::new(0.25, 1.0, 0.45),
    ] {
        let l = l.normalize();
        app.world_mut()
            .entity_mut(sun)
            .insert(Transform::from_rotation(Quat::from_rotation_arc(
                Vec3::Z,
                l.as_vec3(),
            )));
        let centres = centres.clone();
        let lights = SheetLights {
            sun: Some(ModelLight {
                kind: LightKind::Directional {
                    direction_to_light: l,
                },
                color: [1.0; 3],
                intensity: 10_000.0,
            }),
            visibility: Some(Box::new(move |_, p: DVec3| {
                let n = (p - nearest_centre(&centres, p)).normalize();
                if n.dot(l) > 0.0 { 1.0 } else { 0.0 }
            })),
            ..default()
        };
        // n·l of a pixel, from its place on its swatch's sphere.
        let n_dot_l = move |px: u32, py: u32| swatch_normal(&sheet, px, py).dot(l);
        // At least 90 % of the interior pixels the region holds by geometry are compared.
        let count = |keep: &dyn Fn(f64) -> bool| {
            let (w, h) = sheet.size();
            let inside = |px: u32, py: u32| {
                let n = swatch_normal(&sheet, px, py);
                n.x * n.x + n.y * n.y < 0.95 * 0.95
            };
            (0..h)
                .flat_map(|y| (0..w).map(move |x| (x, y)))
                .filter(|&(x, y)| inside(x, y) && keep(n_dot_l(x, y)))
                .count()
                * 9
                / 10
        };
        let min = count(&|d| d > 0.05);
        let lit = check(
            &mut app,
            &scene,
            &sheet,
            &badfs,
            &lights,
            move |x, y| n_dot_l(x, y) > 0.05,
            min,
        );
        let min = count(&|d| d < -0.3);
        assert!(min > 500, "the far side holds pixels");
        let far = check(
            &mut app,
            &scene,
            &sheet,
            &badfs,
            &lights,
            move |x, y| n_dot_l(x, y) < -0.3,
            min,
        );
        println!("grazing sun {l:?}: lit side {lit:.3}/255, far side {far:.3}/255");
        worst = worst.max(lit).max(far);
    }
    println!("grazing suns: max error {worst:.3}/255");
}

/// Point and spot light shadows (cube map, spot map): a light straight above the edge of a
/// plate shadows the half of the swatch under the plate (the rays through the edge form the
/// plane x = centre), for a per-light layer receiving shadows: lit pixels match the reference
/// with V = 1, shadowed ones with V = 0, the edge's and the terminator's margins left out by
/// geometry.
#[test]
fn point_and_spot_shadows_split_a_swatch() {
    let cartoon = Layer {
        profile: Profile::cartoon(1.3).unwrap(),
        ..lit_layer(LightSource::AllLights, Profile::HALF_LAMBERT, false, false)
    };
    let badf = one_layer(cartoon);
    let sheet = SwatchSheet::for_count(1, 96);
    let mut app = app();
    let scene = sheet.spawn(
        app.world_mut(),
        vec![BadfMaterial::new(badf.clone()).unwrap()],
    );
    let c = sheet.center(0);
    let world = app.world_mut();
    let plate = world
        .resource_mut::<Assets<Mesh>>()
        .add(Cuboid::new(2.0, 0.1, 6.0));
    let plate_material = world
        .resource_mut::<Assets<StandardMaterial>>()
        .add(StandardMaterial::default());
    world.spawn((
        Mesh3d(plate),
        MeshMaterial3d(plate_material),
        Transform::from_xyz(c.x - 1.0, 3.0, 0.0),
    ));
    let light_at = DVec3::new(f64::from(c.x), 8.0, 0.0);
    let centre = DVec3::new(f64::from(c.x), f64::from(c.y), 0.0);
    // V: 0 under the plate (x < centre) or facing away from the light, else 1.
    let visibility = move |_, p: DVec3| {
        let n = (p - centre).normalize();
        let faces = n.dot((light_at - p).normalize()) > 0.0;
        if p.x < centre.x || !faces { 0.0 } else { 1.0 }
    };
    // Facing the light by more than 7° (n·l > 0.12), and 6 % of the swatch from the edge.
    let region = move |shadowed: bool| {
        move |px: u32, py: u32| {
            let n = swatch_normal(&sheet, px, py);
            let n_dot_l = n.dot((light_at - (centre + n)).normalize());
            n_dot_l > 0.12 && if shadowed { n.x < -0.06 } else { n.x > 0.06 }
        }
    };
    let min = sheet.interior_pixels(0.95) * 15 / 100;
    let point = app
        .world_mut()
        .spawn((
            PointLight {
                shadow_maps_enabled: true,
                range: 30.0,
                ..default()
            },
            Transform::from_translation(light_at.as_vec3()),
        ))
        .id();
    let mut worst: f64 = 0.0;
    let lights = |kind| SheetLights {
        points: match kind {
            k @ LightKind::Point { .. } => vec![ModelLight {
                kind: k,
                color: [1.0; 3],
                intensity: 1_000_000.0,
            }],
            _ => vec![],
        },
        spots: match kind {
            k @ LightKind::Spot { .. } => vec![ModelLight {
                kind: k,
                color: [1.0; 3],
                intensity: 1_000_000.0,
            }],
            _ => vec![],
        },
        visibility: Some(Box::new(visibility)),
        ..default()
    };
    let as_point = lights(LightKind::Point {
        position: light_at,
        range: 30.0,
    });
    let mut compare = |app: &mut Headless, lights: &SheetLights| {
        for shadowed in [true, false] {
            let badfs = std::slice::from_ref(&badf);
            let e = check(app, &scene, &sheet, badfs, lights, region(shadowed), min);
            worst = worst.max(e);
        }
    };
    compare(&mut app, &as_point);
    app.world_mut().despawn(point);
    app.world_mut().spawn((
        SpotLight {
            shadow_maps_enabled: true,
            range: 30.0,
            outer_angle: 0.6,
            inner_angle: 0.5,
            ..default()
        },
        Transform::from_translation(light_at.as_vec3()).looking_to(Vec3::NEG_Y, Vec3::Z),
    ));
    let as_spot = lights(LightKind::Spot {
        position: light_at,
        direction: DVec3::NEG_Y,
        range: 30.0,
        inner_angle: 0.5,
        outer_angle: 0.6,
    });
    compare(&mut app, &as_spot);
    println!("point and spot shadows: max error {worst:.3}/255");
}

/// Bad lights give a defined look and no panic: a channel light of zero intensity, one of
/// zero range, a NaN-placed one, and a per-light layer among such lights, match the reference
/// (the layers unlit: ρ = 0, so a `Multiply` layer darkens by its α and an `Alpha` layer
/// vanishes); a marked sun of zero illuminance leaves its layer unlit too.
#[test]
fn zero_intensity_zero_range_and_nan_lights_are_unlit() {
    let mul = |source| {
        one_layer(Layer {
            blend: Blend::Multiply,
            color: Rgba::new(0.2, 0.3, 0.4, 0.7),
            ..lit_layer(source, Profile::HALF_LAMBERT, true, true)
        })
    };
    let badfs = vec![
        mul(LightSource::Channel(0)),
        mul(LightSource::Channel(1)),
        mul(LightSource::Channel(2)),
        mul(LightSource::AllLights),
        one_layer(lit_layer(
            LightSource::Sun,
            Profile::HALF_LAMBERT,
            true,
            true,
        )),
    ];
    // Multiply over a white background, so an unlit layer shows as (1 − α) of its colour.
    let badfs: Vec<Badf> = badfs
        .into_iter()
        .map(|mut b| {
            b.background = Rgba::WHITE;
            b
        })
        .collect();
    let sheet = SwatchSheet::for_count(badfs.len(), 48);
    let mut app = app();
    let scene = sheet.spawn(
        app.world_mut(),
        badfs
            .iter()
            .map(|b| BadfMaterial::new(b.clone()).unwrap())
            .collect(),
    );
    let c = sheet.center(0).extend(3.0);
    let world = app.world_mut();
    world.spawn((
        PointLight {
            intensity: 0.0,
            ..default()
        },
        Transform::from_translation(c),
        BadfLightChannel(0),
    ));
    world.spawn((
        PointLight {
            range: 0.0,
            ..default()
        },
        Transform::from_translation(c + Vec3::X),
        BadfLightChannel(1),
    ));
    world.spawn((
        PointLight::default(),
        Transform::from_translation(Vec3::splat(f32::NAN)),
        BadfLightChannel(2),
    ));
    world.spawn((
        DirectionalLight {
            illuminance: 0.0,
            ..default()
        },
        BadfSun,
    ));
    // The reference: the zero-intensity light is there but gives E = 0; the zero-range one
    // reaches no point; the NaN one is absent (one warning); the sun gives E = 0.
    let zero = ModelLight {
        kind: LightKind::Point {
            position: c.as_dvec3(),
            range: 20.0,
        },
        color: [1.0; 3],
        intensity: 0.0,
    };
    let mut channels = [None; MAX_CHANNELS];
    channels[0] = Some(zero);
    channels[1] = Some(ModelLight {
        kind: LightKind::Point {
            position: (c + Vec3::X).as_dvec3(),
            range: 0.0,
        },
        ..zero
    });
    let lights = SheetLights {
        sun: Some(ModelLight {
            kind: LightKind::Directional {
                direction_to_light: DVec3::Z,
            },
            ..zero
        }),
        channels,
        points: vec![zero],
        ..default()
    };
    let max = check(
        &mut app,
        &scene,
        &sheet,
        &badfs,
        &lights,
        |_, _| true,
        badfs.len() * sheet.interior_pixels(0.95),
    );
    println!("bad lights: max error {max:.3}/255");
}
