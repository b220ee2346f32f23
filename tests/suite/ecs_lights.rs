//! The scene lights' main-world systems on a bare app (no renderer): which light is the sun,
//! which lights carry channels, the table published only on change, a moving sun
//! that writes no material, and one warning per cause for bad input.

use crate::common;

use std::time::Duration;

use bevy::asset::AssetEventSystems;
use bevy::math::DVec3;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_badf::lights::{
    BadfLightChannel, BadfLightSystems, BadfLightWarnings, BadfLighting, BadfLightsPlugin, BadfSun,
    LightKindCode, SceneLightsPresent, SceneLightsUniform,
};
use bevy_badf::material::{BadfMaterial, warn_absent_lights};
use bevy_badf::model::*;
use bevy_badf::scene_table::SceneLightTexels;

/// Minimal plugins, assets and transforms, the lights plugin and the absent-light warnings;
/// each update advances real time by 0.4 s.
fn bare_app() -> App {
    let mut app = common::bare_app();
    app.init_asset::<Shader>()
        .add_plugins(BadfLightsPlugin)
        .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_millis(
            400,
        )))
        .init_resource::<BufferWrites>()
        .add_systems(
            PostUpdate,
            (
                warn_absent_lights.after(BadfLightSystems::Update),
                count_buffer_writes.after(AssetEventSystems),
            ),
        );
    app
}

/// Updates that published new scene-light texels, and material `Modified` events, over the
/// app's life.
#[derive(Resource, Default)]
struct BufferWrites {
    buffer: usize,
    materials: usize,
}

fn count_buffer_writes(
    texels: Res<SceneLightTexels>,
    mut materials: MessageReader<AssetEvent<BadfMaterial>>,
    mut seen: ResMut<BufferWrites>,
) {
    seen.buffer += usize::from(texels.is_changed());
    seen.materials += materials
        .read()
        .filter(|e| matches!(e, AssetEvent::Modified { .. }))
        .count();
}

/// The scene-lights table, decoded from its published texels (`SceneLightsUniform::texels`).
fn uniform(app: &App) -> SceneLightsUniform {
    let texels = &app.world().resource::<SceneLightTexels>().0;
    let texel = |i: usize| texels[i];
    SceneLightsUniform {
        sun: texel(0),
        channels: core::array::from_fn(|n| texel(1 + n)),
        reference_illuminance: texel(1 + MAX_CHANNELS).x,
    }
}

fn warnings(app: &App) -> Vec<String> {
    app.world().resource::<BadfLightWarnings>().0.clone()
}

fn sun(illuminance: f32, rotation: Quat) -> (DirectionalLight, Transform) {
    (
        DirectionalLight {
            illuminance,
            ..default()
        },
        Transform::from_rotation(rotation),
    )
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-5
}

#[test]
fn the_marked_sun_wins_else_the_brightest_and_the_buffer_follows_in_place() {
    let mut app = bare_app();
    let (q1, q2) = (Quat::from_rotation_x(-0.7), Quat::from_rotation_y(0.9));
    let dim = app.world_mut().spawn(sun(2_000.0, q1)).id();
    let bright = app.world_mut().spawn(sun(50_000.0, q2)).id();
    app.update();
    let u = uniform(&app);
    assert_eq!(u.sun.w, LightKindCode::Directional as u32 as f32);
    assert!(
        close(u.sun.truncate(), q2 * Vec3::Z),
        "the brightest: {u:?}"
    );
    assert!(app.world().resource::<SceneLightsPresent>().sun);
    // A marker beats brightness.
    app.world_mut().entity_mut(dim).insert(BadfSun);
    app.update();
    assert!(close(uniform(&app).sun.truncate(), q1 * Vec3::Z));
    // The marked sun turns: the table follows in the same update, published once (the render
    // world writes it into the same texture), and nothing else.
    let q3 = Quat::from_euler(EulerRot::YXZ, 0.4, -0.3, 0.0);
    let before = app.world().resource::<BufferWrites>().buffer;
    app.world_mut()
        .entity_mut(dim)
        .insert(Transform::from_rotation(q3));
    app.update();
    assert!(close(uniform(&app).sun.truncate(), q3 * Vec3::Z));
    assert_eq!(app.world().resource::<BufferWrites>().buffer, before + 1);
    // Nothing moves: nothing published.
    app.update();
    app.update();
    assert_eq!(app.world().resource::<BufferWrites>().buffer, before + 1);
    // Both go: no sun, the row says none.
    app.world_mut().despawn(dim);
    app.world_mut().despawn(bright);
    app.update();
    assert_eq!(uniform(&app).sun.w, LightKindCode::None as u32 as f32);
    assert!(!app.world().resource::<SceneLightsPresent>().sun);
    assert!(warnings(&app).is_empty(), "{:?}", warnings(&app));
}

