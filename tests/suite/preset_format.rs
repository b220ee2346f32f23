//! The `*.badf.ron` format: hand-written minimal presets, every malformed input with its
//! specific message, line:column and field path, and exact round trips.

use core::f64::consts::PI;

use bevy_badf::model::*;
use bevy_badf::preset::{PresetFile, parse_preset};

#[test]
fn a_preset_can_be_a_few_lines() {
    let p = parse_preset("(version: 1, layers: [()])", "tiny.badf.ron").unwrap();
    assert_eq!(p.name, "tiny");
    assert_eq!(p.badf.background, Rgba::BLACK);
    let l = &p.badf.layers[0];
    assert_eq!(
        (l.shading, l.blend, l.color),
        (ShadingType::Diffuse, Blend::Alpha, Rgba::WHITE)
    );
    assert_eq!(l.profile, Profile::LAMBERT);
    assert!(p.keys.is_empty());
    assert_eq!(p.frame, IlluminationFrame::WORLD);
    // Degrees in the file, radians in the model; colours as tuples or hex.
    let p = parse_preset(
        r##"(
            version: 1,
            name: "Toon",
            background: "#1a1a33",
            frame: (space: View, rotation: (90.0, 0.0, 0.0)),
            layers: [
                (light: (-1.0, 1.0, 1.0), offset: 50.0, fall_off: 50.0, cut_off: 50.0, color: (1.0, 0.6, 0.3, 0.9)),
                (shading: Specular, fall_off: 15.0, blend: Add),
            ],
            keys: (source: ViewInWorld, keys: [(direction: (0.0, 0.0, 1.0)), (direction: (0.0, 0.0, -1.0), layers: [(cut_off: 80.0)])]),
        )"##,
        "toon.badf.ron",
    )
    .unwrap();
    assert_eq!(p.name, "Toon");
    assert!((p.badf.background.g - 26.0 / 255.0).abs() < 1e-12);
    assert!((p.badf.layers[0].profile.offset - 50f64.to_radians()).abs() < 1e-15);
    assert_eq!(p.badf.layers[0].color.a, 0.9);
    assert_eq!(p.frame.space, FrameSpace::View);
    assert!(
        (p.frame
            .rotation
            .angle_between(bevy::math::DQuat::from_rotation_y(PI / 2.0)))
        .abs()
            < 1e-12
    );
    assert_eq!(p.keys.source, KeySource::ViewInWorld);
    assert_eq!(p.keys.keys[1].layers[0].cut_off, Some(80f64.to_radians()));
}

