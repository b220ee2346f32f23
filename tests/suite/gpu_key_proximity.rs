//! Keys by proximity (`KeySource::Proximity`) on the GPU against the f64 reference: the look
//! follows the direction to each entity's target, the nearest `BadfProximity` or a named one.

use crate::common;

use bevy::math::{DQuat, DVec3};
use bevy::prelude::*;
use bevy_badf::headless::{Headless, SwatchSheet};
use bevy_badf::keys::{BadfProximity, BadfProximityTarget, KeyObject, KeyedBadf};
use bevy_badf::material::BadfMaterial;
use bevy_badf::model::*;
use common::{base, front_back};

/// Keys by proximity on one shared material: each entity's ω is the direction to its target
/// in its own space — the nearest `BadfProximity` entity, or the one its `BadfProximityTarget`
/// names — and follows a target moved between frames; an entity whose named target is
/// despawned takes +Z (its front) and the look of that key. Each frame against the reference.
#[test]
fn proximity_keys_follow_the_nearest_or_the_named_target() {
    let keys = front_back(KeySource::Proximity);
    let keyed = KeyedBadf::new(base(), keys.clone()).unwrap();
    let sheet = SwatchSheet::for_count(4, 64);
    let mut app = Headless::quiet();
    let shared = app
        .world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .add(BadfMaterial::new(base()).unwrap().with_keys(keys).unwrap());
    let scene = sheet.spawn_handles(app.world_mut(), vec![shared; 4]);
    // Swatch 1 turned half a turn about +Y (its own space differs from the world's).
    let turned = DQuat::from_rotation_y(2.5);
    app.world_mut()
        .entity_mut(scene.swatches[1])
        .get_mut::<Transform>()
        .unwrap()
        .rotation = turned.as_quat();
    let world = app.world_mut();
    let behind = world
        .spawn((BadfProximity, Transform::from_xyz(-1.0, 1.0, -6.0)))
        .id();
    let front = world
        .spawn((BadfProximity, Transform::from_xyz(2.0, -1.0, 6.0)))
        .id();
    let named = world.spawn(Transform::from_xyz(0.5, 4.0, 0.5)).id();
    world
        .entity_mut(scene.swatches[3])
        .insert(BadfProximityTarget(named));
    let rotation = |i: usize| if i == 1 { turned } else { DQuat::IDENTITY };
    let refs = |world: &World| -> Vec<(Badf, EvalContext)> {
        let at = |e: Entity| {
            world
                .get::<GlobalTransform>(e)
                .map(|t| t.translation().as_dvec3())
        };
        (0..4)
            .map(|i| {
                let centre = sheet.center(i as u32).as_dvec2().extend(0.0);
                let to_target = if i == 3 {
                    at(named).map(|p| p - centre)
                } else {
                    [at(behind).unwrap(), at(front).unwrap()]
                        .into_iter()
                        .map(|p| p - centre)
                        .min_by(|a, b| a.length_squared().total_cmp(&b.length_squared()))
                };
                let object = KeyObject {
                    rotation: rotation(i),
                    to_target,
                    axis: None,
                };
                let ctx = EvalContext::default();
                let omega =
                    bevy_badf::keys::key_direction(KeySource::Proximity, DVec3::Z, &ctx, object);
                (keyed.at(omega), ctx)
            })
            .collect()
    };
    let image = app.capture(&scene.target).unwrap();
    let first = refs(app.world());
    common::check_sheet("proximity keys", &image, &sheet, &first);
    // The targets move: the one behind comes round to the right; the named one goes below.
    app.world_mut()
        .entity_mut(behind)
        .insert(Transform::from_xyz(3.5, 0.0, 0.5));
    app.world_mut()
        .entity_mut(named)
        .insert(Transform::from_xyz(0.0, -5.0, -2.0));
    let image = app.capture_next(&scene.target).unwrap();
    let second = refs(app.world());
    common::check_sheet("proximity keys", &image, &sheet, &second);
    for i in 0..4 {
        assert_ne!(
            first[i].0, second[i].0,
            "swatch {i}'s look moved with its target"
        );
    }
    // The named target gone: swatch 3 keys by its front, the key at +Z.
    app.world_mut().despawn(named);
    let image = app.capture_next(&scene.target).unwrap();
    let third = refs(app.world());
    assert_eq!(third[3].0, keyed.at(DVec3::Z));
    common::check_sheet("proximity keys", &image, &sheet, &third);
}
