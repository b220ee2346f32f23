//! GPU test of an entity's own keys (`BadfKeys`): entities sharing a material, or on a material
//! without per-draw keys, each draw their own keys as the f64 reference says.

use crate::common;

use bevy::math::{DQuat, DVec3};
use bevy::prelude::*;
use bevy_badf::headless::{Headless, SwatchSheet};
use bevy_badf::keys::KeyedBadf;
use bevy_badf::material::{BadfKeys, BadfMaterial};
use bevy_badf::model::*;
use common::{base, front_back};

/// Entities sharing one keyed material each draw their own keys where they have them
/// (`BadfKeys`, per entity, never written into the material), and an entity with keys on a
/// material without any, or with per-pixel keys, draws them too (the first pipeline runs
/// Bevy's vertex stage, and both find the entry in the fragment once `BadfEntityKeysCompiled`
/// is on): each swatch against the reference of its own keys.
#[test]
fn entities_sharing_a_material_draw_their_own_keys() {
    let shared_keys = front_back(KeySource::ViewInObject);
    let own_keys = common::side_keys(KeySource::ViewInObject);
    let shared = KeyedBadf::new(base(), shared_keys.clone()).unwrap();
    let own = KeyedBadf::new(base(), own_keys.clone()).unwrap();
    let sheet = SwatchSheet::for_count(5, 64);
    let mut app = Headless::quiet();
    let per_pixel = front_back(KeySource::ViewInWorldPerPixel);
    let (keyed, plain, pixel) = {
        let mut materials = app.world_mut().resource_mut::<Assets<BadfMaterial>>();
        let with = |keys: Keys| BadfMaterial::new(base()).unwrap().with_keys(keys).unwrap();
        (
            materials.add(with(shared_keys)),
            materials.add(BadfMaterial::new(base()).unwrap()),
            materials.add(with(per_pixel)),
        )
    };
    let handles = vec![keyed.clone(), keyed.clone(), keyed, plain, pixel];
    let scene = sheet.spawn_handles(app.world_mut(), handles);
    let turns = [0.9, 0.9, -1.1, 0.4, 2.0].map(DQuat::from_rotation_y);
    let looks = [&shared, &own, &own, &own, &own];
    for (i, (e, q)) in scene.swatches.iter().zip(turns).enumerate() {
        let mut entity = app.world_mut().entity_mut(*e);
        entity.get_mut::<Transform>().unwrap().rotation = q.as_quat();
        if i > 0 {
            entity.insert(BadfKeys(own_keys.clone()));
        }
    }
    let image = app.capture(&scene.target).unwrap();
    let refs: Vec<(Badf, EvalContext)> = turns
        .iter()
        .zip(looks)
        .map(|(q, keyed)| {
            let ctx = EvalContext::default();
            let omega = bevy_badf::keys::key_direction(KeySource::ViewInObject, DVec3::Z, &ctx, *q);
            (keyed.at(omega), ctx)
        })
        .collect();
    assert_ne!(
        refs[0].0, refs[1].0,
        "the shared material's keys and the entity's differ"
    );
    common::check_sheet("keyed", &image, &sheet, &refs);
}
