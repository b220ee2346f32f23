//! Every shipped preset loads, validates and renders on the Vulkan device like the f64
//! reference (no NaN: every interior pixel within 2/255), and no two look the same.

mod common;

use bevy_badf::curvature::CurvatureSettings;
use bevy_badf::headless::{Headless, SwatchSheet};
use bevy_badf::preset::parse_preset;

#[test]
fn every_preset_renders_like_the_reference_and_all_differ() {
    let presets = common::presets::library();
    assert!(presets.len() >= 16, "{} presets", presets.len());
    let sheet = SwatchSheet::for_count(presets.len(), 64);
    let mut app = Headless::quiet();
    let (materials, refs) = common::presets::materials_and_references(&presets);
    let scene = sheet.spawn(app.world_mut(), materials);
    // κ as on a full-frame sphere (2 per viewport height), whatever the sheet's rows.
    let (image, kappa) = common::capture_with_curvature(
        &mut app,
        &sheet,
        &scene,
        CurvatureSettings {
            scale: 1.0 / sheet.rows as f32,
            ..Default::default()
        },
    );
    let cmp = common::compare_sheet_with_curvature(
        &image,
        &sheet,
        0.95,
        3e-3,
        2.0 / 255.0,
        &kappa,
        |i| refs.get(i as usize).cloned(),
    )
    .unwrap();
    println!(
        "presets: {} swatches, {} pixels, max error {:.3}/255",
        presets.len(),
        cmp.pixels,
        cmp.max_err
    );
    // Every pixel of every preset's swatch was compared.
    cmp.assert_clean(presets.len() * sheet.interior_pixels(0.95));
    // Pairwise distinct: mean absolute difference of the swatches' interior pixels.
    let data = image.data.as_ref().unwrap();
    let (w, _) = sheet.size();
    let swatch = |i: u32| -> Vec<u8> {
        let mut px = Vec::new();
        for y in 0..sheet.cell {
            for x in 0..sheet.cell {
                let (gx, gy) = (
                    (i % sheet.cols) * sheet.cell + x,
                    (i / sheet.cols) * sheet.cell + y,
                );
                if sheet.normal_at(gx, gy, 0.95).is_some() {
                    let o = ((gy * w + gx) * 4) as usize;
                    px.extend_from_slice(&data[o..o + 3]);
                }
            }
        }
        px
    };
    let all: Vec<Vec<u8>> = (0..presets.len() as u32).map(swatch).collect();
    for a in 0..all.len() {
        for b in a + 1..all.len() {
            let diff: f64 = all[a]
                .iter()
                .zip(&all[b])
                .map(|(x, y)| x.abs_diff(*y) as f64)
                .sum::<f64>()
                / all[a].len() as f64;
            assert!(
                diff > 4.0,
                "{} and {} look the same (mean difference {diff:.2}/255)",
                presets[a].0,
                presets[b].0
            );
        }
    }
}

#[test]
fn presets_round_trip_through_the_file_format() {
    for (name, p) in common::presets::library() {
        let file = bevy_badf::preset::PresetFile::from_preset(&p);
        let again = parse_preset(&file.to_ron(), &name).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(again.name, p.name);
        assert_eq!(again.badf.layers.len(), p.badf.layers.len());
        // Degrees ↔ radians may move the last bit; nothing more.
        for (a, b) in again.badf.layers.iter().zip(&p.badf.layers) {
            assert!(
                (a.profile.cut_off - b.profile.cut_off).abs() < 1e-12,
                "{name}"
            );
            assert_eq!(a.color, b.color, "{name}");
        }
        assert!(
            again.frame.rotation.dot(p.frame.rotation).abs() > 1.0 - 1e-12,
            "{name}"
        );
        assert_eq!(again.keys.keys.len(), p.keys.keys.len());
    }
}
