//! Shape-aware layers on lavapipe: the rendered colour against the f64 reference evaluated at
//! the κ the curvature pass produced, per pixel; and the pass in scenes with several cameras,
//! render layers and a resized target.

use crate::common;

use core::f64::consts::PI;

use bevy::camera::RenderTarget;
use bevy::camera::visibility::RenderLayers;
use bevy::prelude::*;
use bevy_badf::curvature::{CurvatureAov, CurvaturePass, CurvatureSettings, CurvatureTexture};
use bevy_badf::headless::{Headless, SwatchSheet, target_image};
use bevy_badf::material::BadfMaterial;
use bevy_badf::model::*;

const TOL: f64 = 2.0 / 255.0;

fn shape(slope: f64, offset: f64, convex: Rgba, concave: Rgba) -> Shape {
    Shape {
        slope,
        offset,
        convex,
        concave,
    }
}

/// Shape-aware BADFs: colour only, warp only, both, each shading type and blend, and the
/// extremes (slope 0 and MAX_SLOPE, offset ±π, step profiles warped).
fn cases() -> Vec<Badf> {
    let key = bevy::math::DVec3::new(-0.5, 0.6, 0.62);
    let bg = Rgba::rgb(0.1, 0.12, 0.2);
    let warm = Rgba::rgb(1.0, 0.8, 0.5);
    let cool = Rgba::rgb(0.2, 0.3, 0.7);
    let layer = |shading, profile: Profile, blend, s: Shape| {
        Layer::new(key, shading, profile, Rgba::WHITE, blend)
            .unwrap()
            .with_shape(s)
    };
    let p = |t, f, c| Profile::new(t, f, c).unwrap();
    let one = |l: Layer| Badf::new(bg, vec![l]).unwrap();
    vec![
        one(layer(
            ShadingType::Diffuse,
            Profile::HALF_LAMBERT,
            Blend::Add,
            shape(1.0, 0.0, warm, cool),
        )),
        one(layer(
            ShadingType::Diffuse,
            p(0.9, 0.9, 0.9),
            Blend::Alpha,
            shape(1.0, 0.6, warm, warm),
        )),
        one(layer(
            ShadingType::Diffuse,
            Profile::LAMBERT,
            Blend::Alpha,
            shape(0.7, 0.5, warm, cool),
        )),
        one(layer(
            ShadingType::Specular,
            p(0.0, 0.2, 0.6),
            Blend::Add,
            shape(2.0, 0.4, warm, cool),
        )),
        one(layer(
            ShadingType::Screen,
            p(1.2, 1.3, 1.5),
            Blend::Multiply,
            shape(1.0, -0.5, cool, warm),
        )),
        one(layer(
            ShadingType::Diffuse,
            p(0.5, 1.0, 1.5),
            Blend::Subtract,
            shape(0.0, PI, warm, cool),
        )),
        one(layer(
            ShadingType::Diffuse,
            p(0.3, 0.3, 0.3),
            Blend::Alpha,
            shape(MAX_SLOPE, -PI, warm, cool),
        )),
        Badf::new(
            bg,
            vec![
                Layer::fill(Rgba::rgb(0.05, 0.05, 0.05)),
                layer(
                    ShadingType::Specular,
                    p(0.0, 0.3, 0.8),
                    Blend::Add,
                    shape(1.5, 0.8, Rgba::WHITE, Rgba::BLACK),
                ),
            ],
        )
        .unwrap(),
    ]
}

/// Renders `cases` on a sheet whose camera has `settings`; compares with the reference at the
/// read-back κ. Returns (max error in 1/255, κ range seen).
fn render_and_compare(settings: CurvatureSettings) -> (f64, f32, f32) {
    let cases = cases();
    let sheet = SwatchSheet::for_count(cases.len(), 96);
    let mut h = Headless::quiet();
    let materials = cases
        .iter()
        .map(|b| BadfMaterial::new(b.clone()).unwrap())
        .collect();
    let scene = sheet.spawn(h.world_mut(), materials);
    let (image, kappa) = common::capture_with_curvature(&mut h, &sheet, &scene, settings);
    let cmp = common::compare_sheet_with_curvature(&image, &sheet, 0.9, 6e-3, TOL, &kappa, |i| {
        cases
            .get(i as usize)
            .map(|b| (b.clone(), EvalContext::default()))
    })
    .unwrap();
    cmp.assert_clean(cases.len() * sheet.interior_pixels(0.9));
    let lo = kappa.iter().copied().fold(f32::MAX, f32::min);
    let hi = kappa.iter().copied().fold(f32::MIN, f32::max);
    (cmp.max_err, lo, hi)
}

#[test]
fn shape_aware_layers_match_the_reference_at_the_measured_curvature() {
    // Swatches of r = 1/(2 rows) viewport height: κ = 2 rows · scale. Convex (κ ≈ 1, λ varies),
    // concave (scale < 0) and saturated (κ ≈ 200) curvature.
    for scale in [0.5 / 3.0, -0.5 / 3.0, 100.0 / 3.0] {
        let (max, lo, hi) = render_and_compare(CurvatureSettings {
            scale,
            ..Default::default()
        });
        println!("scale {scale:.3}: κ ∈ [{lo:.3}, {hi:.3}], max error {max:.3}/255");
        assert!(max <= 2.0, "max error {max}/255");
    }
}

