//! Layers lit by the scene's lights, on the GPU against the f64 reference (`Badf::eval_lit`):
//! the sun with its colour and illuminance (tint and intensity on and off), following it from
//! one frame to the next; point and spot lights with Bevy's falloff and cone, per-light layers
//! and a channel; bad lights. Received shadows: `gpu_shadows.rs`.

use crate::common;

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_badf::headless::{SheetLights, SwatchSheet};
use bevy_badf::lights::{BadfLightChannel, BadfSun};
use bevy_badf::material::BadfMaterial;
use bevy_badf::model::*;
use common::lights::{app, check_all, linear, lit_layer, one_layer, sun_light};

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
    let scene = sheet.spawn_badfs(app.world_mut(), &badfs).unwrap();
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
        let max = check_all(&mut app, &scene, &sheet, &badfs, &lights);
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
    let lights = SheetLights {
        sun: Some(sun_light(marked.0, marked.1, marked.2)),
        ..default()
    };
    check_all(
        &mut app,
        &scene,
        &sheet,
        std::slice::from_ref(&badf),
        &lights,
    );
    app.world_mut().despawn(chosen);
    app.world_mut().despawn(bright);
    check_all(
        &mut app,
        &scene,
        &sheet,
        std::slice::from_ref(&badf),
        &SheetLights::default(),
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
    let scene = sheet.spawn_badfs(app.world_mut(), &badfs).unwrap();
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
    let max = check_all(&mut app, &scene, &sheet, &badfs, &lights);
    println!("point and spot lights: max error {max:.3}/255");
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
    let scene = sheet.spawn_badfs(app.world_mut(), &badfs).unwrap();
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
    let max = check_all(&mut app, &scene, &sheet, &badfs, &lights);
    println!("bad lights: max error {max:.3}/255");
}

/// A spot light holds a point inside its range and its outer cone, whatever Bevy's clusters
/// (which hold a spot light only where its cone reaches): narrow cones and a wide one, with
/// per-light `Alpha` and `Multiply` layers and a channel-bound layer, all without intensity
/// (k = 1 wherever the light holds the point), seen through three cluster layouts of the same
/// orthographic picture — each pixel equal to the reference.
#[test]
fn spot_lights_hold_their_range_and_cone_whatever_the_clusters() {
    // ρ = 1 for every normal facing the light: the layer shows exactly where k = 1.
    let wide = Profile::new(0.0, 2.9, 3.1).unwrap();
    let flat = |source, blend| {
        let mut layer = lit_layer(source, wide, false, false);
        layer.blend = blend;
        layer.color = Rgba::rgb(0.1, 0.3, 0.9);
        layer
    };
    let badfs = vec![
        one_layer(flat(LightSource::SpotLights, Blend::Alpha)),
        Badf::new(
            Rgba::rgb(0.8, 0.75, 0.7),
            vec![flat(LightSource::SpotLights, Blend::Multiply)],
        )
        .unwrap(),
        one_layer(flat(LightSource::Channel(0), Blend::Alpha)),
        one_layer(flat(LightSource::SpotLights, Blend::Alpha)),
    ];
    let sheet = SwatchSheet::for_count(badfs.len(), 48);
    let mut app = app();
    let scene = sheet.spawn_badfs(app.world_mut(), &badfs).unwrap();
    // Swatches 0–2: a narrow spot each, straight down onto a point off the sphere's centre
    // (the cone's edge crosses the sphere); swatch 3: a wide one, whose cone also reaches its
    // neighbours. Swatch 2's spot is channel 0's light.
    let mut spots = Vec::new();
    let mut channels = [None; MAX_CHANNELS];
    for i in 0..badfs.len() as u32 {
        let c = sheet.center(i);
        let (outer, inner) = if i == 3 { (0.5, 0.3) } else { (0.1, 0.05) };
        let at = Vec3::new(c.x + 0.35, c.y + 0.2, 4.0);
        let down = Vec3::NEG_Z;
        let mut e = app.world_mut().spawn((
            SpotLight {
                color: Color::srgb(1.0, 0.9, 0.8),
                intensity: 1_000_000.0,
                range: 12.0,
                inner_angle: inner,
                outer_angle: outer,
                ..default()
            },
            Transform::from_translation(at).looking_to(down, Vec3::Y),
        ));
        let light = ModelLight {
            kind: LightKind::Spot {
                position: at.as_dvec3(),
                direction: down.as_dvec3(),
                range: 12.0,
                inner_angle: f64::from(inner),
                outer_angle: f64::from(outer),
            },
            color: linear(Color::srgb(1.0, 0.9, 0.8)),
            intensity: 1_000_000.0,
        };
        if i == 2 {
            e.insert(BadfLightChannel(0));
            channels[0] = Some(light);
        }
        spots.push(light);
    }
    let lights = SheetLights {
        channels,
        spots,
        ..default()
    };
    // The sheet's camera (5 in front, depth −10 … 10), then 8 in front, then depth −30 … 30,
    // then 60 in front (depth 0 … 100): the same orthographic picture, four cluster layouts.
    for (i, (z, near, far)) in [
        (5.0, -10.0, 10.0),
        (8.0, -10.0, 10.0),
        (5.0, -30.0, 30.0),
        (60.0, 0.0, 100.0),
    ]
    .into_iter()
    .enumerate()
    {
        let Projection::Orthographic(mut ortho) =
            app.world().get::<Projection>(scene.camera).unwrap().clone()
        else {
            panic!("the sheet's camera is orthographic");
        };
        ortho.near = near;
        ortho.far = far;
        app.world_mut().entity_mut(scene.camera).insert((
            Transform::from_xyz(0.0, 0.0, z),
            Projection::Orthographic(ortho),
        ));
        // Bevy's clusters reach as deep as the last frame's farthest light
        // (`ClusterFarZMode::MaxClusterableObjectRange`): a camera that jumped back sees its
        // lights in the clusters one frame later. That frame is not compared.
        if i > 0 {
            app.capture_next(&scene.target).unwrap();
        }
        let max = check_all(&mut app, &scene, &sheet, &badfs, &lights);
        println!("spot lights, camera at z = {z}: max error {max:.3}/255");
    }
}