#[test]
fn channels_carry_directional_point_and_spot_lights_once_each() {
    let mut app = bare_app();
    let p = Vec3::new(1.0, 2.0, 3.0);
    let s = Vec3::new(-4.0, 5.0, 0.5);
    let q = Quat::from_rotation_x(0.3);
    let first = app
        .world_mut()
        .spawn((
            PointLight::default(),
            Transform::from_translation(p),
            BadfLightChannel(0),
        ))
        .id();
    app.world_mut().spawn((
        SpotLight::default(),
        Transform::from_translation(s),
        BadfLightChannel(3),
    ));
    app.world_mut().spawn((sun(1.0, q), BadfLightChannel(7)));
    // A second light on channel 0 and one on channel 8: one warning each; of the two on
    // channel 0 the lower entity is kept.
    let q0 = Vec3::new(9.0, 9.0, 9.0);
    let second = app
        .world_mut()
        .spawn((
            PointLight::default(),
            Transform::from_translation(q0),
            BadfLightChannel(0),
        ))
        .id();
    let kept = if first < second { p } else { q0 };
    app.world_mut()
        .spawn((PointLight::default(), BadfLightChannel(8)));
    for _ in 0..5 {
        app.update();
    }
    let u = uniform(&app);
    assert_eq!(
        u.channels[0],
        kept.extend(LightKindCode::Point as u32 as f32)
    );
    assert_eq!(u.channels[3], s.extend(LightKindCode::Spot as u32 as f32));
    assert!(close(u.channels[7].truncate(), q * Vec3::Z));
    assert_eq!(u.channels[7].w, LightKindCode::Directional as u32 as f32);
    let present = app.world().resource::<SceneLightsPresent>().channels;
    assert_eq!(
        present,
        [true, false, false, true, false, false, false, true]
    );
    let w = warnings(&app);
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(
        w.iter()
            .any(|m| m.contains("BadfLightChannel(0) is already carried"))
    );
    assert!(
        w.iter()
            .any(|m| m.contains("BadfLightChannel(8) is out of range (allowed: 0 ..= 7)"))
    );
}

#[test]
fn a_nan_transform_or_reference_warns_once_and_leaves_the_last_good_state() {
    let mut app = bare_app();
    let q = Quat::from_rotation_x(-0.5);
    let sun_entity = app.world_mut().spawn((sun(10_000.0, q), BadfSun)).id();
    let torch = app
        .world_mut()
        .spawn((
            PointLight::default(),
            Transform::from_xyz(1.0, 1.0, 1.0),
            BadfLightChannel(1),
        ))
        .id();
    app.update();
    // NaN transforms and a negative reference illuminance, for many frames.
    let nan = Vec3::splat(f32::NAN);
    app.world_mut()
        .entity_mut(torch)
        .insert(Transform::from_translation(nan));
    app.world_mut()
        .entity_mut(sun_entity)
        .insert(Transform::from_rotation(Quat::from_xyzw(
            f32::NAN,
            0.0,
            0.0,
            1.0,
        )));
    app.world_mut()
        .resource_mut::<BadfLighting>()
        .reference_illuminance = -1.0;
    for _ in 0..6 {
        app.update();
    }
    let u = uniform(&app);
    // The lights are unlit (absent), the reference keeps its last valid value.
    assert_eq!(u.sun.w, LightKindCode::None as u32 as f32);
    assert_eq!(u.channels[1].w, LightKindCode::None as u32 as f32);
    assert_eq!(u.reference_illuminance, 10_000.0);
    let w = warnings(&app);
    assert_eq!(w.len(), 3, "one warning per cause, not per frame: {w:?}");
    assert_eq!(w.iter().filter(|m| m.contains("not finite")).count(), 2);
    assert!(w[2].contains("reference_illuminance: -1 is out of range (allowed: > 0 lux)"));
    // A valid value again is taken.
    app.world_mut()
        .resource_mut::<BadfLighting>()
        .reference_illuminance = 500.0;
    app.update();
    assert_eq!(uniform(&app).reference_illuminance, 500.0);
}

fn bound_material(sources: &[LightSource]) -> BadfMaterial {
    let layers = sources
        .iter()
        .map(|s| {
            Layer::new(
                DVec3::Z,
                ShadingType::Diffuse,
                Profile::LAMBERT,
                Rgba::WHITE,
                Blend::Add,
            )
            .unwrap()
            .lit_by(*s)
        })
        .collect();
    BadfMaterial::new(Badf::new(Rgba::BLACK, layers).unwrap()).unwrap()
}

#[test]
fn layers_bound_to_absent_lights_warn_once_per_absence_after_a_grace() {
    let mut app = bare_app();
    let handle = app
        .world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .add(bound_material(&[
            LightSource::Sun,
            LightSource::Channel(2),
            LightSource::AllLights,
        ]));
    let material = app
        .world()
        .resource::<Assets<BadfMaterial>>()
        .get(&handle)
        .unwrap()
        .clone();
    // A torch on channel 2 arrives on the second update (a scene still loading): no warning
    // for it; the sun never comes: one warning, after the grace, not per frame.
    app.update();
    app.world_mut().spawn((
        PointLight::default(),
        Transform::from_xyz(0.0, 1.0, 0.0),
        BadfLightChannel(2),
    ));
    for _ in 0..10 {
        app.update();
    }
    let w = warnings(&app);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("`source: Sun`") && w[0].contains("no DirectionalLight"),
        "{w:?}"
    );
    // The torch is despawned: one warning for channel 2.
    let torch = app
        .world_mut()
        .query_filtered::<Entity, With<BadfLightChannel>>()
        .single(app.world())
        .unwrap();
    app.world_mut().despawn(torch);
    for _ in 0..10 {
        app.update();
    }
    let w = warnings(&app);
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(w[1].contains("`source: Channel(2)`") && w[1].contains("BadfLightChannel(2)"));
    // Nothing was lost from the material, and it was never written.
    let now = app
        .world()
        .resource::<Assets<BadfMaterial>>()
        .get(&handle)
        .unwrap();
    assert_eq!(now.badf, material.badf);
    assert_eq!(app.world().resource::<BufferWrites>().materials, 0);
}
