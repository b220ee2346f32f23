//! Keyed BADFs in the model: validation with field paths, exact values at the keys, convex
//! blends in between, and the key direction for each source.

use core::f64::consts::PI;

use bevy::math::{DQuat, DVec3};
use bevy_badf::keys::{KeyedBadf, key_direction};
use bevy_badf::model::*;

use crate::common;
use common::{base, front_back};

#[test]
fn keys_validate_with_field_paths() {
    let b = base();
    assert!(front_back(KeySource::LightInView).validate(&b).is_ok());
    let mut k = front_back(KeySource::LightInView);
    k.keys[1].layers[1].cut_off = Some(0.7); // below its fall-off 0.9
    let err = k.validate(&b).unwrap_err();
    assert_eq!(err.path, "keys[1].layers[1].cut_off");
    let mut k = front_back(KeySource::LightInView);
    k.keys[0].direction = DVec3::ZERO;
    assert_eq!(k.validate(&b).unwrap_err().path, "keys[0].direction");
    let mut k = front_back(KeySource::LightInView);
    k.keys[1].layers.push(LayerKey::default());
    k.keys[1].layers.push(LayerKey::default());
    assert_eq!(k.validate(&b).unwrap_err().path, "keys[1].layers");
    let mut k = front_back(KeySource::LightInView);
    k.keys[1].layers[0].color = Some(Rgba::rgb(f64::NAN, 0.0, 0.0));
    assert_eq!(
        k.validate(&b).unwrap_err().path,
        "keys[1].layers[0].color.r"
    );
    let mut k = front_back(KeySource::LightInView);
    k.keys = (0..MAX_KEYS + 1)
        .map(|i| Key {
            direction: DQuat::from_rotation_y(i as f64) * DVec3::Z,
            layers: vec![],
        })
        .collect();
    assert_eq!(k.validate(&b).unwrap_err().path, "keys");
}

#[test]
fn keyed_badf_is_exact_at_keys_and_blends_between() {
    let keyed = KeyedBadf::new(base(), front_back(KeySource::LightInView)).unwrap();
    // At the front key: the base BADF; at the back key: the key's values (≤ 1e-5).
    let mut back_want = base();
    back_want.layers[0].profile = Profile::new(0.0, 1.2, 2.0).unwrap();
    back_want.layers[1].profile = Profile::new(0.5, 0.9, 1.4).unwrap();
    back_want.layers[1].color = Rgba::rgb(0.1, 0.2, 0.4);
    back_want.layers[1].light = DVec3::new(0.5, 0.5, 0.5);
    for (omega, want) in [(DVec3::Z, base()), (-DVec3::Z, back_want)] {
        let got = keyed.at(omega);
        for (g, w) in got.layers.iter().zip(&want.layers) {
            assert!((g.light - w.light_dir()).length() < 1e-5);
            assert!((g.profile.offset - w.profile.offset).abs() < 1e-5);
            assert!((g.profile.fall_off - w.profile.fall_off).abs() < 1e-5);
            assert!((g.profile.cut_off - w.profile.cut_off).abs() < 1e-5);
            assert!(
                g.color
                    .to_array()
                    .iter()
                    .zip(w.color.to_array())
                    .all(|(a, b)| (a - b).abs() < 1e-5)
            );
        }
    }
    // From the side, halfway between the keys: each keyed parameter strictly between its key
    // values (away from both by a tenth of their distance: a blend, not one key), and valid.
    let side = keyed.at(DVec3::X);
    side.validate().unwrap();
    let strictly_between = |x: f64, a: f64, b: f64| {
        let (lo, hi) = (a.min(b), a.max(b));
        x > lo + 0.1 * (hi - lo) && x < hi - 0.1 * (hi - lo)
    };
    let f = side.layers[0].profile.fall_off;
    assert!(strictly_between(f, 1.2, PI / 2.0), "fall-off {f}");
    let c = side.layers[0].profile.cut_off;
    assert!(strictly_between(c, 2.0, PI), "cut-off {c}");
    let g = side.layers[1].color.g;
    assert!(strictly_between(g, 0.2, 0.6), "green {g}");
}

