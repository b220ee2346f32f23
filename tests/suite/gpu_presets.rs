//! Every shipped preset loads, validates and renders on the Vulkan device like the f64
//! reference (no NaN: every interior pixel within 2/255), and no two look the same; under
//! every tonemapper, HDR and LDR, the authored output shows the presets as authored.

use crate::common;

use bevy::camera::Hdr;
use bevy::core_pipeline::tonemapping::{Tonemapping, TonemappingLuts};
use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_badf::curvature::CurvatureSettings;
use bevy_badf::headless::{Headless, SwatchSheet, Tolerance, compare_displayed};
use bevy_badf::material::BadfMaterial;
use bevy_badf::output::{
    ALL_TONEMAPPERS, BadfOutput, BadfOutputState, BadfOutputWarnings, DisplayTransform,
    SHORTFALL_BUDGET, ToneLuts, authored_stimulus, uses_lut,
};
use bevy_badf::preset::parse_preset;

#[test]
fn every_preset_renders_like_the_reference_and_all_differ() {
    let presets = common::presets::library();
    assert!(presets.len() >= 16, "{} presets", presets.len());
    let sheet = SwatchSheet::for_count(presets.len(), 64);
    let mut app = Headless::quiet();
    // The clock at 0 s: a Time-keyed preset draws its first key, as its reference.
    app.pause_clock();
    let (materials, refs) = common::presets::materials_and_references(&presets);
    let scene = common::presets::spawn_on_tangent_spheres(&mut app, &sheet, materials);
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
    let cmp = common::presets::compare(&image, &sheet, &kappa, &refs);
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

/// One camera state of the tonemapping test: its tonemapper, HDR or not, and the materials'
/// output.
struct Seen {
    tonemapping: Tonemapping,
    hdr: bool,
    output: BadfOutput,
    /// Pixels compared with the model and largest error there, 1/255.
    model: (usize, f64),
    /// Largest error against the composite itself (the authored colour), 1/255.
    authored: f64,
}

/// The gallery presets under every tonemapper Bevy offers, HDR and LDR, in both outputs (every
/// preset in the authored output on HDR cameras, the first 4 on LDR ones, the first 2 in
/// the scene output):
///
/// - each pixel matches the f64 model of what the material writes and the camera then does
///   (`authored_stimulus` and Bevy's `tone_mapping`, mirrored in `bevy_badf::output`) within
///   2/255 — in HDR that camera transform is Bevy's own tonemapping pass, so this also checks
///   the f64 mirror of Bevy's tonemappers the inverse tables are built on;
/// - in the authored output, where the tonemapper can show the whole sRGB cube (its shortfall
///   within the 2/255 budget), every pixel is the composite itself within 2/255.
///
/// Prints the table of docs/output.md (the authored output's largest error against the
/// composite per tonemapper × HDR: every preset on HDR cameras, the first four on LDR ones).
#[test]
fn every_tonemapper_shows_the_authored_presets() {
    let presets = common::presets::library();
    let sheet = SwatchSheet::for_count(presets.len(), 48);
    let mut app = Headless::quiet();
    // The clock at 0 s: a Time-keyed preset draws its first key, as its reference.
    app.pause_clock();
    let (materials, refs) = common::presets::materials_and_references(&presets);
    let scene = sheet.spawn(app.world_mut(), materials);
    // 128 sectors: 36 captures of 26 swatches, and the software renderer's vertex stage is
    // single-threaded (184 s at the sheet's 256, 67 s at 128; the normals stay within the
    // comparison's 3e-3 rad at r = 0.95, which every pixel is checked against).
    common::use_coarse_sphere(&mut app, &scene);
    let settings = CurvatureSettings {
        scale: 1.0 / sheet.rows as f32,
        ..Default::default()
    };
    // Shows the first `count` swatches and hides the others.
    let show = |app: &mut Headless, count: usize| {
        for (i, e) in scene.swatches.iter().enumerate() {
            let visibility = if i < count {
                Visibility::Inherited
            } else {
                Visibility::Hidden
            };
            app.world_mut().entity_mut(*e).insert(visibility);
        }
    };
    let tonemappers: Vec<Tonemapping> = ALL_TONEMAPPERS
        .into_iter()
        .filter(|t| cfg!(feature = "tonemapping_luts") || !uses_lut(*t))
        .collect();
    let tolerance = Tolerance {
        max_r: 0.95,
        delta: 3e-3,
        color: 2.0 / 255.0,
    };
    let mut seen = Vec::new();
    // Every preset through the HDR cameras' inverses (the table's HDR column); the first
    // LDR_SWATCHES in the LDR authored output (the composite, written as it is) and the first
    // SCENE_SWATCHES in the scene output. The others are hidden: each pipeline drawn costs a
    // shader compile on the software rasterizer.
    const LDR_SWATCHES: usize = 4;
    const SCENE_SWATCHES: usize = 2;
    let phases = [
        (BadfOutput::Authored, true, presets.len()),
        (BadfOutput::Authored, false, LDR_SWATCHES),
        (BadfOutput::Scene, true, SCENE_SWATCHES),
        (BadfOutput::Scene, false, SCENE_SWATCHES),
    ];
    for (output, hdr, compared) in phases {
        for handle in &scene.materials {
            let mut materials = app.world_mut().resource_mut::<Assets<BadfMaterial>>();
            materials.get_mut(handle).unwrap().output = output;
        }
        show(&mut app, compared);
        let refs = &refs[..compared];
        let all_pixels = compared * sheet.interior_pixels(0.95);
        {
            for &t in &tonemappers {
                let mut camera = app.world_mut().entity_mut(scene.camera);
                camera.insert(t);
                if hdr {
                    camera.insert(Hdr);
                } else {
                    camera.remove::<Hdr>();
                }
                // The inverse table is built off the frame: wait for it with every swatch
                // hidden (the table does not depend on what is drawn), so that the frames it
                // takes draw nothing and leave the cores to the build.
                if !app.world().resource::<BadfOutputState>().ready(t) {
                    show(&mut app, 0);
                    app.run_until(&format!("{t:?}'s inverse table"), |w| {
                        w.resource::<BadfOutputState>().ready(t)
                    })
                    .unwrap();
                    show(&mut app, compared);
                }
                let (image, kappa) =
                    common::capture_with_curvature(&mut app, &sheet, &scene, settings);
                let world = app.world();
                let luts = ToneLuts::from_assets(
                    world.resource::<TonemappingLuts>(),
                    world.resource::<Assets<Image>>(),
                );
                let state = world.resource::<BadfOutputState>();
                let table = state.tables.iter().find(|x| x.tonemapping == t);
                let display = DisplayTransform::of_camera(Some(t), hdr, None);
                // What the material writes, then what the camera makes of it.
                let shown = |c: DVec3| {
                    let written = match output {
                        // An LDR view with nothing added: the composite, untouched.
                        BadfOutput::Authored if !hdr => return c,
                        BadfOutput::Authored => authored_stimulus(&display, c, table)
                            .expect("every tonemapper has its inverse"),
                        BadfOutput::Scene => c,
                    };
                    display.apply(written, &luts).expect("every LUT is loaded")
                };
                let model = compare_displayed(&image, &sheet, tolerance, &kappa, &shown, |i| {
                    refs.get(i as usize).cloned()
                })
                .unwrap();
                let label = format!("{t:?}, hdr {hdr}, {output:?}");
                println!("{label}: {} px, max {:.3}/255", model.pixels, model.max_err);
                model.assert_clean(all_pixels);
                let loose = Tolerance {
                    color: 1.0,
                    ..tolerance
                };
                let authored = compare_displayed(&image, &sheet, loose, &kappa, &|c| c, |i| {
                    refs.get(i as usize).cloned()
                })
                .unwrap();
                let shortfall = state
                    .seen
                    .iter()
                    .find(|s| s.0 == t)
                    .and_then(|s| s.1)
                    .expect("the tonemapper was looked at");
                if output == BadfOutput::Authored && shortfall.within_budget() {
                    // The composite itself, every pixel (hard steps within their range).
                    compare_displayed(&image, &sheet, tolerance, &kappa, &|c| c, |i| {
                        refs.get(i as usize).cloned()
                    })
                    .unwrap()
                    .assert_clean(all_pixels);
                }
                seen.push(Seen {
                    tonemapping: t,
                    hdr,
                    output,
                    model: (model.pixels, model.max_err),
                    authored: authored.max_err,
                });
            }
        }
    }
    let state = app.world().resource::<BadfOutputState>();
    let shortfall_of = |t: Tonemapping| {
        state
            .seen
            .iter()
            .find(|s| s.0 == t)
            .and_then(|s| s.1)
            .expect("every tonemapper was looked at and modelled")
    };
    println!(
        "\n| tonemapper | over the sRGB cube | inside its range | LDR | HDR |\n\
         | --- | --- | --- | --- | --- |"
    );
    for &t in &tonemappers {
        let row = |hdr| {
            seen.iter()
                .find(|s| s.tonemapping == t && s.hdr == hdr && s.output == BadfOutput::Authored)
                .map_or(f64::NAN, |s| s.authored)
        };
        let s = shortfall_of(t);
        let unrefined = s
            .inside_unrefined
            .map_or(String::new(), |u| format!(" (table alone {u:.2})"));
        println!(
            "| {t:?} | {:.2}/255 | {:.2}/255{unrefined} | {:.2}/255 | {:.2}/255 |",
            s.max,
            s.inside,
            row(false),
            row(true)
        );
    }
    // Both outputs, both kinds of view, every tonemapper: each compared every pixel.
    assert_eq!(seen.len(), tonemappers.len() * 4);
    let interior = sheet.interior_pixels(0.95);
    for s in &seen {
        let swatches = match (s.output, s.hdr) {
            (BadfOutput::Scene, _) => SCENE_SWATCHES,
            (BadfOutput::Authored, false) => LDR_SWATCHES,
            (BadfOutput::Authored, true) => presets.len(),
        };
        assert_eq!(s.model.0, interior * swatches);
    }
    // Inside its range every tonemapper shows the authored colours within the budget: the
    // closed forms by their round trip, the tables once refined (over the same colours the
    // table alone misses by up to 133/255).
    for &t in &tonemappers {
        let s = shortfall_of(t);
        assert!(
            s.inside <= SHORTFALL_BUDGET,
            "{t:?}: {:.2}/255 inside its range (the table alone {:?})",
            s.inside,
            s.inside_unrefined
        );
    }
    // One warning for each tonemapper that falls short of the budget, and none for the others.
    let warnings = &app.world().resource::<BadfOutputWarnings>().0;
    for &t in &tonemappers {
        let short = !shortfall_of(t).within_budget();
        let name = format!("Tonemapping::{t:?} cannot");
        let given = warnings.iter().filter(|w| w.contains(&name)).count();
        assert_eq!(given, usize::from(short), "{t:?}: {warnings:#?}");
    }
}
