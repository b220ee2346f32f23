//! Soak: every parameter of a keyed, shape-aware BADF, its illumination frame and the camera
//! animated for many frames headless. No pixel leaves the reference, κ stays finite, GPU
//! resources (pipelines, images, buffers, render-world entities) stop growing after warm-up.
//! The time per 100-frame block is printed, not asserted: it depends on the machine and on
//! what else runs beside the test (the suite runs two tests at a time); leaks show in the
//! counts, which do not.
//!
//! CI runs a smoke version (`BADF_SOAK_FRAMES`, default 600); the full soak is
//! `BADF_SOAK_FRAMES=10000 cargo test --release --all-features --test suite soak:: -- --nocapture`.

use crate::common;

use std::time::Instant;

use bevy::math::{DQuat, DVec3};
use bevy::prelude::*;
use bevy::render::RenderApp;
use bevy::render::render_resource::PipelineCache;
use bevy_badf::curvature::{CurvatureAov, CurvatureSettings};
use bevy_badf::headless::{Headless, SwatchSheet};
use bevy_badf::material::BadfMaterial;
use bevy_badf::model::*;

const CELL: u32 = 32;

/// The BADF at animation time `t` (seconds of a 60 Hz clock): every layer parameter moves
/// through its whole valid range, including the ends.
fn animated(t: f64) -> Badf {
    let wave = |f: f64, p: f64| 0.5 + 0.5 * (t * f + p).sin();
    let layer = |i: usize, shading, blend| {
        let k = i as f64;
        let tau = std::f64::consts::PI * wave(0.7, k);
        let f = tau + (std::f64::consts::PI - tau) * wave(1.1, k + 1.0);
        let c = f + (std::f64::consts::PI - f) * wave(0.9, k + 2.0);
        Layer::new(
            DVec3::new((t * 0.5 + k).cos(), (t * 0.3).sin(), (t * 0.5 + k).sin()),
            shading,
            Profile::new(tau, f, c).expect("sorted"),
            Rgba::new(
                wave(0.4, k),
                wave(0.5, k + 1.0),
                wave(0.6, k + 2.0),
                wave(0.3, k),
            ),
            blend,
        )
        .expect("valid layer")
        .with_shape(Shape {
            slope: 10f64.powf(4.0 * wave(0.2, k) - 2.0),
            offset: std::f64::consts::PI * (2.0 * wave(0.35, k) - 1.0),
            convex: Rgba::rgb(wave(0.25, k), 0.8, 0.3),
            concave: Rgba::rgb(0.1, wave(0.45, k), 0.6),
        })
    };
    Badf::new(
        Rgba::rgb(wave(0.1, 0.0), 0.1, 0.15),
        vec![
            layer(0, ShadingType::Diffuse, Blend::Alpha),
            layer(1, ShadingType::Specular, Blend::Add),
            layer(2, ShadingType::Screen, Blend::Multiply),
            layer(3, ShadingType::Diffuse, Blend::Subtract),
        ],
    )
    .expect("valid BADF")
}

/// Counts of what could leak: pipelines, GPU images, spawned render-world entities, main-world
/// assets.
fn resources(h: &mut Headless) -> [usize; 4] {
    let render = h.app_mut().sub_app_mut(RenderApp).world_mut();
    let pipelines = render.resource::<PipelineCache>().pipelines().count();
    let images = render
        .resource::<bevy::render::render_asset::RenderAssets<bevy::render::texture::GpuImage>>()
        .iter()
        .count();
    let entities = render.entities().count_spawned() as usize;
    let world = h.world_mut();
    let assets =
        world.resource::<Assets<Image>>().len() + world.resource::<Assets<BadfMaterial>>().len();
    [pipelines, images, entities, assets]
}