#[test]
fn key_direction_per_source() {
    let cam = DQuat::from_rotation_y(PI); // camera looking down +Z from −Z
    let ctx = EvalContext {
        frame: IlluminationFrame::WORLD,
        world_from_view: cam,
    };
    // The frame's main light (+Z in world) is behind the scene for this camera.
    let w = key_direction(KeySource::LightInView, DVec3::Z, &ctx, DQuat::IDENTITY);
    assert!((w - -DVec3::Z).length() < 1e-12, "{w}");
    // A camera-attached frame: the main light is fixed in view space.
    let ctx_view = EvalContext {
        frame: IlluminationFrame::view(DQuat::IDENTITY),
        world_from_view: cam,
    };
    assert!(
        (key_direction(KeySource::LightInView, DVec3::Z, &ctx_view, DQuat::IDENTITY) - DVec3::Z)
            .length()
            < 1e-12
    );
    // Per draw: the camera's direction (its backward axis), in world and in a rotated
    // object's space, whatever the pixel's view vector.
    let v = DVec3::new(0.0, 0.6, 0.8);
    let back = cam * DVec3::Z;
    assert!((back - v).length() > 0.1);
    assert!(
        (key_direction(KeySource::ViewInWorld, v, &ctx, DQuat::IDENTITY) - back).length() < 1e-12
    );
    let obj = DQuat::from_rotation_x(0.5);
    let o = key_direction(KeySource::ViewInObject, v, &ctx, obj);
    assert!((obj * o - back).length() < 1e-12);
    // Per pixel: the view vector.
    assert!(
        (key_direction(KeySource::ViewInWorldPerPixel, v, &ctx, DQuat::IDENTITY) - v).length()
            < 1e-12
    );
    let o = key_direction(KeySource::ViewInObjectPerPixel, v, &ctx, obj);
    assert!((obj * o - v).length() < 1e-12);
    assert!(KeySource::ViewInObjectPerPixel.per_pixel() && !KeySource::ViewInObject.per_pixel());
    // Proximity: the direction to the target in the object's space, whatever the camera and
    // the view; +Z (the object's front) without a target or with one at its origin.
    assert!(!KeySource::Proximity.per_pixel());
    let to_target = DVec3::new(3.0, 0.0, -4.0);
    let object = bevy_badf::keys::KeyObject {
        rotation: obj,
        to_target: Some(to_target),
        axis: None,
    };
    let o = key_direction(KeySource::Proximity, v, &ctx, object);
    assert!((obj * o - to_target / 5.0).length() < 1e-12, "{o}");
    for none in [None, Some(DVec3::ZERO), Some(DVec3::NAN)] {
        let object = bevy_badf::keys::KeyObject {
            rotation: obj,
            to_target: none,
            axis: None,
        };
        assert_eq!(
            key_direction(KeySource::Proximity, v, &ctx, object),
            DVec3::Z
        );
    }
}

/// The proximity target of an object: the named one if it names one (none if that entity has
/// no position), else the nearest marked entity other than itself and not at its origin, the
/// first of equally near ones.
#[test]
fn the_proximity_target_is_the_named_else_the_nearest_marked_entity() {
    use bevy::ecs::entity::Entity;
    use bevy_badf::keys::proximity::proximity_vector;
    let mut world = bevy::ecs::world::World::new();
    let [me, a, b, c, named, gone] = [(); 6].map(|_| world.spawn_empty().id());
    world.despawn(gone);
    let at = DVec3::new(1.0, 0.0, 0.0);
    let marked = [
        (me, at),
        (a, DVec3::new(1.0, 0.0, 5.0)),
        (b, DVec3::new(-1.0, 0.0, 0.0)),
        (c, DVec3::new(1.0, 2.0, 0.0)),
    ];
    let position = |e: Entity| (e == named).then_some(DVec3::new(1.0, 0.0, -3.0));
    // b and c are both 2 away: b comes first; the object itself is skipped.
    assert_eq!(
        proximity_vector(me, at, None, position, marked),
        Some(DVec3::new(-2.0, 0.0, 0.0))
    );
    let mut reversed = marked;
    reversed.reverse();
    assert_eq!(
        proximity_vector(me, at, None, position, reversed),
        Some(DVec3::new(0.0, 2.0, 0.0))
    );
    assert_eq!(
        proximity_vector(me, at, Some(named), position, marked),
        Some(DVec3::new(0.0, 0.0, -3.0))
    );
    assert_eq!(proximity_vector(me, at, Some(gone), position, marked), None);
    assert_eq!(proximity_vector(me, at, None, position, [(me, at)]), None);
    assert_eq!(
        proximity_vector(me, at, None, position, [(a, at)]),
        None,
        "at the origin"
    );
    assert_eq!(proximity_vector(me, at, None, position, []), None);
}

#[test]
fn no_keys_is_the_base_badf() {
    let b = base();
    assert_eq!(Keys::default().interpolate(&b, &[]), b);
}
