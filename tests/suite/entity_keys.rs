//! An entity's own keys (`BadfKeys`), on a bare app: they replace its material's keys for it
//! alone, are checked where they enter (the last good ones kept), and are blended into its
//! keyed slot as the reference says, with the keyed draws' route (`keyed_draws.rs`).

use crate::common;
use crate::keyed_draws::{check_entry, keyed_app, slot_texels, solve};

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_badf::keys::KeyedBadf;
use bevy_badf::material::{
    BadfEntityKeysCompiled, BadfKeys, BadfMaterial, EntityKeySets, KeyedSlots,
};
use bevy_badf::model::*;
use bevy_badf::scene_table::KEYED_LAYER_TEXELS;

#[test]
fn an_entitys_own_keys_replace_its_materials_for_it_alone() {
    let mut app = keyed_app();
    let shared_keys = common::front_back(KeySource::ViewInObject);
    let own_keys = common::side_keys(KeySource::ViewInWorld);
    let shared = KeyedBadf::new(common::base(), shared_keys.clone()).unwrap();
    let own = KeyedBadf::new(common::base(), own_keys.clone()).unwrap();
    let keyed_material = BadfMaterial::new(common::base())
        .unwrap()
        .with_keys(shared_keys.clone())
        .unwrap();
    let [material, plain] = [
        keyed_material.clone(),
        BadfMaterial::new(common::base()).unwrap(),
    ]
    .map(|m| {
        app.world_mut()
            .resource_mut::<Assets<BadfMaterial>>()
            .add(m)
    });
    let camera = app
        .world_mut()
        .spawn((
            Camera3d::default(),
            Transform::from_xyz(1.0, 2.0, 5.0).looking_at(Vec3::ZERO, Vec3::Y),
        ))
        .id();
    let spin = Quat::from_rotation_y(0.8);
    let a = app
        .world_mut()
        .spawn((
            MeshMaterial3d(material.clone()),
            Transform::from_rotation(spin),
        ))
        .id();
    let b = app
        .world_mut()
        .spawn((
            MeshMaterial3d(material.clone()),
            Transform::from_rotation(spin),
            BadfKeys(own_keys.clone()),
        ))
        .id();
    solve(&mut app);
    let view = *app.world().get::<GlobalTransform>(camera).unwrap();
    // The material is untouched; b alone has keys of its own.
    let m = app.world().resource::<Assets<BadfMaterial>>();
    assert_eq!(m.get(&material), Some(&keyed_material));
    let sets = app.world().resource::<EntityKeySets>();
    assert_eq!((sets.get(a), sets.get(b)), (None, Some(&own_keys)));
    let mut compared = check_entry(&slot_texels(&app, a), 0, &view, &shared, spin);
    compared += check_entry(&slot_texels(&app, b), 0, &view, &own, spin);
    assert_eq!(
        compared,
        2 * common::base().layers.len() * KEYED_LAYER_TEXELS
    );
    // b's header says what its own keys change: layer 0's profile and colours (2 | 4 | 8).
    assert_eq!(
        slot_texels(&app, b)[0],
        Vec4::new((1 + 8 * 14) as f32, 0.0, 0.0, 0.0)
    );
    assert!(
        !app.world().resource::<BadfEntityKeysCompiled>().0,
        "keys on a material with per-draw keys need no other pipeline"
    );
    // Own keys on a material without keys: a slot, and every pipeline compiles the read.
    let c = app
        .world_mut()
        .spawn((
            MeshMaterial3d(plain.clone()),
            Transform::default(),
            BadfKeys(shared_keys.clone()),
        ))
        .id();
    solve(&mut app);
    check_entry(&slot_texels(&app, c), 0, &view, &shared, Quat::IDENTITY);
    assert!(app.world().resource::<BadfEntityKeysCompiled>().0);
    // Invalid keys are refused, each with its field, and the last good ones kept: a per-pixel
    // source, keys closer than the sphere resolves, shape features the material has none of.
    let mut too_close = own_keys.clone();
    too_close.keys[1].direction = DVec3::new(1.0, 0.001, 0.0);
    let mut shaped = own_keys.clone();
    shaped.keys[0].layers[0].slope = Some(2.0);
    for bad in [
        common::side_keys(KeySource::ViewInWorldPerPixel),
        too_close,
        shaped,
    ] {
        app.world_mut().entity_mut(b).insert(BadfKeys(bad));
        app.update();
        assert_eq!(
            app.world().resource::<EntityKeySets>().get(b),
            Some(&own_keys)
        );
        check_entry(&slot_texels(&app, b), 0, &view, &own, spin);
    }
    // Without its own keys (removed, or empty) an entity draws its material's again.
    app.world_mut().entity_mut(b).insert(BadfKeys::default());
    app.update();
    check_entry(&slot_texels(&app, b), 0, &view, &shared, spin);
    app.world_mut()
        .entity_mut(b)
        .insert(BadfKeys(own_keys.clone()));
    app.update();
    check_entry(&slot_texels(&app, b), 0, &view, &own, spin);
    app.world_mut().entity_mut(b).remove::<BadfKeys>();
    app.world_mut().entity_mut(c).remove::<BadfKeys>();
    app.update();
    check_entry(&slot_texels(&app, b), 0, &view, &shared, spin);
    assert!(app.world().resource::<EntityKeySets>().is_empty());
    assert_eq!(
        app.world().resource::<KeyedSlots>().slot(c),
        None,
        "an unkeyed material without own keys takes no slot"
    );
}
