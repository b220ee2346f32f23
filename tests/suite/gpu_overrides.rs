//! GPU tests of per-entity layer overrides (`BadfLayerOverrides`): entities sharing one
//! material (keyed too, and a screen-only look), each against the f64 reference with its
//! overrides, and the batches they draw in.

use core::f64::consts::PI;

use crate::common;
use crate::overrides::{over, toon};

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_badf::frame::IlluminationFrameSource;
use bevy_badf::headless::{Headless, SwatchSheet};
use bevy_badf::keys::KeyedBadf;
use bevy_badf::material::BadfMaterial;
use bevy_badf::model::*;
use bevy_badf::overrides::{BadfLayerOverrides, OverrideSlots};

fn check(image: &Image, sheet: &SwatchSheet, refs: &[(Badf, EvalContext)]) -> f64 {
    common::check_sheet("overrides", image, sheet, refs)
}

/// The overrides of each swatch in the GPU tests: none, a tint with alpha, shifts both
/// ways, everything at its limits.
fn sets() -> Vec<BadfLayerOverrides> {
    vec![
        BadfLayerOverrides::default(),
        BadfLayerOverrides::new(vec![
            over([0.3, 1.0, 2.0], 1.0, 0.0),
            over([1.0, 0.4, 0.4], 0.5, 0.0),
        ]),
        BadfLayerOverrides::new(vec![over([1.0; 3], 1.0, 0.6), over([1.0; 3], 1.0, -0.3)]),
        BadfLayerOverrides::new(vec![
            over([MAX_COLOR_SCALE, 0.0, 1.0], 0.0, -PI),
            over([1.0; 3], 1.0, PI),
        ]),
    ]
}

/// One material, four entities, four sets of overrides, one of them with its own frame:
/// each against the reference with its overrides; then an edit shows on the next frame.
#[test]
fn entities_sharing_a_material_draw_their_own_overrides() {
    let sets = sets();
    let sheet = SwatchSheet::for_count(sets.len(), 64);
    let mut app = Headless::quiet();
    let shared = app
        .world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .add(BadfMaterial::new(toon()).unwrap());
    let scene = sheet.spawn_handles(app.world_mut(), vec![shared; sets.len()]);
    for (entity, o) in scene.swatches.iter().zip(&sets) {
        app.world_mut().entity_mut(*entity).insert(o.clone());
    }
    let q = Quat::from_euler(EulerRot::YXZ, 0.7, -0.4, 0.0);
    app.world_mut()
        .entity_mut(scene.swatches[2])
        .insert(IlluminationFrameSource::World(q));
    let refs = |sets: &[BadfLayerOverrides]| -> Vec<(Badf, EvalContext)> {
        sets.iter()
            .enumerate()
            .map(|(i, o)| {
                let frame = if i == 2 {
                    IlluminationFrame::world(q.as_dquat())
                } else {
                    IlluminationFrame::default()
                };
                let ctx = EvalContext {
                    frame,
                    ..Default::default()
                };
                (toon().with_overrides(&o.layers), ctx)
            })
            .collect()
    };
    let image = app.capture(&scene.target).unwrap();
    check(&image, &sheet, &refs(&sets));
    // The overrides change the picture (the test can tell them apart).
    let plain = toon();
    let tinted = toon().with_overrides(&sets[1].layers);
    let n = DVec3::new(0.2, 0.3, 1.0);
    let ctx = EvalContext::default();
    assert!(plain.eval(n, DVec3::Z, &ctx) != tinted.eval(n, DVec3::Z, &ctx));
    // Swap two entities' overrides: the next frame shows it.
    let mut swapped = sets.clone();
    swapped.swap(0, 1);
    app.world_mut()
        .entity_mut(scene.swatches[0])
        .insert(swapped[0].clone());
    app.world_mut()
        .entity_mut(scene.swatches[1])
        .insert(swapped[1].clone());
    let image = app.capture(&scene.target).unwrap();
    check(&image, &sheet, &refs(&swapped));
}

/// Draw batches in the render world's opaque phases (batch sets, bins and unbatchable
/// entities, over every view) after the last frame.
fn batches(app: &mut Headless) -> usize {
    use bevy::core_pipeline::core_3d::Opaque3d;
    use bevy::render::render_phase::ViewBinnedRenderPhases;
    let world = app.app_mut().sub_app(bevy::render::RenderApp).world();
    world
        .resource::<ViewBinnedRenderPhases<Opaque3d>>()
        .values()
        .map(|p| {
            p.multidrawable_meshes.len()
                + p.batchable_meshes.len()
                + p.unbatchable_meshes
                    .values()
                    .map(|u| u.entities.len())
                    .sum::<usize>()
        })
        .sum()
}

