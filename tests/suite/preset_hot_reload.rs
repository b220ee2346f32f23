//! Hot reload in a running app: write a preset, change it, break it, fix it; after each step
//! the material in use has the expected state, a broken edit keeps the last good look, and the
//! picture on screen follows.

use crate::common;

use std::time::Duration;

use bevy::asset::AssetLoadFailedEvent;
use bevy::prelude::*;
use bevy_badf::headless::{Headless, SwatchSheet};
use bevy_badf::loader::BadfPreset;
use bevy_badf::material::BadfMaterial;
use bevy_badf::model::*;
use bevy_badf::preset::parse_preset;

fn look(color: &str, cut_off: f64) -> String {
    format!(
        "(version: 1, layers: [(light: (-1.0, 1.0, 1.0), cut_off: {cut_off}, color: \"{color}\")])"
    )
}

/// Runs frames until `done` holds (failing only when nothing advances for the headless
/// stall limit); returns the frames it took.
fn until(app: &mut Headless, done: impl FnMut(&mut World) -> bool) -> u64 {
    app.run_until("the preset file's change", done).unwrap()
}

#[test]
fn editing_breaking_and_fixing_a_preset_file() {
    let dir = std::env::temp_dir().join(format!("bevy_badf_hot_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("look.badf.ron");
    let write = |text: &str| std::fs::write(&file, text).unwrap();
    let expect = |text: &str| parse_preset(text, "look.badf.ron").unwrap().badf;
    write(&look("#ff8040", 120.0));

    let mut app = Headless::watching(dir.to_string_lossy());
    let handle: Handle<BadfMaterial> = app
        .world_mut()
        .resource::<AssetServer>()
        .load("look.badf.ron#material");
    let sheet = SwatchSheet::single(48);
    let scene = sheet.spawn_handles(app.world_mut(), vec![handle.clone()]);
    let badf_now = |w: &mut World| {
        w.resource::<Assets<BadfMaterial>>()
            .get(&handle)
            .map(|m| m.badf.clone())
    };
    until(&mut app, |w| badf_now(w).is_some());
    let first = expect(&look("#ff8040", 120.0));
    assert_eq!(badf_now(app.world_mut()).unwrap(), first);
    let image = app.capture(&scene.target).unwrap();
    check(&image, &sheet, &first);

    // Change it: the material follows.
    std::thread::sleep(Duration::from_millis(50));
    write(&look("#40a0ff", 150.0));
    let second = expect(&look("#40a0ff", 150.0));
    let frames = until(&mut app, |w| badf_now(w).as_ref() == Some(&second));
    println!("reload seen after {frames} frames");
    check(&app.capture(&scene.target).unwrap(), &sheet, &second);

    // Break it: the load fails with the file's error and the last good look stays.
    let mut failures = app
        .world_mut()
        .resource_mut::<Messages<AssetLoadFailedEvent<BadfPreset>>>()
        .get_cursor();
    write("(version: 1, layers: [(cut_off: 200.0)])");
    let mut seen = None;
    until(&mut app, |w| {
        let messages = w.resource::<Messages<AssetLoadFailedEvent<BadfPreset>>>();
        if let Some(e) = failures.read(messages).last() {
            seen = Some(e.error.to_string());
        }
        seen.is_some()
    });
    let error = seen.unwrap();
    assert!(
        error.contains("layers[0].cut_off: 200° is out of range"),
        "{error}"
    );
    assert!(error.contains(":1:24:"), "{error}");
    for _ in 0..10 {
        app.update();
    }
    assert_eq!(badf_now(app.world_mut()).unwrap(), second);
    check(&app.capture(&scene.target).unwrap(), &sheet, &second);

    // Fix it: the next good edit applies.
    write(&look("#60ff60", 100.0));
    let third = expect(&look("#60ff60", 100.0));
    until(&mut app, |w| badf_now(w).as_ref() == Some(&third));
    check(&app.capture(&scene.target).unwrap(), &sheet, &third);
    std::fs::remove_dir_all(&dir).ok();
}

fn check(image: &Image, sheet: &SwatchSheet, badf: &Badf) {
    let cmp = common::compare_sheet(image, sheet, 0.95, 3e-3, 2.0 / 255.0, |_| {
        Some((badf.clone(), EvalContext::default()))
    })
    .unwrap();
    cmp.assert_clean(sheet.interior_pixels(0.95));
}