/// A unit sphere with `material`, seen by a swatch camera of `size` px with `settings`.
fn add_view(
    world: &mut World,
    size: u32,
    settings: CurvatureSettings,
    layers: RenderLayers,
) -> (Entity, Handle<Image>, CurvatureAov) {
    let target = world
        .resource_mut::<Assets<Image>>()
        .add(target_image(size, size));
    let aov = CurvatureAov::new(&mut world.resource_mut::<Assets<Image>>(), size, size);
    let camera = world
        .spawn((
            SwatchSheet::single(size).camera(target.clone()),
            aov.clone(),
            settings,
            layers,
        ))
        .id();
    (camera, target, aov)
}

fn sphere(world: &mut World, material: BadfMaterial, layers: RenderLayers) {
    let mesh = world
        .resource_mut::<Assets<Mesh>>()
        .add(bevy_badf::meshes::sphere(512, 256));
    let material = world.resource_mut::<Assets<BadfMaterial>>().add(material);
    world.spawn((
        Mesh3d(mesh),
        MeshMaterial3d(material),
        Transform::default(),
        layers,
    ));
}

fn check_view(
    h: &mut Headless,
    target: &Handle<Image>,
    aov: &CurvatureAov,
    size: u32,
    want_kappa: f64,
) {
    let image = h.capture(target).unwrap();
    let kappa = h.read_f32(&aov.curvature).unwrap();
    let sheet = SwatchSheet::single(size);
    let badf = cases()[2].clone();
    let cmp = common::compare_sheet_with_curvature(&image, &sheet, 0.9, 6e-3, TOL, &kappa, |_| {
        Some((badf.clone(), EvalContext::default()))
    })
    .unwrap();
    cmp.assert_clean(sheet.interior_pixels(0.9));
    // Mean over the central 9 × 9 pixels (single pixels carry the 10-bit prepass's noise).
    let c = size / 2;
    let centre = (c - 4..=c + 4)
        .flat_map(|y| (c - 4..=c + 4).map(move |x| (y * size + x) as usize))
        .map(|i| kappa[i] as f64)
        .sum::<f64>()
        / 81.0;
    println!(
        "view {size} px: centre κ {centre:.3} (want {want_kappa}), max error {:.3}/255",
        cmp.max_err
    );
    assert!((centre - want_kappa).abs() <= 0.05 * want_kappa.abs());
}

#[test]
fn each_camera_gets_its_own_curvature() {
    // Two cameras of different sizes and opposite scales see one sphere: if they shared κ the
    // colours of one would follow the other's curvature.
    let mut h = Headless::quiet();
    let world = h.world_mut();
    sphere(
        world,
        BadfMaterial::new(cases()[2].clone()).unwrap(),
        RenderLayers::default(),
    );
    let (_, ta, aa) = add_view(
        world,
        240,
        CurvatureSettings::default(),
        RenderLayers::default(),
    );
    let (_, tb, ab) = add_view(
        world,
        160,
        CurvatureSettings {
            scale: -1.0,
            ..Default::default()
        },
        RenderLayers::default(),
    );
    h.settle(4).unwrap();
    check_view(&mut h, &ta, &aa, 240, 2.0);
    check_view(&mut h, &tb, &ab, 160, -2.0);
}

#[test]
fn render_layers_decide_which_cameras_run_the_pass() {
    let mut h = Headless::quiet();
    let world = h.world_mut();
    sphere(
        world,
        BadfMaterial::new(cases()[2].clone()).unwrap(),
        RenderLayers::layer(1),
    );
    sphere(
        world,
        BadfMaterial::new(common::base()).unwrap(),
        RenderLayers::layer(2),
    );
    let (a, ta, aa) = add_view(
        world,
        160,
        CurvatureSettings::default(),
        RenderLayers::layer(1),
    );
    let (b, _, _) = add_view(
        world,
        160,
        CurvatureSettings::default(),
        RenderLayers::layer(2),
    );
    // (Asking for the pass's output would run it regardless.)
    world.entity_mut(b).remove::<CurvatureAov>();
    h.settle(4).unwrap();
    assert!(h.world_mut().entity(a).contains::<CurvaturePass>());
    assert!(
        !h.world_mut().entity(b).contains::<CurvaturePass>(),
        "camera b sees no shape features"
    );
    check_view(&mut h, &ta, &aa, 160, 2.0);
}

#[test]
fn a_resized_target_grows_the_curvature_texture() {
    let mut h = Headless::quiet();
    let world = h.world_mut();
    sphere(
        world,
        BadfMaterial::new(cases()[2].clone()).unwrap(),
        RenderLayers::default(),
    );
    let (camera, target, aov) = add_view(
        world,
        160,
        CurvatureSettings::default(),
        RenderLayers::default(),
    );
    h.settle(4).unwrap();
    check_view(&mut h, &target, &aov, 160, 2.0);
    assert_eq!(
        h.world_mut().resource::<CurvatureTexture>().size,
        UVec2::splat(256)
    );
    // Resize: a larger target (as a window resize does), with matching AOV images.
    let world = h.world_mut();
    let big = world
        .resource_mut::<Assets<Image>>()
        .add(target_image(480, 480));
    let aov = CurvatureAov::new(&mut world.resource_mut::<Assets<Image>>(), 480, 480);
    world
        .entity_mut(camera)
        .insert((RenderTarget::Image(big.clone().into()), aov.clone()));
    h.settle(4).unwrap();
    assert_eq!(
        h.world_mut().resource::<CurvatureTexture>().size,
        UVec2::splat(512)
    );
    check_view(&mut h, &big, &aov, 480, 2.0);
}
