//! Sweep: random valid BADFs biased to the edges of every range (zero and π widths, f = c,
//! τ at π, lights along the view, grazing and back-facing normals at the swatch rim, 0 to 16
//! layers, transparent and opaque colours, shape features with zero and huge slopes and ±π
//! offsets under tiny, moderate and huge curvature) rendered on the Vulkan device and compared
//! per pixel with the f64 reference at the κ the curvature pass measured. Deterministic (a
//! fixed seed), so CI is repeatable.

use crate::common;

use bevy_badf::curvature::CurvatureSettings;
use bevy_badf::headless::random::EdgeBiased;
use bevy_badf::headless::{Headless, SwatchSheet};
use bevy_badf::model::*;

#[test]
fn random_edge_biased_badfs_match_the_reference() {
    let mut rng = EdgeBiased::new(0x5EED);
    let mut worst = 0.0f64;
    let mut pixels = 0;
    // κ on these swatches is 2 · rows per viewport height; scaled to tiny, moderate and huge.
    for (sheet_index, kappa_scale) in [1e-5f32, 0.2, 1e4].into_iter().enumerate() {
        let badfs: Vec<Badf> = (0..40)
            .map(|_| {
                // 0 layers, the most, or a few.
                let layers = [0, MAX_LAYERS, 1 + rng.pick(5), 1 + rng.pick(5)][rng.pick(4)];
                rng.shaped_badf(layers)
            })
            .collect();
        for b in &badfs {
            b.validate().expect("generated BADFs are valid");
        }
        let sheet = SwatchSheet::for_count(badfs.len(), 32);
        let mut app = Headless::quiet();
        let scene = sheet.spawn_badfs(app.world_mut(), &badfs).unwrap();
        // 128 sectors, as the permutation sheets (the software renderer's single-threaded
        // vertex stage is most of this test's time): within 1.2e-3 rad of the analytic normal
        // at r = 0.97, a fifth of the comparison's normal tolerance (6e-3).
        common::use_coarse_sphere(&mut app, &scene);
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
        )
        .unwrap();
        println!(
            "sheet {sheet_index}: {} pixels outside of {}",
            cmp.outside, cmp.pixels
        );
        cmp.assert_clean(badfs.len() * sheet.interior_pixels(0.97));
        worst = worst.max(cmp.max_err);
        pixels += cmp.pixels;
    }
    println!(
        "sweep: 120 random BADFs (shape features under κ ≈ 1e-4, 1 and 1e5), {pixels} pixels, max error {worst:.3}/255"
    );
}