/// Two point lights at the same place, each carrying a channel, each colouring the layer bound
/// to it: the render world hands the shader each channel light's index among Bevy's clustered
/// lights, so the two are told apart (a match by position found the same light for both).
#[test]
fn channel_lights_at_the_same_place_are_told_apart() {
    let tinted = |k| lit_layer(LightSource::Channel(k), Profile::HALF_LAMBERT, true, true);
    let badfs = vec![one_layer(tinted(0)), one_layer(tinted(1))];
    let sheet = SwatchSheet::for_count(badfs.len(), 48);
    let mut app = app();
    let scene = sheet.spawn_badfs(app.world_mut(), &badfs).unwrap();
    let at = Vec3::new(0.2, 0.6, 3.0);
    let colours = [Color::srgb(1.0, 0.35, 0.1), Color::srgb(0.1, 0.5, 1.0)];
    let intensities = [800_000.0, 500_000.0];
    let mut channels = [None; MAX_CHANNELS];
    for k in 0..2 {
        app.world_mut().spawn((
            PointLight {
                color: colours[k],
                intensity: intensities[k],
                range: 20.0,
                ..default()
            },
            Transform::from_translation(at),
            BadfLightChannel(k as u8),
        ));
        channels[k] = Some(ModelLight {
            kind: LightKind::Point {
                position: at.as_dvec3(),
                range: 20.0,
            },
            color: linear(colours[k]),
            intensity: f64::from(intensities[k]),
        });
    }
    let lights = SheetLights {
        channels,
        ..default()
    };
    let max = check_all(&mut app, &scene, &sheet, &badfs, &lights);
    println!("two channel lights at one place: max error {max:.3}/255");
}

/// Three directional lights pointing the same way — the sun and two channel lights, each with
/// its own colour and illuminance, each colouring the layer bound to it: the render world hands
/// the shader each one's index in Bevy's directional lights, so the three are told apart (a
/// match by direction found the first of them for all three).
#[test]
fn directional_lights_pointing_the_same_way_are_told_apart() {
    let tinted = |source| lit_layer(source, Profile::HALF_LAMBERT, true, true);
    let badfs = vec![
        one_layer(tinted(LightSource::Sun)),
        one_layer(tinted(LightSource::Channel(0))),
        one_layer(tinted(LightSource::Channel(1))),
    ];
    let sheet = SwatchSheet::for_count(badfs.len(), 48);
    let mut app = app();
    let scene = sheet.spawn_badfs(app.world_mut(), &badfs).unwrap();
    let rotation = Quat::from_rotation_y(0.5) * Quat::from_rotation_x(-0.4);
    let colours = [
        Color::srgb(1.0, 0.35, 0.1),
        Color::srgb(0.1, 0.5, 1.0),
        Color::srgb(0.3, 1.0, 0.2),
    ];
    let lux = [9_000.0, 6_000.0, 4_000.0];
    // The channel lights first, so Bevy's array does not start with the sun.
    let mut channels = [None; MAX_CHANNELS];
    for k in [1usize, 2] {
        app.world_mut().spawn((
            DirectionalLight {
                color: colours[k],
                illuminance: lux[k],
                ..default()
            },
            Transform::from_rotation(rotation),
            BadfLightChannel(k as u8 - 1),
        ));
        channels[k - 1] = Some(sun_light(rotation, colours[k], lux[k]));
    }
    app.world_mut().spawn((
        DirectionalLight {
            color: colours[0],
            illuminance: lux[0],
            ..default()
        },
        Transform::from_rotation(rotation),
        BadfSun,
    ));
    let lights = SheetLights {
        sun: Some(sun_light(rotation, colours[0], lux[0])),
        channels,
        ..default()
    };
    let max = check_all(&mut app, &scene, &sheet, &badfs, &lights);
    println!("three directional lights pointing one way: max error {max:.3}/255");
}
