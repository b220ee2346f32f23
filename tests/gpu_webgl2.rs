//! The GPU tests under WebGL2-class limits (`Headless::quiet_webgl2`: Bevy's WebGL2 settings
//! priority — no storage buffers or textures, no compute shaders — on the same Vulkan device):
//! a subset of the shader permutations (every shading set with all four blends, keyed per draw
//! and per pixel, with and without shape features; the lit ones without keys or shape) and every
//! shipped preset render like the f64 reference, ≤ 2/255. Without compute there is no curvature
//! pass: shape features see κ = 0, and so does the reference.

mod common;

use bevy::math::DVec3;
use bevy_badf::curvature::CurvatureSupport;
use bevy_badf::headless::{Headless, SwatchSheet, Tolerance, compare_lit};
use bevy_badf::material::{BadfMaterial, BadfPipelineKey as K};
use bevy_badf::model::*;

const TOL: f64 = 2.0 / 255.0;

/// The app runs under the limits it claims, and has no curvature pass.
fn webgl2_app() -> Headless {
    let mut app = Headless::quiet_webgl2();
    app.settle(1).unwrap();
    let limits = app
        .app_mut()
        .sub_app(bevy::render::RenderApp)
        .world()
        .resource::<bevy::render::renderer::RenderDevice>()
        .limits();
    assert_eq!(limits.max_storage_buffers_per_shader_stage, 0);
    assert_eq!(limits.max_compute_workgroups_per_dimension, 0);
    assert_eq!(
        *app.world().resource::<CurvatureSupport>(),
        CurvatureSupport::Flat
    );
    app
}

#[test]
fn permutations_render_like_the_reference_under_webgl2_limits() {
    let all_blends = K::BLEND_ADD | K::BLEND_MULTIPLY | K::BLEND_SUBTRACT | K::BLEND_ALPHA;
    let lit = K::SUN | K::CHANNELS | K::PER_LIGHT;
    let keys: Vec<K> = K::permutations()
        .into_iter()
        .filter(|k| {
            k.is_empty()
                || (k.contains(all_blends) && !k.intersects(lit))
                || (k.intersects(lit) && !k.intersects(K::KEYS | K::SHAPE))
        })
        .collect();
    let keyed = keys.iter().filter(|k| k.contains(K::KEYS)).count();
    let per_pixel = keys
        .iter()
        .filter(|k| k.contains(K::KEYS_PER_PIXEL))
        .count();
    assert_eq!((keys.len(), keyed, per_pixel), (93, 40, 20));
    let examples: Vec<(Badf, IlluminationFrame, Keys)> = keys
        .iter()
        .map(|k| common::permutations::example(*k))
        .collect();
    let sheet = SwatchSheet::for_count(keys.len(), 32);
    let mut app = webgl2_app();
    let materials = examples
        .iter()
        .map(|(b, f, k)| {
            BadfMaterial::new(b.clone())
                .unwrap()
                .with_frame(*f)
                .with_keys(k.clone())
                .unwrap()
        })
        .collect();
    let scene = sheet.spawn(app.world_mut(), materials);
    let lights = common::lights::light_the_lit_permutations(&mut app, &sheet, &keys);
    let image = app.capture(&scene.target).unwrap();
    let references: Vec<(Badf, EvalContext)> = examples
        .iter()
        .map(|(b, f, k)| {
            let ctx = EvalContext {
                frame: *f,
                ..Default::default()
            };
            if k.is_empty() {
                (b.clone(), ctx)
            } else {
                let keyed = bevy_badf::keys::KeyedBadf::new(b.clone(), k.clone()).unwrap();
                let omega =
                    bevy_badf::keys::key_direction(k.source, DVec3::Z, &ctx, Default::default());
                (keyed.at(omega), ctx)
            }
        })
        .collect();
    let tolerance = Tolerance {
        max_r: 0.9,
        delta: 6e-3,
        color: TOL,
    };
    // κ = 0 everywhere (no pass): an empty κ image.
    let cmp = compare_lit(
        &image,
        &sheet,
        tolerance,
        &[],
        |_, _| true,
        Some(&lights),
        |i| references.get(i as usize).cloned(),
    )
    .unwrap();
    println!(
        "webgl2 permutations: {} rendered ({keyed} keyed, {per_pixel} per pixel), {} pixels compared, max error {:.3}/255",
        keys.len(),
        cmp.pixels,
        cmp.max_err
    );
    cmp.assert_clean(keys.len() * sheet.interior_pixels(0.9));
}

#[test]
fn presets_render_like_the_reference_under_webgl2_limits() {
    let presets = common::presets::library();
    let (materials, refs) = common::presets::materials_and_references(&presets);
    let sheet = SwatchSheet::for_count(presets.len(), 64);
    let mut app = webgl2_app();
    let scene = sheet.spawn(app.world_mut(), materials);
    let image = app.capture(&scene.target).unwrap();
    let cmp = common::compare_sheet_with_curvature(&image, &sheet, 0.95, 3e-3, TOL, &[], |i| {
        refs.get(i as usize).cloned()
    })
    .unwrap();
    println!(
        "webgl2 presets: {} swatches ({} keyed, {} shaped at κ = 0), {} pixels, max error {:.3}/255",
        presets.len(),
        presets.iter().filter(|(_, p)| !p.keys.is_empty()).count(),
        presets.iter().filter(|(_, p)| p.badf.uses_shape()).count(),
        cmp.pixels,
        cmp.max_err
    );
    cmp.assert_clean(presets.len() * sheet.interior_pixels(0.95));
}
