//! The GPU tests under WebGL2-class limits (`Headless::quiet_webgl2`: Bevy's WebGL2 settings
//! priority — no storage buffers or textures, no compute shaders — on the same Vulkan device):
//! a subset of the shader permutations (every shading set with all four blends, keyed per draw
//! and per pixel, with and without shape features; the lit ones without keys or shape) and every
//! shipped preset render like the f64 reference, ≤ 2/255, at the κ the curvature pass measured.
//! Without compute the pass is a fragment shader (`CurvatureSupport::Fragment`); its κ is the
//! compute pass's, pixel for pixel. Every app in this binary runs under WebGL2 limits: Bevy
//! decides once per process whether storage buffers exist, so the compute side of the κ
//! comparison runs in a child process.
//!
//! With the `gl` feature the same tests also run on wgpu's GL back end
//! (`the_webgl2_tests_pass_on_the_gl_back_end`: a child process each, `WGPU_BACKEND=gl`), where
//! naga's GLSL output and the GL driver compile every shader, and κ is a half float
//! (`CurvatureSupport::FragmentHalf`: `R32Float` is not renderable there).

#[path = "suite/common/mod.rs"]
mod common;

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_badf::curvature::{CURVATURE_TEXTURE, CurvatureSettings, CurvatureSupport};
use bevy_badf::headless::{Headless, SwatchSheet};
use bevy_badf::material::{BadfMaterial, BadfPipelineKey as K};
use bevy_badf::model::*;

/// Whether this process was started on wgpu's GL back end by
/// `the_webgl2_tests_pass_on_the_gl_back_end`.
fn on_gl() -> bool {
    std::env::var("BADF_EXPECT_BACKEND").as_deref() == Ok("gl")
}

/// The app runs under the limits it claims, with the fragment-shader curvature pass (into a
/// half-float κ on GL, where `R32Float` is not renderable), on the back end it was asked for: GL in a child of `the_webgl2_tests_pass_on_the_gl_back_end`
/// (not a fallback), else the platform's own back end — with GL compiled in, Bevy still picks
/// the Vulkan (Metal, DX12) device.
fn webgl2_app() -> Headless {
    let mut app = Headless::quiet_webgl2();
    // The clock at 0 s: a Time-keyed preset draws its first key, as its reference.
    app.pause_clock();
    app.settle(1).unwrap();
    let render = app.app_mut().sub_app(bevy::render::RenderApp).world();
    let limits = render
        .resource::<bevy::render::renderer::RenderDevice>()
        .limits();
    let info: wgpu_types::AdapterInfo =
        (***render.resource::<bevy::render::renderer::RenderAdapterInfo>()).clone();
    assert_eq!(limits.max_storage_buffers_per_shader_stage, 0);
    assert_eq!(limits.max_compute_workgroups_per_dimension, 0);
    let support = if on_gl() {
        assert_eq!(info.backend, wgpu_types::Backend::Gl, "{info:?}");
        CurvatureSupport::FragmentHalf
    } else {
        assert_ne!(info.backend, wgpu_types::Backend::Gl, "{info:?}");
        CurvatureSupport::Fragment
    };
    println!(
        "on {:?}: {} ({:?}), {} {}",
        info.backend, info.name, info.device_type, info.driver, info.driver_info
    );
    assert_eq!(*app.world().resource::<CurvatureSupport>(), support);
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
    let (w, h) = sheet.size();
    let full = app.read_f32(&CURVATURE_TEXTURE).unwrap();
    let width = app
        .world()
        .resource::<Assets<Image>>()
        .get(&CURVATURE_TEXTURE)
        .unwrap()
        .width() as usize;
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
    let depth = keys.iter().filter(|k| k.contains(K::KEYS_DEPTH)).count();
    assert_eq!((keys.len(), keyed, per_pixel, depth), (163, 74, 40, 20));
    let mut app = webgl2_app();
    let mut shaped_pixels = 0;
    let done = common::permutation_sheet::PermutationSheet::render_in_batches(
        &mut app,
        &keys,
        |app, p| capture_with_kappa(app, &p.sheet, &p.scene, p.curvature()),
        |kappa| shaped_pixels += kappa.iter().filter(|k| k.abs() > 0.5).count(),
    );
    assert!(
        shaped_pixels > 10_000,
        "κ barely written: {shaped_pixels} pixels"
    );
    println!(
        "webgl2 permutations: {} rendered in {} sheets ({keyed} keyed, {per_pixel} per pixel), {} pixels compared, max error {:.3}/255",
        done.permutations, done.batches, done.pixels, done.max_err
    );
}

