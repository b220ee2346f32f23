//! GPU tests (lavapipe or any Vulkan device): swatches rendered by `BadfMaterial`, read back
//! and compared per pixel with the f64 reference.

use crate::common;

use core::f64::consts::PI;

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_badf::headless::{Headless, SwatchSheet};
use bevy_badf::material::{BadfMaterial, BadfPipelineKey};
use bevy_badf::model::*;

const TOL: f64 = 2.0 / 255.0;

fn layer(shading: ShadingType, light: DVec3, profile: Profile, color: Rgba, blend: Blend) -> Layer {
    Layer::new(light, shading, profile, color, blend).unwrap()
}

/// BADFs covering each blend, each shading type and the stiff parameters.
fn cases() -> Vec<(&'static str, Badf)> {
    let key = DVec3::new(-0.5, 0.6, 0.62);
    let bg = Rgba::rgb(0.1, 0.12, 0.2);
    let p = |t, f, c| Profile::new(t, f, c).unwrap();
    let one = |shading, profile, blend| {
        Badf::new(
            bg,
            vec![layer(
                shading,
                key,
                profile,
                Rgba::new(1.0, 0.7, 0.3, 0.9),
                blend,
            )],
        )
        .unwrap()
    };
    vec![
        (
            "lambert add",
            one(ShadingType::Diffuse, Profile::LAMBERT, Blend::Add),
        ),
        (
            "half-lambert multiply",
            Badf::new(
                Rgba::rgb(0.9, 0.8, 0.7),
                vec![layer(
                    ShadingType::Diffuse,
                    key,
                    Profile::HALF_LAMBERT,
                    Rgba::rgb(0.5, 0.9, 1.0),
                    Blend::Multiply,
                )],
            )
            .unwrap(),
        ),
        (
            "subtract",
            Badf::new(
                Rgba::rgb(0.9, 0.9, 0.9),
                vec![layer(
                    ShadingType::Diffuse,
                    key,
                    p(0.2, 0.6, 1.2),
                    Rgba::rgb(0.6, 0.3, 0.1),
                    Blend::Subtract,
                )],
            )
            .unwrap(),
        ),
        (
            "phong specular alpha",
            one(
                ShadingType::Specular,
                Profile::phong(0.35).unwrap(),
                Blend::Alpha,
            ),
        ),
        (
            "screen rim",
            one(ShadingType::Screen, p(1.1, 1.3, 1.55), Blend::Add),
        ),
        (
            "cartoon step",
            one(
                ShadingType::Diffuse,
                Profile::cartoon(0.9).unwrap(),
                Blend::Alpha,
            ),
        ),
        (
            "fall-off width 1e-9",
            one(ShadingType::Diffuse, p(0.5, 0.5 + 1e-9, 1.4), Blend::Alpha),
        ),
        (
            "cut-off width 1e-7",
            one(ShadingType::Diffuse, p(0.7, 0.7, 0.7 + 1e-7), Blend::Alpha),
        ),
        (
            "f = c = 2",
            one(ShadingType::Diffuse, p(0.0, 2.0, 2.0), Blend::Alpha),
        ),
        (
            "c = π",
            one(ShadingType::Specular, p(0.3, 1.0, PI), Blend::Add),
        ),
        (
            "f = c = π",
            one(ShadingType::Diffuse, p(0.0, PI, PI), Blend::Alpha),
        ),
        (
            "τ = π fill",
            one(ShadingType::Diffuse, Profile::FILL, Blend::Alpha),
        ),
        (
            "tiny fall-off 1e-4",
            one(ShadingType::Specular, p(0.0, 1e-4, 0.5), Blend::Add),
        ),
        (
            "figure 1 stack",
            Badf::new(
                Rgba::rgb(0.05, 0.05, 0.1),
                vec![
                    Layer::fill(Rgba::rgb(0.25, 0.2, 0.35)),
                    layer(
                        ShadingType::Diffuse,
                        key,
                        Profile::HALF_LAMBERT,
                        Rgba::rgb(0.8, 0.5, 0.3),
                        Blend::Add,
                    ),
                    layer(
                        ShadingType::Specular,
                        key,
                        Profile::phong(0.25).unwrap(),
                        Rgba::rgb(1.0, 1.0, 0.9),
                        Blend::Add,
                    ),
                    layer(
                        ShadingType::Diffuse,
                        DVec3::new(0.6, -0.2, -0.8),
                        p(0.0, 0.6, 1.2),
                        Rgba::new(0.3, 0.6, 1.0, 0.8),
                        Blend::Alpha,
                    ),
                    layer(
                        ShadingType::Screen,
                        DVec3::Z,
                        p(1.2, 1.4, 1.57),
                        Rgba::rgb(0.2, 0.2, 0.2),
                        Blend::Subtract,
                    ),
                ],
            )
            .unwrap(),
        ),
    ]
}