/// Entities sharing one material with different overrides draw in the batches of the same
/// entities without overrides; a material each takes a batch each.
#[test]
fn different_overrides_on_one_material_stay_one_batch() {
    const N: usize = 12;
    let sheet = SwatchSheet::for_count(N, 32);
    let count = |overrides: bool, own_materials: bool| {
        let mut app = Headless::quiet();
        let materials: Vec<Handle<BadfMaterial>> = {
            let mut assets = app.world_mut().resource_mut::<Assets<BadfMaterial>>();
            if own_materials {
                (0..N)
                    .map(|_| assets.add(BadfMaterial::new(toon()).unwrap()))
                    .collect()
            } else {
                vec![assets.add(BadfMaterial::new(toon()).unwrap()); N]
            }
        };
        let scene = sheet.spawn_handles(app.world_mut(), materials);
        if overrides {
            for (i, e) in scene.swatches.iter().enumerate() {
                let o = over([1.0, 0.05 * i as f64, 1.0], 1.0, 0.02 * i as f64);
                app.world_mut()
                    .entity_mut(*e)
                    .insert(BadfLayerOverrides::layer(0, o));
            }
        }
        app.capture(&scene.target).unwrap();
        let slots = app.world().resource::<OverrideSlots>().len();
        (batches(&mut app), slots)
    };
    let (plain, no_slots) = count(false, false);
    let (overridden, slots) = count(true, false);
    let (separate, _) = count(false, true);
    println!(
        "batches: {plain} plain, {overridden} with {slots} override sets, {separate} with {N} materials"
    );
    assert_eq!((no_slots, slots), (0, N));
    assert!(plain >= 1);
    assert_eq!(overridden, plain, "overrides add no batch");
    assert!(separate >= N, "a material each: {separate} batches");
}

/// A look of screen layers only keeps Bevy's vertex stage: the fragment reads the draw's
/// tag itself.
#[test]
fn a_screen_only_look_reads_its_overrides_in_the_fragment() {
    let rim = Badf::new(
        Rgba::rgb(0.2, 0.1, 0.1),
        vec![
            Layer::new(
                DVec3::new(0.0, 0.0, 1.0),
                ShadingType::Screen,
                Profile::new(0.3, 0.9, 1.6).unwrap(),
                Rgba::rgb(0.8, 0.7, 0.4),
                Blend::Add,
            )
            .unwrap(),
            Layer::new(
                DVec3::new(0.5, 0.6, 0.4),
                ShadingType::Screen,
                Profile::new(0.0, 0.3, 0.5).unwrap(),
                Rgba::new(0.3, 0.6, 1.0, 0.9),
                Blend::Alpha,
            )
            .unwrap(),
        ],
    )
    .unwrap();
    let key = bevy_badf::material::BadfPipelineKey::from(&BadfMaterial::new(rim.clone()).unwrap());
    assert!(!key.custom_vertex(), "the test needs Bevy's vertex stage");
    let sets = [
        BadfLayerOverrides::default(),
        BadfLayerOverrides::new(vec![
            over([0.5, 1.0, 1.5], 0.7, -0.4),
            over([1.0; 3], 0.5, 0.6),
        ]),
    ];
    let sheet = SwatchSheet::for_count(sets.len(), 64);
    let mut app = Headless::quiet();
    let shared = app
        .world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .add(BadfMaterial::new(rim.clone()).unwrap());
    let scene = sheet.spawn_handles(app.world_mut(), vec![shared; sets.len()]);
    for (e, o) in scene.swatches.iter().zip(&sets) {
        app.world_mut().entity_mut(*e).insert(o.clone());
    }
    let image = app.capture(&scene.target).unwrap();
    let refs: Vec<(Badf, EvalContext)> = sets
        .iter()
        .map(|o| (rim.with_overrides(&o.layers), EvalContext::default()))
        .collect();
    check(&image, &sheet, &refs);
}

/// A keyed material shared by entities with their own frames and overrides: the overrides
/// apply to the layer the keys give.
#[test]
fn overrides_apply_after_keys() {
    let keys = common::front_back(KeySource::LightInView);
    let keyed = KeyedBadf::new(common::base(), keys.clone()).unwrap();
    let sets = sets();
    let angles = [0.0, PI, PI / 2.0, 2.2];
    let sheet = SwatchSheet::for_count(angles.len(), 64);
    let mut app = Headless::quiet();
    let shared = app.world_mut().resource_mut::<Assets<BadfMaterial>>().add(
        BadfMaterial::new(common::base())
            .unwrap()
            .with_keys(keys)
            .unwrap(),
    );
    let scene = sheet.spawn_handles(app.world_mut(), vec![shared; angles.len()]);
    for ((entity, a), o) in scene.swatches.iter().zip(angles).zip(&sets) {
        app.world_mut().entity_mut(*entity).insert((
            IlluminationFrameSource::World(Quat::from_rotation_y(a as f32)),
            o.clone(),
        ));
    }
    let image = app.capture(&scene.target).unwrap();
    let refs: Vec<(Badf, EvalContext)> = angles
        .iter()
        .zip(&sets)
        .map(|(a, o)| {
            let ctx = EvalContext {
                frame: IlluminationFrame::world(Quat::from_rotation_y(*a as f32).as_dquat()),
                ..Default::default()
            };
            let omega = bevy_badf::keys::key_direction(
                KeySource::LightInView,
                DVec3::Z,
                &ctx,
                bevy::math::DQuat::IDENTITY,
            );
            (keyed.at(omega).with_overrides(&o.layers), ctx)
        })
        .collect();
    check(&image, &sheet, &refs);
}
