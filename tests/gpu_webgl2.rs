//! The GPU tests under WebGL2-class limits (`Headless::quiet_webgl2`: Bevy's WebGL2 settings
//! priority — no storage buffers or textures, no compute shaders — on the same Vulkan device):
//! a subset of the shader permutations (every shading set with all four blends, keyed per draw
//! and per pixel, with and without shape features; the lit ones without keys or shape) and every
//! shipped preset render like the f64 reference, ≤ 2/255, at the κ the curvature pass measured.
//! Without compute the pass is a fragment shader (`CurvatureSupport::Fragment`); its κ is the
//! compute pass's, pixel for pixel.

mod common;

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_badf::curvature::{CURVATURE_TEXTURE, CurvatureSettings, CurvatureSupport};
use bevy_badf::headless::{Headless, SwatchSheet, Tolerance, compare_lit};
use bevy_badf::material::{BadfMaterial, BadfPipelineKey as K};
use bevy_badf::model::*;

const TOL: f64 = 2.0 / 255.0;

/// The app runs under the limits it claims, with the fragment-shader curvature pass.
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
        CurvatureSupport::Fragment
    );
    app
}

/// Renders `scene` with the curvature pass at `settings` and returns the image and κ (the
/// fragment pass's κ texture, read back and cut to the sheet: it is rounded up in size).
fn capture_with_kappa(
    app: &mut Headless,
    sheet: &SwatchSheet,
    scene: &bevy_badf::headless::SwatchScene,
    settings: CurvatureSettings,
) -> (Image, Vec<f32>) {
    app.world_mut().entity_mut(scene.camera).insert(settings);
    let image = app.capture(&scene.target).unwrap();
    let full = app.read_f32(&CURVATURE_TEXTURE).unwrap();
    let width = app
        .world()
        .resource::<Assets<Image>>()
        .get(&CURVATURE_TEXTURE)
        .unwrap()
        .width() as usize;
    let (w, h) = sheet.size();
    let kappa: Vec<f32> = (0..h as usize)
        .flat_map(|y| full[y * width..y * width + w as usize].to_vec())
        .collect();
    (image, kappa)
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
    let (materials, references): (Vec<_>, Vec<_>) = examples
        .iter()
        .map(|(b, f, k)| common::swatch_case(b, *f, k))
        .unzip();
    let scene = sheet.spawn(app.world_mut(), materials);
    let lights = common::lights::light_the_lit_permutations(&mut app, &sheet, &keys);
    // κ = 2 · rows per viewport height on these swatches; scaled to ~1, where λ varies.
    let settings = CurvatureSettings {
        scale: 0.5 / sheet.rows as f32,
        ..Default::default()
    };
    let (image, kappa) = capture_with_kappa(&mut app, &sheet, &scene, settings);
    let tolerance = Tolerance {
        max_r: 0.9,
        delta: 6e-3,
        color: TOL,
    };
    let shaped_pixels = kappa.iter().filter(|k| k.abs() > 0.5).count();
    assert!(
        shaped_pixels > 10_000,
        "κ barely written: {shaped_pixels} pixels"
    );
    let cmp = compare_lit(
        &image,
        &sheet,
        tolerance,
        &kappa,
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
    // κ as on a full-frame sphere (2 per viewport height), whatever the sheet's rows.
    let settings = CurvatureSettings {
        scale: 1.0 / sheet.rows as f32,
        ..Default::default()
    };
    let (image, kappa) = capture_with_kappa(&mut app, &sheet, &scene, settings);
    let cmp = common::compare_sheet_with_curvature(&image, &sheet, 0.95, 3e-3, TOL, &kappa, |i| {
        refs.get(i as usize).cloned()
    })
    .unwrap();
    println!(
        "webgl2 presets: {} swatches ({} keyed, {} shaped), {} pixels, max error {:.3}/255",
        presets.len(),
        presets.iter().filter(|(_, p)| !p.keys.is_empty()).count(),
        presets.iter().filter(|(_, p)| p.badf.uses_shape()).count(),
        cmp.pixels,
        cmp.max_err
    );
    cmp.assert_clean(presets.len() * sheet.interior_pixels(0.95));
}

/// The fragment-shader pass measures the compute pass's κ: the same sheet of shaped swatches
/// (a 7×7 and a 3×3 window) under both, κ compared pixel by pixel over every pixel either
/// wrote.
#[test]
fn fragment_pass_measures_the_compute_pass_kappa() {
    let shaped = Badf::new(
        Rgba::rgb(0.1, 0.1, 0.1),
        vec![
            Layer::new(
                DVec3::Z,
                ShadingType::Diffuse,
                Profile::HALF_LAMBERT,
                Rgba::rgb(0.8, 0.6, 0.4),
                Blend::Add,
            )
            .unwrap()
            .with_shape(Shape {
                slope: 1.0,
                offset: 0.3,
                convex: Rgba::rgb(1.0, 0.9, 0.7),
                concave: Rgba::rgb(0.2, 0.2, 0.5),
            }),
        ],
    )
    .unwrap();
    for radius in [3, 1] {
        let sheet = SwatchSheet::for_count(4, 48);
        let settings = CurvatureSettings {
            scale: 0.5 / sheet.rows as f32,
            radius,
            ..Default::default()
        };
        let materials = || vec![BadfMaterial::new(shaped.clone()).unwrap(); 4];
        let mut compute = Headless::quiet();
        let scene = sheet.spawn(compute.world_mut(), materials());
        let (_, reference) = common::capture_with_curvature(&mut compute, &sheet, &scene, settings);
        let mut fragment = webgl2_app();
        let scene = sheet.spawn(fragment.world_mut(), materials());
        let (_, kappa) = capture_with_kappa(&mut fragment, &sheet, &scene, settings);
        assert_eq!(kappa.len(), reference.len());
        let mut compared = 0;
        let mut max_diff = 0f32;
        for (a, b) in kappa.iter().zip(&reference) {
            if *a != 0.0 || *b != 0.0 {
                compared += 1;
                max_diff = max_diff.max((a - b).abs());
            }
        }
        println!("radius {radius}: {compared} pixels, max |κ_fragment − κ_compute| {max_diff:.2e}");
        assert!(
            compared >= 4 * sheet.interior_pixels(0.9),
            "{compared} pixels"
        );
        assert!(max_diff <= 1e-4, "radius {radius}: κ differs by {max_diff}");
    }
}
