//! Sweep: random valid BADFs biased to the edges of every range (zero and π widths, f = c,
//! τ at π, lights along the view, grazing and back-facing normals at the swatch rim, 0 to 16
//! layers, transparent and opaque colours) rendered on the Vulkan device and compared per pixel
//! with the f64 reference. Deterministic (a fixed seed), so CI is repeatable.

mod common;

use core::f64::consts::PI;

use bevy::math::DVec3;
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

fn layer() -> impl Strategy<Value = Layer> {
    (light(), 0..3usize, profile(), color(), 0..4usize).prop_map(|(light, s, profile, color, b)| {
        Layer {
            light,
            shading: ShadingType::ALL[s],
            profile,
            color,
            blend: Blend::ALL[b],
            shape: None,
        }
    })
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
    for sheet_index in 0..3 {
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
        let image = app.capture(&scene.target).unwrap();
        // Interior pixels up to r = 0.97: normals down to 14° from grazing.
        let cmp = common::compare_sheet(&image, &sheet, 0.97, 6e-3, 2.0 / 255.0, |i| {
            badfs
                .get(i as usize)
                .map(|b| (b.clone(), EvalContext::default()))
        });
        assert!(
            cmp.failures.is_empty(),
            "sheet {sheet_index}: {:#?}\n{:#?}",
            cmp.failures,
            badfs
        );
        worst = worst.max(cmp.max_err);
        pixels += cmp.pixels;
    }
    println!("sweep: 120 random BADFs, {pixels} pixels, max error {worst:.3}/255");
}