#[test]
fn swatches_match_the_f64_reference() {
    let cases = cases();
    let sheet = SwatchSheet::for_count(cases.len(), 96);
    let mut app = Headless::quiet();
    let materials = cases
        .iter()
        .map(|(_, b)| BadfMaterial::new(b.clone()).unwrap())
        .collect();
    let target = sheet.spawn(app.world_mut(), materials).target;
    let image = app.capture(&target).expect("render");
    let cmp = common::compare_sheet(&image, &sheet, 0.97, 2e-3, TOL, |i| {
        cases
            .get(i as usize)
            .map(|(_, b)| (b.clone(), EvalContext::default()))
    })
    .unwrap();
    println!(
        "swatches: {} pixels compared, {} smooth, max error {:.3}/255",
        cmp.pixels, cmp.smooth, cmp.max_err
    );
    cmp.assert_clean(cases.len() * sheet.interior_pixels(0.97));
    assert!(cmp.max_err <= 2.0, "max error {}/255", cmp.max_err);
}

/// Every shader permutation compiles, validates (wgpu/naga pipeline creation) and renders the
/// reference: in sheets of `PERMUTATION_BATCH`, each compared with its pixel count asserted.
#[test]
fn every_permutation_compiles_validates_and_matches() {
    let mut app = Headless::quiet();
    let keys = BadfPipelineKey::permutations();
    let done = common::permutation_sheet::PermutationSheet::render_in_batches(
        &mut app,
        &keys,
        |app, p| common::capture_with_curvature(app, &p.sheet, &p.scene, p.curvature()),
        |_| {},
    );
    println!(
        "permutations: {} rendered in {} sheets (shape features at κ ≈ 1, scene lights on the lit ones), {} pixels compared, max error {:.3}/255",
        done.permutations, done.batches, done.pixels, done.max_err
    );
}

/// A fill-only BADF writes its authored colour to the target within 1/255 (Tonemapping::None).
#[test]
fn fill_writes_its_authored_colour() {
    let colors = [
        Rgba::rgb(0.2, 0.5, 0.8),
        Rgba::rgb(0.01, 0.02, 0.03),
        Rgba::rgb(1.0, 0.0, 0.5),
        Rgba::rgb(0.75, 0.75, 0.25),
    ];
    let sheet = SwatchSheet::for_count(colors.len() * 2, 32);
    let mut app = Headless::quiet();
    let mut materials = Vec::new();
    for c in colors {
        materials.push(BadfMaterial::new(Badf::new(c, vec![]).unwrap()).unwrap());
        materials.push(
            BadfMaterial::new(Badf::new(Rgba::BLACK, vec![Layer::fill(c)]).unwrap()).unwrap(),
        );
    }
    let target = sheet.spawn(app.world_mut(), materials).target;
    let image = app.capture(&target).unwrap();
    let data = image.data.as_ref().unwrap();
    let (w, h) = sheet.size();
    let mut checked = 0;
    for py in 0..h {
        for px in 0..w {
            let Some((i, _)) = sheet.normal_at(px, py, 0.95) else {
                continue;
            };
            let Some(c) = colors.get(i as usize / 2) else {
                continue;
            };
            let o = ((py * w + px) * 4) as usize;
            for (k, want) in [c.r, c.g, c.b].into_iter().enumerate() {
                let got = data[o + k] as f64 / 255.0;
                assert!(
                    (got - want).abs() <= 1.0 / 255.0,
                    "swatch {i} ch{k}: {got} vs {want}"
                );
            }
            checked += 1;
        }
    }
    assert!(checked > 1000);
}