#[test]
fn presets_render_like_the_reference_under_webgl2_limits() {
    let presets = common::presets::library();
    let (materials, refs) = common::presets::materials_and_references(&presets);
    let sheet = SwatchSheet::for_count(presets.len(), 64);
    let mut app = webgl2_app();
    let scene = common::presets::spawn_on_tangent_spheres(&mut app, &sheet, materials);
    // κ as on a full-frame sphere (2 per viewport height), whatever the sheet's rows.
    let settings = CurvatureSettings {
        scale: 1.0 / sheet.rows as f32,
        ..Default::default()
    };
    let (image, kappa) = capture_with_kappa(&mut app, &sheet, &scene, settings);
    let cmp = common::presets::compare(&image, &sheet, &kappa, &refs);
    println!(
        "webgl2 presets: {} swatches ({} keyed, {} shaped, {} warped), {} pixels, max error {:.3}/255",
        presets.len(),
        presets.iter().filter(|(_, p)| !p.keys.is_empty()).count(),
        presets.iter().filter(|(_, p)| p.badf.uses_shape()).count(),
        presets.iter().filter(|(_, p)| p.badf.uses_warp()).count(),
        cmp.pixels,
        cmp.max_err
    );
    cmp.assert_clean(presets.len() * sheet.interior_pixels(0.95));
}

/// A BADF with shape features, for the κ comparison.
fn shaped() -> Badf {
    Badf::new(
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
    .unwrap()
}

/// The κ comparison's sheet and pass settings at `radius`.
fn kappa_case(radius: u32) -> (SwatchSheet, CurvatureSettings) {
    let sheet = SwatchSheet::for_count(4, 48);
    let settings = CurvatureSettings {
        scale: 0.5 / sheet.rows as f32,
        radius,
        ..Default::default()
    };
    (sheet, settings)
}

/// The compute side of [`fragment_pass_measures_the_compute_pass_kappa`], run by it in a
/// process of its own: Bevy decides once per process whether storage buffers exist
/// (`bevy_render::storage_buffers_are_unsupported`), so an app with the default limits and one
/// under WebGL2 limits cannot share a process. Writes κ (little-endian f32) to
/// `$BADF_KAPPA_OUT` at radius `$BADF_KAPPA_RADIUS`.
#[test]
#[ignore = "run by fragment_pass_measures_the_compute_pass_kappa in its own process"]
fn compute_pass_kappa_for_the_fragment_test() {
    let out = std::env::var("BADF_KAPPA_OUT").expect("BADF_KAPPA_OUT");
    let radius = std::env::var("BADF_KAPPA_RADIUS").unwrap().parse().unwrap();
    let (sheet, settings) = kappa_case(radius);
    let mut app = Headless::quiet();
    let scene = sheet.spawn(
        app.world_mut(),
        vec![BadfMaterial::new(shaped()).unwrap(); 4],
    );
    let (_, kappa) = common::capture_with_curvature(&mut app, &sheet, &scene, settings);
    let bytes: Vec<u8> = kappa.iter().flat_map(|k| k.to_le_bytes()).collect();
    std::fs::write(out, bytes).unwrap();
}

/// The fragment-shader pass measures the compute pass's κ: the same sheet of shaped swatches
/// (a 7×7 and a 3×3 window) under both — the compute pass in a process of its own — κ compared
/// pixel by pixel over every pixel either wrote.
#[test]
fn fragment_pass_measures_the_compute_pass_kappa() {
    for radius in [3u32, 1] {
        let out = std::env::temp_dir().join(format!(
            "bevy_badf_kappa_{}_{radius}.f32",
            std::process::id()
        ));
        let status = std::process::Command::new(std::env::current_exe().unwrap())
            .args([
                "--exact",
                "compute_pass_kappa_for_the_fragment_test",
                "--ignored",
                "--test-threads=1",
            ])
            .env_remove("WGPU_BACKEND")
            .env_remove("BADF_EXPECT_BACKEND")
            .env("BADF_KAPPA_OUT", &out)
            .env("BADF_KAPPA_RADIUS", radius.to_string())
            .status()
            .unwrap();
        assert!(status.success(), "the compute side failed: {status}");
        let bytes = std::fs::read(&out).unwrap();
        std::fs::remove_file(&out).ok();
        let reference: Vec<f32> = bytes
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        let (sheet, settings) = kappa_case(radius);
        let mut app = webgl2_app();
        let scene = sheet.spawn(
            app.world_mut(),
            vec![BadfMaterial::new(shaped()).unwrap(); 4],
        );
        let (_, kappa) = capture_with_kappa(&mut app, &sheet, &scene, settings);
        assert_eq!(kappa.len(), reference.len());
        // A half-float κ (GL) is the f32 one to 11 significant bits: within one step of a
        // half, 2⁻¹⁰ |κ| (llvmpipe truncates towards zero, so not half a step).
        let rounding = if on_gl() { 2f32.powi(-10) } else { 0.0 };
        let mut compared = 0;
        let mut max_diff = 0f32;
        let mut worst = 0f32;
        for (a, b) in kappa.iter().zip(&reference) {
            if *a != 0.0 || *b != 0.0 {
                compared += 1;
                let diff = (a - b).abs();
                max_diff = max_diff.max(diff);
                worst = worst.max(diff / (1e-4 + rounding * b.abs()));
            }
        }
        println!(
            "radius {radius}: {compared} pixels, max |κ_fragment − κ_compute| {max_diff:.2e} \
             ({worst:.2} of the bound 1e-4 + {rounding:.2e} |κ|)"
        );
        assert!(
            compared >= 4 * sheet.interior_pixels(0.9),
            "{compared} pixels"
        );
        assert!(
            worst <= 1.0,
            "radius {radius}: κ differs by {max_diff} ({worst} of the bound)"
        );
    }
}

/// Layer overrides and an own frame under WebGL2 limits (the mesh uniforms, and so each
/// draw's `MeshTag`, are a uniform buffer there): one material, three entities, each against
/// the reference with its overrides.
#[test]
fn layer_overrides_render_like_the_reference_under_webgl2_limits() {
    use bevy_badf::frame::IlluminationFrameSource;
    use bevy_badf::overrides::BadfLayerOverrides;
    let look = common::base();
    let sets = [
        BadfLayerOverrides::default(),
        BadfLayerOverrides::layer(
            0,
            LayerOverride {
                color: DVec3::new(0.4, 1.0, 2.0),
                alpha: 0.6,
                offset: 0.5,
            },
        ),
        BadfLayerOverrides::layer(
            0,
            LayerOverride {
                offset: -0.4,
                ..LayerOverride::IDENTITY
            },
        ),
    ];
    let sheet = SwatchSheet::for_count(sets.len(), 64);
    let mut app = webgl2_app();
    let shared = app
        .world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .add(BadfMaterial::new(look.clone()).unwrap());
    let scene = sheet.spawn_handles(app.world_mut(), vec![shared; sets.len()]);
    for (e, o) in scene.swatches.iter().zip(&sets) {
        app.world_mut().entity_mut(*e).insert(o.clone());
    }
    let q = Quat::from_rotation_y(0.8);
    app.world_mut()
        .entity_mut(scene.swatches[2])
        .insert(IlluminationFrameSource::World(q));
    let image = app.capture(&scene.target).unwrap();
    let refs: Vec<(Badf, EvalContext)> = sets
        .iter()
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
            (look.with_overrides(&o.layers), ctx)
        })
        .collect();
    assert_eq!(refs.len(), sets.len());
    common::check_sheet("webgl2 overrides", &image, &sheet, &refs);
}