#[test]
fn animating_everything_for_many_frames_stays_correct_and_bounded() {
    let frames: u32 = std::env::var("BADF_SOAK_FRAMES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(600);
    let sheet = SwatchSheet::single(CELL);
    let mut h = Headless::quiet();
    // Front and back keys; the back key sets layer 0's whole profile, so it stays valid
    // whatever the animated base profile is.
    let keys = Keys {
        keys: vec![
            Key {
                direction: DVec3::Z,
                layers: vec![],
            },
            Key {
                direction: -DVec3::Z,
                layers: vec![
                    LayerKey {
                        offset: Some(0.2),
                        fall_off: Some(0.6),
                        cut_off: Some(2.5),
                        slope: Some(4.0),
                        ..Default::default()
                    },
                    LayerKey {
                        color: Some(Rgba::rgb(0.2, 0.3, 0.9)),
                        ..Default::default()
                    },
                ],
            },
        ],
        ..Default::default()
    };
    let material = BadfMaterial::new(animated(0.0))
        .unwrap()
        .with_keys(keys.clone())
        .unwrap();
    let scene = sheet.spawn(h.world_mut(), vec![material]);
    // The permutation sheets' 128 sectors: the soak is about frames, not vertices (the
    // comparisons' r = 0.9 and 6e-3 rad allow it, as theirs do).
    common::use_coarse_sphere(&mut h, &scene);
    let world = h.world_mut();
    let aov = CurvatureAov::new(&mut world.resource_mut::<Assets<Image>>(), CELL, CELL);
    world
        .entity_mut(scene.camera)
        .insert((aov.clone(), CurvatureSettings::default()));
    h.settle(4).unwrap();
    let handle = scene.materials[0].clone();
    let mut warm = None;
    let mut block_ms: Vec<f64> = Vec::new();
    let mut block = Instant::now();
    let (mut checks, mut worst) = (0, 0.0f64);
    for frame in 0..frames {
        let t = frame as f64 / 60.0;
        {
            let world = h.world_mut();
            {
                let mut materials = world.resource_mut::<Assets<BadfMaterial>>();
                let mut m = materials.get_mut(&handle).unwrap();
                m.badf = animated(t);
                m.frame = IlluminationFrame::world(DQuat::from_rotation_y(t * 0.8));
                // The key layers' values move too (their directions stay: no re-solve).
                m.keys.keys[1].layers[0].fall_off = Some(0.3 + 0.7 * (t * 0.5).sin().abs());
            }
            // The camera orbits the swatch and rolls (orthographic: the sphere still fills it).
            let orbit = Quat::from_rotation_y((t * 0.4) as f32)
                * Quat::from_rotation_x((t * 0.25).sin() as f32);
            let mut camera = world.get_mut::<Transform>(scene.camera).unwrap();
            *camera = Transform::from_rotation(orbit * Quat::from_rotation_z((t * 0.3) as f32))
                .with_translation(orbit * Vec3::new(0.0, 0.0, 5.0));
        }
        h.update();
        if frame == 100 {
            warm = Some(resources(&mut h));
        }
        if (frame + 1) % 100 == 0 {
            block_ms.push(block.elapsed().as_secs_f64() * 10.0);
            block = Instant::now();
        }
        // Every 150 frames: the picture against the reference at the measured κ.
        if frame % 150 == 75 {
            let image = h.capture_next(&scene.target).unwrap();
            let kappa = h.read_f32(&aov.curvature).unwrap();
            assert!(
                kappa.iter().all(|k| k.is_finite()),
                "frame {frame}: non-finite κ"
            );
            let world = h.world_mut();
            let m = world
                .resource::<Assets<BadfMaterial>>()
                .get(&handle)
                .unwrap()
                .clone();
            let camera = world
                .get::<Transform>(scene.camera)
                .unwrap()
                .rotation
                .as_dquat();
            let ctx = EvalContext {
                frame: m.frame,
                world_from_view: camera,
            };
            let keyed = bevy_badf::keys::KeyedBadf::new(m.badf.clone(), m.keys.clone()).unwrap();
            let omega = bevy_badf::keys::key_direction(
                m.keys.source,
                camera * DVec3::Z,
                &ctx,
                bevy::math::DQuat::IDENTITY,
            );
            let reference = keyed.at(omega);
            let cmp = common::compare_sheet_with_curvature(
                &image,
                &sheet,
                0.9,
                6e-3,
                2.0 / 255.0,
                &kappa,
                |_| Some((reference.clone(), ctx)),
            )
            .unwrap_or_else(|e| panic!("frame {frame}: {e}"));
            cmp.assert_clean(sheet.interior_pixels(0.9));
            worst = worst.max(cmp.max_err);
            checks += 1;
        }
    }
    let end = resources(&mut h);
    println!(
        "soak: {frames} frames, {checks} checks against the reference (max error {worst:.3}/255); \
         [pipelines, GPU images, render entities, assets] after warm-up {warm:?}, at the end {end:?}; \
         ms per frame per 100-frame block: {block_ms:.1?}"
    );
    if let Some(warm) = warm {
        assert_eq!(warm, end, "GPU or asset resources grew after warm-up");
    }
}