/// (name, file text, expected line, column, path, a part of the message).
const MALFORMED: &[(&str, &str, usize, usize, &str, &str)] = &[
    (
        "truncated file",
        "(\n  version: 1,\n  layers: [\n    (offset: 10.0,",
        4,
        18,
        "layers[0]",
        "Unexpected end of RON",
    ),
    (
        "wrong type",
        "(\n  version: 1,\n  layers: [(cut_off: \"wide\")],\n)",
        3,
        21,
        "layers[0].cut_off",
        "Expected float",
    ),
    (
        "unknown field",
        "(\n  version: 1,\n  layers: [(cutoff: 90.0)],\n)",
        3,
        13,
        "layers[0].cutoff",
        "Unexpected field named `cutoff`",
    ),
    (
        "duplicate field",
        "(\n  version: 1,\n  layers: [(offset: 1.0, offset: 2.0)],\n)",
        3,
        26,
        "layers[0].offset",
        "duplicate field named `offset`",
    ),
    (
        "NaN",
        "(\n  version: 1,\n  layers: [(), (fall_off: NaN)],\n)",
        3,
        17,
        "layers[1].fall_off",
        "NaN is not a finite number",
    ),
    (
        "f > c",
        "(\n  version: 1,\n  layers: [(fall_off: 120.0, cut_off: 100.0)],\n)",
        3,
        30,
        "layers[0].cut_off",
        "100° is out of range (allowed: fall_off (120°) ≤ value ≤ 180°)",
    ),
    (
        "negative angle",
        "(version: 1, layers: [(offset: -5.0)])",
        1,
        24,
        "layers[0].offset",
        "-5° is out of range",
    ),
    (
        "zero light direction",
        "(\n  version: 1,\n  layers: [\n    (),\n    (light: (0.0, 0.0, 0.0)),\n  ],\n)",
        5,
        6,
        "layers[1].light",
        "zero length",
    ),
    (
        "colour out of range",
        "(version: 1, background: (0.5, 1.5, 0.0))",
        1,
        14,
        "background",
        "1.5 is out of range (allowed: [0, 1])",
    ),
    (
        "bad colour",
        "(version: 1, background: \"#12345\")",
        1,
        27,
        "background",
        "Expected a colour",
    ),
    (
        "too many layers",
        "(version: 1, layers: [(), (), (), (), (), (), (), (), (), (), (), (), (), (), (), (), ()])",
        1,
        14,
        "layers",
        "17 layers, at most 16",
    ),
    (
        "bad version",
        "(version: 2, layers: [])",
        1,
        2,
        "version",
        "2 is not a supported format version (this build reads version 1)",
    ),
    (
        "missing version",
        "(layers: [])",
        1,
        12,
        "version",
        "Unexpected missing field named `version`",
    ),
    (
        "keys too close",
        "(version: 1, layers: [()], keys: (keys: [(direction: (0.0, 0.0, 1.0)), (direction: (0.0, 0.001, 1.0))]))",
        1,
        73,
        "keys.keys[1].direction",
        "keys[0] and keys[1] are",
    ),
    (
        "key profile",
        "(version: 1, layers: [(cut_off: 100.0)], keys: (keys: [(direction: (0.0, 0.0, 1.0), layers: [(fall_off: 120.0)])]))",
        1,
        94,
        "keys.keys[0].layers[0].cut_off",
        "100° is out of range",
    ),
    (
        "shape offset out of range",
        "(\n    version: 1,\n    layers: [(cut_off: 120.0, shape: (slope: 1.0, offset: 200.0))],\n)",
        3,
        51,
        "layers[0].shape.offset",
        "200° is out of range (allowed: −180° ≤ value ≤ 180°)",
    ),
    (
        "negative shape slope",
        "(\n    version: 1,\n    layers: [(cut_off: 120.0, shape: (slope: -1.0))],\n)",
        3,
        39,
        "layers[0].shape.slope",
        "-1 is out of range (allowed: [0, 1000000]",
    ),
    (
        "unknown shape field",
        "(version: 1, layers: [(shape: (slope: 1.0, convexx: (1.0, 1.0, 1.0)))])",
        1,
        44,
        "layers[0].shape.convexx",
        "Unexpected field named `convexx`",
    ),
    (
        "channel out of range",
        "(\n    version: 1,\n    layers: [(source: Channel(9))],\n)",
        3,
        15,
        "layers[0].source",
        "9 is out of range (allowed: 0 ..= 7)",
    ),
    (
        "zero illuminance limit",
        "(\n    version: 1,\n    layers: [(source: PointLights, max_intensity: 0.0)],\n)",
        3,
        36,
        "layers[0].max_intensity",
        "0 is out of range (allowed: (0, 1e12] lux)",
    ),
    (
        "NaN illuminance limit",
        "(version: 1, layers: [(source: Sun, max_intensity: NaN)])",
        1,
        37,
        "layers[0].max_intensity",
        "NaN is not a finite number",
    ),
    (
        "unknown combination",
        "(version: 1, layers: [(source: AllLights, combine: Min)])",
        1,
        52,
        "layers[0].combine",
        "Unexpected variant named `Min` in enum `LightCombine`, expected one of `Sum`, `Max`, or `Dominant`",
    ),
    (
        "unknown light source",
        "(version: 1, layers: [(source: Moon)])",
        1,
        32,
        "layers[0].source",
        "Unexpected variant named `Moon` in enum `LightSource`, expected one of `Frame`, `Sun`, `Channel`",
    ),
    (
        "keyed shape offset",
        "(version: 1, layers: [()], keys: (keys: [(direction: (0.0, 0.0, 1.0), layers: [(shape_offset: -190.0)])]))",
        1,
        81,
        "keys.keys[0].layers[0].shape_offset",
        "-190° is out of range",
    ),
    (
        "depth axis with near beyond far",
        "(version: 1, layers: [()], keys: (axis: (source: Depth(near: 5.0, far: 2.0), keys: [(at: 0.0)])))",
        1,
        67,
        "keys.axis.source.far",
        "2 is out of range (allowed: near (5) < value ≤ 1000000000)",
    ),
    (
        "NaN axis key position",
        "(version: 1, layers: [()], keys: (axis: (source: Value, keys: [(at: NaN)])))",
        1,
        65,
        "keys.axis.keys[0].at",
        "NaN is not a finite number",
    ),
    (
        "two axis keys at the same s",
        "(version: 1, layers: [()], keys: (axis: (source: Time(), keys: [(at: 0.5), (at: 0.5)])))",
        1,
        77,
        "keys.axis.keys[1].at",
        "0.5 is out of range (allowed: the previous key's at (0.5) < value",
    ),
    (
        "time axis with a per-pixel key source",
        "(version: 1, layers: [()], keys: (source: ViewInWorldPerPixel, keys: [(direction: (0.0, 0.0, 1.0))], axis: (source: Time(), keys: [(at: 0.0)])))",
        1,
        109,
        "keys.axis.source",
        "a Time or Value axis combines with per-draw key directions or none",
    ),
    (
        "unknown axis source",
        "(version: 1, layers: [()], keys: (axis: (source: Health, keys: [(at: 0.0)])))",
        1,
        50,
        "keys.axis.source",
        "Unexpected variant named `Health` in enum `AxisSource`",
    ),
    (
        "warp squareness out of range",
        "(version: 1, layers: [(shading: Specular, warp: (squareness: 1.5))])",
        1,
        50,
        "layers[0].warp.squareness",
        "1.5 is out of range (allowed: [0, 1])",
    ),
    (
        "warp split below zero",
        "(version: 1, layers: [(warp: (split: (-10.0, 0.0)))])",
        1,
        31,
        "layers[0].warp.split",
        "-10° is out of range",
    ),
    (
        "warp scale past its largest",
        "(version: 1, layers: [(warp: (scale: (1.0, 250.0)))])",
        1,
        31,
        "layers[0].warp.scale",
        "250 is out of range (allowed: [0, 100])",
    ),
    (
        "NaN warp rotation",
        "(version: 1, layers: [(warp: (rotation: NaN))])",
        1,
        31,
        "layers[0].warp.rotation",
        "NaN is not a finite number",
    ),
    (
        "ramp depth axis with far before near",
        "(version: 1, layers: [(ramp: (image: \"r.png\", axis: Depth(near: 2.0, far: 1.0)))])",
        1,
        70,
        "layers[0].ramp.axis.far",
        "1 is out of range (allowed: near (2) < value ≤ 1000000000)",
    ),
    (
        "ramp orientation exponent out of range",
        "(version: 1, layers: [(ramp: (image: \"r.png\", axis: Orientation(exponent: 0.0)))])",
        1,
        65,
        "layers[0].ramp.axis.exponent",
        "0 is out of range (allowed: [0.01, 100])",
    ),
    (
        "empty ramp image",
        "(version: 1, layers: [(ramp: (image: \"\"))])",
        1,
        31,
        "layers[0].ramp.image",
        "the image's asset path is empty",
    ),
    (
        "unknown ramp target",
        "(version: 1, layers: [(ramp: (image: \"r.png\", target: Alpha))])",
        1,
        55,
        "layers[0].ramp.target",
        "Unexpected variant named `Alpha`",
    ),
    (
        "shift map amount past 180°",
        "(version: 1, layers: [(shift_map: (image: \"m.png\", amount: 200.0))])",
        1,
        52,
        "layers[0].shift_map.amount",
        "200° is out of range",
    ),
    (
        "face shadow on a screen layer",
        "(version: 1, layers: [(shading: Screen, face_shadow: (image: \"f.png\"))])",
        1,
        41,
        "layers[0].face_shadow",
        "a diffuse or specular layer only",
    ),
    (
        "five distinct layer textures",
        "(version: 1, layers: [(ramp: (image: \"a.png\")), (ramp: (image: \"b.png\")), (matcap: (image: \"c.png\")), (mask_map: (image: \"a.png\")), (matcap: (image: \"e.png\"))])",
        1,
        143,
        "layers[4].matcap.image",
        "5 distinct layer textures (image, filter, addressing), at most 4 are supported",
    ),
    (
        "unknown warp field",
        "(version: 1, layers: [(warp: (shear: 0.5))])",
        1,
        31,
        "layers[0].warp.shear",
        "Unexpected field named `shear`",
    ),
];