/// The tests above on wgpu's GL back end (`WGPU_BACKEND=gl`: Mesa's GL driver through EGL's
/// surfaceless platform on a headless machine), each in a process of its own. Every app checks
/// that it runs on GL (`webgl2_app`), not on a fallback, and each child's output — every
/// comparison's pixel count and largest error — is printed. The κ test compares GL's
/// half-float fragment pass with the compute pass on the default back end (its child does not
/// inherit `WGPU_BACKEND`).
#[cfg(feature = "gl")]
#[test]
fn the_webgl2_tests_pass_on_the_gl_back_end() {
    let tests = [
        "permutations_render_like_the_reference_under_webgl2_limits",
        "presets_render_like_the_reference_under_webgl2_limits",
        "fragment_pass_measures_the_compute_pass_kappa",
        "layer_overrides_render_like_the_reference_under_webgl2_limits",
    ];
    for test in tests {
        let out = std::process::Command::new(std::env::current_exe().unwrap())
            .args(["--exact", test, "--test-threads=1", "--nocapture"])
            .env("WGPU_BACKEND", "gl")
            .env("BADF_EXPECT_BACKEND", "gl")
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout);
        let stderr = String::from_utf8_lossy(&out.stderr);
        println!("--- {test} on GL ---\n{stdout}");
        assert!(
            out.status.success(),
            "{test} on GL failed:\n{stdout}\n{stderr}"
        );
        assert!(
            stdout.contains("on Gl: "),
            "{test} did not run on GL:\n{stdout}"
        );
        assert!(stdout.contains("1 passed"), "{test} was not run:\n{stdout}");
    }
}
