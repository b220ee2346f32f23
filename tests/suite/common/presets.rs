//! The shipped presets for the GPU tests: parsed from `assets/presets`, as materials, and their
//! f64 references on a swatch sheet.

use bevy_badf::material::BadfMaterial;
use bevy_badf::model::*;
use bevy_badf::preset::{Preset, parse_preset};

/// Every `assets/presets/*.badf.ron`, by path, parsed (a parse error fails the test).
pub fn library() -> Vec<(String, Preset)> {
    let mut files: Vec<_> = std::fs::read_dir("assets/presets")
        .expect("assets/presets")
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with(".badf.ron"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let name = p.display().to_string();
            let text = std::fs::read_to_string(&p).unwrap();
            let preset = parse_preset(&text, &name).unwrap_or_else(|e| panic!("{e}"));
            (name, preset)
        })
        .collect()
}

/// Each preset as a material (its BADF, frame and keys) and its reference on a swatch
/// ([`super::swatch_case`]).
pub fn materials_and_references(
    presets: &[(String, Preset)],
) -> (Vec<BadfMaterial>, Vec<(Badf, EvalContext)>) {
    presets
        .iter()
        .map(|(_, p)| super::swatch_case(&p.badf, p.frame, &p.keys))
        .unzip()
}