#[test]
fn malformed_presets_say_what_and_where() {
    for &(name, text, line, col, path, message) in MALFORMED {
        let err = parse_preset(text, "presets/bad.badf.ron").expect_err(name);
        let shown = err.to_string();
        println!("{name}: {shown}");
        assert!(
            shown.starts_with(&format!("presets/bad.badf.ron:{line}:{col}: ")),
            "{name}: {shown}"
        );
        assert_eq!(err.path, path, "{name}: {shown}");
        assert!(err.message().contains(message), "{name}: {shown}");
    }
}

#[test]
fn files_round_trip_exactly() {
    let doc = PresetFile::from_ron(
        "(version: 1, name: \"x\", background: (0.1, 0.2, 0.30000000000000004, 0.7), layers: [(offset: 12.345678901234567, fall_off: 33.3, cut_off: 179.99999999999997, light: (1e-300, -2.5, 3.0))])",
    )
    .unwrap();
    let again = PresetFile::from_ron(&doc.to_ron()).unwrap();
    assert_eq!(doc, again);
}

/// The field reference in docs/presets.md is a preset that loads, keys and axis included.
#[test]
fn the_documented_field_reference_is_a_valid_preset() {
    let doc = std::fs::read_to_string("docs/presets.md").unwrap();
    let start = doc.find("```ron\n").expect("a RON block") + "```ron\n".len();
    let end = start + doc[start..].find("```").expect("its end");
    let p = parse_preset(&doc[start..end], "docs/presets.md").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(p.badf.layers.len(), 1);
    assert_eq!(p.keys.keys.len(), 2);
    assert_eq!(p.keys.axis.as_ref().map(|a| a.keys.len()), Some(2));
}
