//! Keyed layers blended once per view × draw (`material::keyed_draws`), on a bare app: each
//! entity on a per-draw keyed material, or with keys of its own (`BadfKeys`), gets a keyed slot
//! with one entry per active camera, each holding the camera's axes bit for bit and the
//! reference's blend at that view's ω.

use crate::common;

use bevy::asset::AssetEventSystems;
use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_badf::keys::{KeyedBadf, key_direction};
use bevy_badf::material::{
    BadfEntityKeysCompiled, BadfMaterial, EntityKeySets, KeyWeightCache, KeyWeightImages,
    KeyedSlots, PerDrawKeyedMaterials, PrepareAgain, SolvedKeyWeights, check_entity_keys, prepare,
    publish_keyed_draws, update_key_weights,
};
use bevy_badf::model::*;
use bevy_badf::scene_table::{
    DrawSlots, KEYED_ENTRY_TEXELS, KEYED_LAYER_TEXELS, KEYED_TEXELS, KEYED_VIEWS, KeyedDrawSystems,
    KeyedDrawTexels,
};

pub(super) fn keyed_app() -> App {
    let mut app = common::bare_app();
    app.init_asset::<Shader>()
        .add_plugins(bevy_badf::frame::IlluminationFramePlugin)
        .init_resource::<KeyWeightCache>()
        .init_resource::<KeyWeightImages>()
        .init_resource::<SolvedKeyWeights>()
        .init_resource::<PerDrawKeyedMaterials>()
        .init_resource::<PrepareAgain>()
        .init_resource::<KeyedSlots>()
        .init_resource::<EntityKeySets>()
        .init_resource::<BadfEntityKeysCompiled>()
        .add_systems(
            PostUpdate,
            (
                check_entity_keys.after(AssetEventSystems),
                update_key_weights.after(check_entity_keys),
                publish_keyed_draws
                    .after(update_key_weights)
                    .in_set(KeyedDrawSystems),
            ),
        );
    app
}

/// Runs updates until no key set is being solved (progress, not time).
pub(super) fn solve(app: &mut App) {
    app.update();
    let mut frames = 0;
    while app.world().resource::<KeyWeightCache>().is_solving() {
        app.update();
        frames += 1;
        assert!(frames < 1_000_000, "the solve never finished");
        std::thread::yield_now();
    }
    app.update();
}

/// The number of views a slot's header says (its x is views + 8 × the fields of layers 0–3).
fn views(texels: &[Vec4]) -> u32 {
    texels[0].x as u32 & 7
}

/// The texels of `entity`'s keyed slot.
pub(super) fn slot_texels(app: &App, entity: Entity) -> Vec<Vec4> {
    let slot = app.world().resource::<KeyedSlots>().slot(entity).unwrap() as usize;
    let texels = &app.world().resource::<KeyedDrawTexels>().0;
    texels[slot * KEYED_TEXELS..(slot + 1) * KEYED_TEXELS].to_vec()
}

/// Checks entry `e` of `texels` against `camera`'s axes and the reference's keyed layers at the
/// ω of `source` for that camera and an object of rotation `object`; the number of layer
/// texels compared.
pub(super) fn check_entry(
    texels: &[Vec4],
    e: usize,
    camera: &GlobalTransform,
    keyed: &KeyedBadf,
    object: Quat,
) -> usize {
    let entry = &texels[1 + e * KEYED_ENTRY_TEXELS..1 + (e + 1) * KEYED_ENTRY_TEXELS];
    let m = camera.to_matrix();
    assert_eq!(
        entry[0],
        m.z_axis.truncate().extend(1.0),
        "entry {e}: the back axis"
    );
    assert_eq!(
        entry[1],
        m.y_axis.truncate().extend(0.0),
        "entry {e}: the up axis"
    );
    let ctx = EvalContext {
        frame: IlluminationFrame::default(),
        world_from_view: camera.rotation().as_dquat(),
    };
    let omega = key_direction(keyed.keys.source, DVec3::Z, &ctx, object.as_dquat());
    let want = prepare(&keyed.at(omega), &ctx.frame);
    let mut compared = 0;
    for (i, u) in want.layers.iter().take(keyed.badf.layers.len()).enumerate() {
        let at = 2 + i * KEYED_LAYER_TEXELS;
        let gamma = if u.mode.w != 0 { -1.0 } else { u.profile.w };
        let expect = [
            u.light,
            u.profile.truncate().extend(gamma),
            u.color,
            u.concave,
            u.shape,
        ];
        for (k, want) in expect.iter().enumerate() {
            let got = entry[at + k];
            assert!(
                (got - *want).abs().max_element() < 1e-6,
                "entry {e}, layer {i}, texel {k}: {got} vs {want}"
            );
            compared += 1;
        }
    }
    compared
}

