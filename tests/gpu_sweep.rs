//! Sweep: random valid BADFs biased to the edges of every range (zero and π widths, f = c,
//! τ at π, lights along the view, grazing and back-facing normals at the swatch rim, 0 to 16
//! layers, transparent and opaque colours, shape features with zero and huge slopes and ±π
//! offsets under tiny, moderate and huge curvature) rendered on the Vulkan device and compared
//! per pixel with the f64 reference at the κ the curvature pass measured. Deterministic (a
//! fixed seed), so CI is repeatable.

mod common;

use core::f64::consts::PI;

use bevy::math::DVec3;
use bevy_badf::curvature::CurvatureSettings;
use bevy_badf::headless::{Headless, SwatchSheet};
use bevy_badf::material::BadfMaterial;
use bevy_badf::model::*;
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::TestRunner;

fn angle() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(PI),
        Just(PI / 2.0),
        Just(1e-7),
        Just(PI - 1e-7),
        0.0..=PI
    ]
}

fn profile() -> impl Strategy<Value = Profile> {
    (angle(), angle(), angle(), 0..4u8).prop_map(|(a, b, c, tie)| {
        let mut v = [a, b, c];
        v.sort_by(f64::total_cmp);
        match tie {
            0 => v[2] = v[1],                  // f = c
            1 => v[1] = v[0],                  // f = τ: γ → ∞
            2 => v[2] = (v[1] + 1e-7).min(PI), // a near-zero cut-off width
            _ => {}
        }
        Profile::new(v[0], v[1], v[2]).expect("sorted angles are valid")
    })
}

fn light() -> impl Strategy<Value = DVec3> {
    prop_oneof![
        Just(DVec3::Z),
        Just(-DVec3::Z),
        Just(DVec3::X),
        (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64).prop_filter_map("non-zero", |(x, y, z)| {
            let v = DVec3::new(x, y, z);
            (v.length() > 0.05).then_some(v)
        }),
    ]
}

fn color() -> impl Strategy<Value = Rgba> {
    let ch = prop_oneof![Just(0.0), Just(1.0), 0.0..=1.0f64];
    (ch.clone(), ch.clone(), ch.clone(), ch).prop_map(|(r, g, b, a)| Rgba::new(r, g, b, a))
}

/// Shape features on about half the layers: slopes from 0 to `MAX_SLOPE`, offsets to ±π.
fn shape() -> impl Strategy<Value = Option<Shape>> {
    let slope = prop_oneof![
        Just(0.0),
        Just(1e-3),
        Just(1.0),
        Just(1e3),
        Just(MAX_SLOPE),
        0.0..=5.0f64
    ];
    let offset = prop_oneof![Just(-PI), Just(PI), Just(0.0), -PI..=PI];
    prop_oneof![
        Just(None),
        (slope, offset, color(), color()).prop_map(|(slope, offset, convex, concave)| Some(
            Shape {
                slope,
                offset,
                convex,
                concave,
            }
        )),
    ]
}

fn layer() -> impl Strategy<Value = Layer> {
    (light(), 0..3usize, profile(), color(), 0..4usize, shape()).prop_map(
        |(light, s, profile, color, b, shape)| Layer {
            light,
            shading: ShadingType::ALL[s],
            profile,
            color,
            blend: Blend::ALL[b],
            shape,
        },
    )
}

fn badf() -> impl Strategy<Value = Badf> {
    (
        color(),
        prop_oneof![Just(0usize), Just(MAX_LAYERS), 1..6usize],
    )
        .prop_flat_map(|(bg, n)| {
            proptest::collection::vec(layer(), n).prop_map(move |layers| Badf {
                background: bg,
                layers,
            })
        })
}

#[test]
fn random_edge_biased_badfs_match_the_reference() {
    let mut runner = TestRunner::deterministic();
    let mut worst = 0.0f64;
    let mut pixels = 0;
    // κ on these swatches is 2 · rows per viewport height; scaled to tiny, moderate and huge.
    for (sheet_index, kappa_scale) in [1e-5f32, 0.2, 1e4].into_iter().enumerate() {
        let badfs: Vec<Badf> = (0..40)
            .map(|_| badf().new_tree(&mut runner).expect("a value").current())
            .collect();
        for b in &badfs {
            b.validate().expect("generated BADFs are valid");
        }
        let sheet = SwatchSheet::for_count(badfs.len(), 32);
        let mut app = Headless::quiet();
        let scene = sheet.spawn(
            app.world_mut(),
            badfs
                .iter()
                .map(|b| BadfMaterial::new(b.clone()).unwrap())
                .collect(),
        );
        let (image, kappa) = common::capture_with_curvature(
            &mut app,
            &sheet,
            &scene,
            CurvatureSettings {
                scale: kappa_scale,
                ..Default::default()
            },
        );
        assert!(kappa.iter().all(|k| k.is_finite()), "non-finite κ");
        // Interior pixels up to r = 0.97: normals down to 14° from grazing.
        let cmp = common::compare_sheet_with_curvature(
            &image,
            &sheet,
            0.97,
            6e-3,
            2.0 / 255.0,
            &kappa,
            |i| {
                badfs
                    .get(i as usize)
                    .map(|b| (b.clone(), EvalContext::default()))
            },
        );
        assert!(
            cmp.failures.is_empty(),
            "sheet {sheet_index}: {:#?}\n{:#?}",
            cmp.failures,
            badfs
        );
        worst = worst.max(cmp.max_err);
        pixels += cmp.pixels;
    }
    println!(
        "sweep: 120 random BADFs (shape features under κ ≈ 1e-4, 1 and 1e5), {pixels} pixels, max error {worst:.3}/255"
    );
}