#[test]
fn keyed_layers_are_blended_once_per_view_and_draw_as_the_reference_says() {
    let mut app = keyed_app();
    let keys = common::front_back(KeySource::ViewInObject);
    let keyed = KeyedBadf::new(common::base(), keys.clone()).unwrap();
    let materials = [
        BadfMaterial::new(common::base())
            .unwrap()
            .with_keys(keys.clone())
            .unwrap(),
        BadfMaterial::new(common::base()).unwrap(),
        // Per-pixel keys keep the per-fragment blend: no slot.
        BadfMaterial::new(common::base())
            .unwrap()
            .with_keys(common::front_back(KeySource::ViewInWorldPerPixel))
            .unwrap(),
    ]
    .map(|m| {
        app.world_mut()
            .resource_mut::<Assets<BadfMaterial>>()
            .add(m)
    });
    let [material, plain, per_pixel] = materials;
    let camera = |app: &mut App, order: isize, at: Vec3, active: bool| {
        let camera = Camera {
            order,
            is_active: active,
            ..default()
        };
        app.world_mut()
            .spawn((
                Camera3d::default(),
                camera,
                Transform::from_translation(at).looking_at(Vec3::ZERO, Vec3::Y),
            ))
            .id()
    };
    // Spawned out of order: entries follow the cameras' order.
    let side = camera(&mut app, 1, Vec3::new(5.0, 1.0, 0.5), true);
    let front = camera(&mut app, 0, Vec3::new(0.3, 0.5, 5.0), true);
    camera(&mut app, 2, Vec3::new(0.0, -5.0, 0.1), false);
    let spin = Quat::from_rotation_y(1.3);
    let spawn = |app: &mut App, m: &Handle<BadfMaterial>, q: Quat| {
        app.world_mut()
            .spawn((MeshMaterial3d(m.clone()), Transform::from_rotation(q)))
            .id()
    };
    let a = spawn(&mut app, &material, Quat::IDENTITY);
    let b = spawn(&mut app, &material, spin);
    let c = spawn(&mut app, &plain, Quat::IDENTITY);
    let d = spawn(&mut app, &per_pixel, Quat::IDENTITY);
    // Until the weights are solved no slot is taken (the base values are drawn); wait for the
    // solve (progress, not time).
    app.update();
    let mut frames = 0;
    while app.world().resource::<KeyWeightCache>().is_solving() {
        assert!(app.world().resource::<KeyedSlots>().is_empty());
        app.update();
        frames += 1;
        assert!(frames < 1_000_000, "the solve never finished");
        std::thread::yield_now();
    }
    app.update();
    let slots = app.world().resource::<KeyedSlots>();
    assert_eq!(
        slots.len(),
        2,
        "the two entities on the per-draw keyed material"
    );
    assert_ne!(slots.slot(a), slots.slot(b));
    assert_eq!((slots.slot(c), slots.slot(d)), (None, None));
    let draws = app.world().resource::<DrawSlots>();
    assert_eq!(
        draws.keyed(a),
        slots.slot(a),
        "the draw row carries the slot"
    );
    assert_eq!(draws.keyed(b), slots.slot(b));
    let transform = |app: &App, e: Entity| *app.world().get::<GlobalTransform>(e).unwrap();
    let (tf, ts) = (transform(&app, front), transform(&app, side));
    let mut compared = 0;
    for (e, q) in [(a, Quat::IDENTITY), (b, spin)] {
        let texels = slot_texels(&app, e);
        compared += check_entry(&texels, 0, &tf, &keyed, q);
        compared += check_entry(&texels, 1, &ts, &keyed, q);
        // The header: two views; `front_back` changes layer 0's profile (KEY_FIELD_PROFILE,
        // 2) and layer 1's light, profile and colour, concave colour included (1 | 2 | 4 | 8;
        // without shape features the concave colour is the colour), 5 bits a layer.
        assert_eq!(
            texels[0],
            Vec4::new((2 + 8 * (2 | 15 << 5)) as f32, 0.0, 0.0, 0.0),
            "the header: two active cameras, the keyed fields"
        );
        assert!(
            texels[1 + 2 * KEYED_ENTRY_TEXELS..]
                .iter()
                .all(|t| *t == Vec4::ZERO),
            "no entry for the inactive camera"
        );
        assert_ne!(
            texels[3..1 + KEYED_ENTRY_TEXELS],
            texels[KEYED_ENTRY_TEXELS + 3..1 + 2 * KEYED_ENTRY_TEXELS],
            "the two views see other keyed layers"
        );
    }
    assert_eq!(
        compared,
        2 * 2 * keyed.badf.layers.len() * KEYED_LAYER_TEXELS
    );
    // The object turns: its entries follow, the other's stay.
    let before = slot_texels(&app, a);
    let turn = Quat::from_rotation_x(0.7);
    app.world_mut()
        .entity_mut(b)
        .insert(Transform::from_rotation(turn));
    app.update();
    assert_eq!(slot_texels(&app, a), before);
    let texels = slot_texels(&app, b);
    check_entry(&texels, 0, &tf, &keyed, turn);
    check_entry(&texels, 1, &ts, &keyed, turn);
    // More active cameras than entries: the first KEYED_VIEWS by order get one.
    let extra: Vec<Entity> = (0..KEYED_VIEWS)
        .map(|i| {
            camera(
                &mut app,
                10 + i as isize,
                Vec3::new(i as f32, 2.0, 4.0),
                true,
            )
        })
        .collect();
    app.update();
    let texels = slot_texels(&app, a);
    assert_eq!(views(&texels), KEYED_VIEWS as u32);
    check_entry(&texels, 0, &tf, &keyed, Quat::IDENTITY);
    check_entry(&texels, 1, &ts, &keyed, Quat::IDENTITY);
    for (e, cam) in extra.iter().take(KEYED_VIEWS - 2).enumerate() {
        check_entry(
            &texels,
            e + 2,
            &transform(&app, *cam),
            &keyed,
            Quat::IDENTITY,
        );
    }
    for cam in extra {
        app.world_mut().despawn(cam);
    }
    app.update();
    let texels = slot_texels(&app, a);
    assert_eq!(views(&texels), 2);
    assert!(
        texels[1 + 2 * KEYED_ENTRY_TEXELS..]
            .iter()
            .all(|t| *t == Vec4::ZERO)
    );
    // Off the keyed material, or despawned: the slot is freed and the row no longer has it.
    app.world_mut()
        .entity_mut(a)
        .insert(MeshMaterial3d(plain.clone()));
    app.world_mut().despawn(b);
    app.update();
    assert!(app.world().resource::<KeyedSlots>().is_empty());
    assert_eq!(app.world().resource::<DrawSlots>().keyed(a), None);
}
