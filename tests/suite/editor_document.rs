//! The editor's document without an app: layers added, removed, reordered, muted and soloed,
//! invalid edits refused with their field, isocurve drags, the isocurves and ray picking on a
//! mesh, and saving over a preset file keeping its comments and layout.

use crate::common;

use core::f64::consts::PI;
use std::path::Path;

use bevy::math::{DQuat, DVec3, Vec3};
use bevy::prelude::*;
use bevy_badf::editor::*;
use bevy_badf::meshes;
use bevy_badf::model::*;
use bevy_badf::preset::{Preset, PresetFile, parse_preset};
use common::editor::{highlight, temp_dir};

#[test]
fn layers_are_added_removed_reordered_muted_and_soloed() {
    let mut doc = EditorDocument::starter();
    let base = doc.preset().badf.layers[0].clone();
    assert_eq!(doc.add_layer(usize::MAX, highlight()).unwrap(), 1);
    assert_eq!(doc.selected_layer, Some(1));
    doc.add_layer(0, Layer::fill(Rgba::new(0.1, 0.2, 0.3, 1.0)))
        .unwrap();
    let shading = |d: &EditorDocument| -> Vec<ShadingType> {
        d.preset().badf.layers.iter().map(|l| l.shading).collect()
    };
    use ShadingType::*;
    assert_eq!(shading(&doc), [Diffuse, Diffuse, Specular]);
    assert_eq!(doc.preset().badf.layers[1], base);

    doc.move_layer(2, 0).unwrap();
    assert_eq!(shading(&doc), [Specular, Diffuse, Diffuse]);
    assert_eq!(doc.preset().badf.layers[2], base);

    doc.set_muted(2, true).unwrap();
    let shown = doc.displayed();
    assert_eq!(shown.badf.layers.len(), 2);
    assert!(!shown.badf.layers.contains(&base));
    assert_eq!(
        doc.preset().badf.layers.len(),
        3,
        "muting does not edit the file"
    );

    doc.set_solo(Some(0)).unwrap();
    assert_eq!(doc.displayed().badf.layers, [highlight()]);
    doc.set_solo(None).unwrap();

    // Removing a layer below the muted one keeps the mute on the same layer.
    doc.remove_layer(0).unwrap();
    assert_eq!(doc.preset().badf.layers[1], base);
    assert!(doc.is_muted(1) && !doc.is_muted(0));

    assert!(matches!(
        doc.remove_layer(7),
        Err(EditError::NoSuch {
            what: "layer",
            index: 7,
            count: 2
        })
    ));
    for _ in 0..MAX_LAYERS - 2 {
        doc.add_layer(0, highlight()).unwrap();
    }
    assert!(matches!(
        doc.add_layer(0, highlight()),
        Err(EditError::Full { max: 16, .. })
    ));
}

#[test]
fn an_invalid_edit_is_refused_with_its_field_and_range_and_changes_nothing() {
    let mut doc = EditorDocument::starter();
    let before = doc.preset().clone();
    let mut bad = before.badf.layers[0].clone();
    bad.light = DVec3::ZERO;
    let err = doc.set_layer(0, bad).unwrap_err().to_string();
    assert!(err.contains("layers[0].light"), "{err}");
    let mut bad = before.badf.layers[0].clone();
    bad.color.g = f64::NAN;
    let err = doc.set_layer(0, bad).unwrap_err().to_string();
    assert!(err.contains("layers[0].color"), "{err}");
    let mut bad = before.badf.layers[0].clone();
    bad.profile.fall_off = 3.5;
    let err = doc.set_layer(0, bad).unwrap_err().to_string();
    assert!(
        err.contains("layers[0].fall_off") && err.contains("180"),
        "{err}"
    );
    assert_eq!(doc.preset(), &before);
}

#[test]
fn dragging_one_isocurve_pushes_the_others_to_keep_their_order() {
    let p = Profile {
        offset: 0.2,
        fall_off: 0.6,
        cut_off: 1.0,
    };
    let moved = ProfileParam::Offset.set(p, 1.2);
    assert_eq!(
        (moved.offset, moved.fall_off, moved.cut_off),
        (1.2, 1.2, 1.2)
    );
    let moved = ProfileParam::CutOff.set(p, 0.1);
    assert_eq!(
        (moved.offset, moved.fall_off, moved.cut_off),
        (0.1, 0.1, 0.1)
    );
    let moved = ProfileParam::FallOff.set(p, 9.0);
    assert_eq!((moved.offset, moved.fall_off, moved.cut_off), (0.2, PI, PI));
    assert_eq!(ProfileParam::FallOff.set(p, f64::NAN), p, "NaN is ignored");
}

#[test]
fn isocurves_on_a_sphere_lie_where_u_equals_the_parameter() {
    let mesh = meshes::sphere(128, 64);
    let surface = SurfaceMesh::new(&mesh, &GlobalTransform::IDENTITY).unwrap();
    let light = DVec3::new(0.3, 0.4, 1.0).normalize();
    let badf = Badf {
        background: Rgba::BLACK,
        layers: vec![Layer {
            light,
            shading: ShadingType::Diffuse,
            profile: Profile {
                offset: 0.4,
                fall_off: 0.9,
                cut_off: 1.6,
            },
            color: Rgba::WHITE,
            blend: Blend::Add,
            shape: None,
            scene: Default::default(),
            color_source: Default::default(),
            warp: None,
            textures: Default::default(),
        }],
    };
    let ctx = EvalContext::default();
    let curves = surface.isocurves(&badf, 0, Vec3::new(0.0, 0.0, 5.0), &ctx, 0.0);
    assert_eq!(curves.len(), 3);
    for (param, segments) in &curves {
        let want = param.get(&badf.layers[0].profile);
        // A full circle on the sphere: its length is 2π sin(u).
        let length: f32 = segments.iter().map(|[a, b]| a.distance(*b)).sum();
        let circle = 2.0 * PI * want.sin();
        assert!(
            ((length as f64) - circle).abs() < 0.01 * circle,
            "{param:?}: length {length} vs {circle}"
        );
        for p in segments.iter().flatten() {
            let u = angle_between(p.as_dvec3().normalize(), light);
            assert!((u - want).abs() < 2e-3, "{param:?}: u = {u} vs {want}");
        }
    }
}

#[test]
fn a_ray_hits_the_surface_at_the_interpolated_normal() {
    let mesh = meshes::sphere(128, 64);
    let t = GlobalTransform::from(Transform::from_xyz(1.0, 0.0, 0.0).with_scale(Vec3::splat(2.0)));
    let surface = SurfaceMesh::new(&mesh, &t).unwrap();
    let (p, n) = surface
        .ray_hit(Vec3::new(1.6, 0.8, 10.0), -Vec3::Z)
        .unwrap();
    let want = Vec3::new(0.3, 0.4, (1.0f32 - 0.25).sqrt());
    assert!(n.distance(want) < 2e-3, "{n} vs {want}");
    assert!(
        p.distance(Vec3::new(1.0, 0.0, 0.0) + 2.0 * want) < 5e-3,
        "{p}"
    );
    assert!(
        surface
            .ray_hit(Vec3::new(4.0, 0.0, 10.0), -Vec3::Z)
            .is_none()
    );
    assert!(
        surface.ray_hit(Vec3::ZERO, Vec3::ZERO).is_none(),
        "a zero direction"
    );
}

/// A shipped preset's document and text.
fn open(name: &str) -> (EditorDocument, String) {
    let path = format!("assets/presets/{name}.badf.ron");
    let text = std::fs::read_to_string(&path).unwrap();
    (EditorDocument::open(path).unwrap(), text)
}

/// The comment lines of a text, trimmed.
fn comments(text: &str) -> Vec<&str> {
    let lines = text.lines().map(str::trim);
    lines.filter(|l| l.starts_with("//")).collect()
}

/// Asserts that `text` holds each of `has` and none of `lacks`.
fn check(text: &str, has: &[&str], lacks: &[&str]) {
    for part in has {
        assert!(text.contains(part), "no {part:?} in:\n{text}");
    }
    for part in lacks {
        assert!(!text.contains(part), "{part:?} in:\n{text}");
    }
}

/// Saves `doc` as `dir/name` and returns the text, with no unsaved changes left, checked to load
/// back (under another file name) as the document's preset to the round-off of the degree ↔
/// radian conversion: the same rotation, the same file but for numbers within a relative 1e-12.
fn save(doc: &mut EditorDocument, dir: &Path, name: &str) -> String {
    let path = doc.save(Some(&dir.join(name))).unwrap();
    assert!(!doc.is_dirty());
    let text = std::fs::read_to_string(path).unwrap();
    let back = parse_preset(&text, "elsewhere.badf.ron").unwrap_or_else(|e| panic!("{e}\n{text}"));
    let dot = back.frame.rotation.dot(doc.preset().frame.rotation).abs();
    assert!(1.0 - dot < 1e-12, "rotation differs:\n{text}");
    let file = |p: &Preset| {
        let mut p = p.clone();
        p.frame.rotation = DQuat::IDENTITY;
        PresetFile::from_preset(&p).to_ron()
    };
    let (g, w) = (file(&back), file(doc.preset()));
    let sep = |c: char| c.is_whitespace() || "(),[]:".contains(c);
    let (gt, wt) = (g.split(sep), w.split(sep));
    let close = |(a, b): (&str, &str)| match (a.parse::<f64>(), b.parse::<f64>()) {
        (Ok(x), Ok(y)) => (x - y).abs() <= 1e-12 * x.abs().max(1.0),
        _ => a == b,
    };
    let same = gt.clone().count() == wt.clone().count() && gt.zip(wt).all(close);
    assert!(same, "loaded back:\n{g}\nwanted:\n{w}\nfrom:\n{text}");
    text
}

#[test]
fn every_shipped_preset_keeps_its_text_through_an_edit_and_a_save() {
    let dir = temp_dir("keep_text");
    let mut names = Vec::new();
    for e in std::fs::read_dir("assets/presets").unwrap() {
        let file = e.unwrap().file_name().into_string().unwrap();
        names.extend(file.strip_suffix(".badf.ron").map(str::to_string));
    }
    assert!(names.len() >= 20, "{names:?}");
    for name in &names {
        let (mut doc, original) = open(name);
        assert_eq!(save(&mut doc, &dir, "same.badf.ron"), original, "{name}");
        // Turn the frame and recolour the top layer (beetle_sheen's has a shape whose
        // colours default to the layer's, so they must now be written).
        doc.rotate_frame(DQuat::from_rotation_y(0.3)).unwrap();
        let top = doc.preset().badf.layers.len() - 1;
        let mut layer = doc.preset().badf.layers[top].clone();
        layer.color = Rgba::new(0.5, 0.25, 0.125, 1.0);
        doc.set_layer(top, layer).unwrap();
        let text = save(&mut doc, &dir, "edited.badf.ron");
        assert_eq!(comments(&text), comments(&original), "{name}:\n{text}");
        // What was saved is what the next save writes over.
        assert_eq!(save(&mut doc, &dir, "edited.badf.ron"), text, "{name}");
        let reopened = EditorDocument::open(dir.join("edited.badf.ron")).unwrap();
        assert_eq!(reopened.to_ron(), text, "{name}");
    }
}

#[test]
fn cartoon_and_backlit_keys_keep_their_comment_blocks_and_untouched_lines() {
    let dir = temp_dir("comment_blocks");
    // cartoon: its first line explains it; the frame it leaves out is added on a line of its own.
    let (mut doc, original) = open("cartoon");
    doc.rotate_frame(DQuat::from_rotation_y(0.3)).unwrap();
    let text = save(&mut doc, &dir, "cartoon.badf.ron");
    assert!(text.starts_with("// Section 3.2: cartoon shading, τ = f = c: a hard step"));
    let lines: Vec<&str> = text.lines().collect();
    assert!(original.lines().all(|l| lines.contains(&l)), "{text}");
    assert_eq!(lines.len(), original.lines().count() + 1, "{text}");
    // 0.3 rad = 17.1887…°, kept by the editor as 17.19° (FRAME_ANGLE_STEP_DEGREES).
    check(lines[5], &["    frame: (rotation: (17.19, 0.0, 0.0)"], &[]);

    // backlit_keys: a three-line leading block, a comment above the frame; only the lines of
    // the frame and of the edited layer change.
    let (mut doc, original) = open("backlit_keys");
    doc.rotate_frame(DQuat::from_rotation_y(0.3)).unwrap();
    let mut layer = doc.preset().badf.layers[1].clone();
    layer.profile.cut_off = 70f64.to_radians();
    doc.set_layer(1, layer).unwrap();
    let text = save(&mut doc, &dir, "backlit.badf.ron");
    let (o, t): (Vec<&str>, Vec<&str>) = (original.lines().collect(), text.lines().collect());
    assert_eq!(t[..3], o[..3]);
    assert!(o[0].starts_with("// Figure 5: directional control"));
    assert_eq!(t.len(), o.len(), "{text}");
    let changed: Vec<usize> = (0..o.len()).filter(|&i| o[i] != t[i]).collect();
    assert_eq!(changed, [8, 11], "{text}");
    assert!(t[7].starts_with("    // The light seen from behind and above"));
    assert!(
        t[8].starts_with("    frame: (rotation: (167.19, "),
        "{text}"
    );
    check(t[11], &[" cut_off: 70.0", ", blend: Add),"], &[]);
}

#[test]
fn removing_a_layer_or_a_key_drops_its_comments_and_only_its() {
    let dir = temp_dir("remove");
    let (mut doc, original) = open("figure1");
    let layers = doc.preset().badf.layers.clone();
    doc.remove_layer(1).unwrap();
    let text = save(&mut doc, &dir, "figure1.badf.ron");
    let mut want = comments(&original);
    want.retain(|c| !c.starts_with("// Diffuse: half-Lambert"));
    assert_eq!(comments(&text), want, "{text}");
    let back = parse_preset(&text, "figure1.badf.ron").unwrap();
    assert_eq!(back.badf.layers, [0, 2, 3].map(|i| layers[i].clone()));

    // backlit_keys: the layer's values at the back key go with it; then the front key, and the
    // frame (back to its default, so left out with its comment).
    let (mut doc, original) = open("backlit_keys");
    doc.remove_layer(0).unwrap();
    doc.remove_key(0).unwrap();
    doc.edit(|p| p.frame.rotation = DQuat::IDENTITY).unwrap();
    let text = save(&mut doc, &dir, "backlit.badf.ron");
    let mut want = comments(&original);
    want.retain(|c| !c.starts_with("// The light seen from behind"));
    assert_eq!(comments(&text), want, "{text}");
    let kept = "(direction: (0.0, 0.0, -1.0), layers: [\n                (cut_off: 85.0,";
    let gone = ["(fall_off: 40.0, cut_off: 170.0", "cut_off: 150.0"];
    check(&text, &["0.08),\n    layers: [\n", kept], &gone);
    check(&text, &[], &["(direction: (0.0, 0.0, 1.0))"]);
}

#[test]
fn moving_a_layer_moves_its_comments_with_it() {
    let dir = temp_dir("move");
    let (mut doc, original) = open("figure1");
    let layers = doc.preset().badf.layers.clone();
    doc.move_layer(3, 0).unwrap();
    let text = save(&mut doc, &dir, "figure1.badf.ron");
    let c = comments(&text);
    assert!(c[2].starts_with("// Back-light"), "{text}");
    assert!(c[3].starts_with("// Fill"), "{text}");
    let moved = "on the right.\n        (light: (1.0, 0.25, -0.45), offset: 31.0,";
    check(&text, &[moved], &[]);
    let back = parse_preset(&text, "figure1.badf.ron").unwrap();
    assert_eq!(back.badf.layers, [3, 0, 1, 2].map(|i| layers[i].clone()));
    // Moved back after the save (which the layers' origins now refer to): the original text.
    doc.move_layer(0, 3).unwrap();
    assert_eq!(save(&mut doc, &dir, "figure1.badf.ron"), original);
}

#[test]
fn an_added_layer_is_written_readably_among_the_others() {
    let dir = temp_dir("add");
    // cartoon's one-line list is laid out one layer per line.
    let (mut doc, _) = open("cartoon");
    doc.add_layer(usize::MAX, highlight()).unwrap();
    let text = save(&mut doc, &dir, "cartoon.badf.ron");
    let old = "    layers: [\n        (light: (-0.6, 0.7, 0.4), offset: 70.0, ";
    let new = "(0.95, 0.55, 0.45)),\n        (shading: Specular, light: (0.0, 0.5, 1.0), ";
    // Defaults left out, as the shipped files do.
    let (end, defaults) = ("blend: Add),\n    ],\n)", ["offset: 0.0", "Diffuse"]);
    check(&text, &[old, new, end], &defaults);
    let new_lines = text.lines().skip_while(|l| !l.contains("Specular"));
    let short = new_lines.take(2).all(|l| l.chars().count() <= 100);
    assert!(short, "{text}");

    // figure1: a layer added at 2 goes between the diffuse layer and the specular's comment.
    let (mut doc, original) = open("figure1");
    doc.add_layer(2, highlight()).unwrap();
    let text = save(&mut doc, &dir, "figure1.badf.ron");
    assert_eq!(comments(&text), comments(&original));
    let new = "0.9)),\n        (shading: Specular, light: (0.0, 0.5, 1.0), fall_off: 11.4";
    let comment = "blend: Add),\n        // Specular: a highlight";
    check(&text, &[new, comment], &[]);
}

#[test]
fn hex_colours_stay_unless_changed_and_a_changed_one_is_written_as_a_colour() {
    let dir = temp_dir("hex");
    let original = "// Hex colours.\n(\n    version: 1,\n    background: \"#1a1a33\", // navy\n    \
                    layers: [\n        (color: \"#ff8000\"), // orange\n        (shading: Specular, \
                    color: \"#fff\", blend: Add),\n    ],\n)\n";
    std::fs::write(dir.join("hexes.badf.ron"), original).unwrap();
    let mut doc = EditorDocument::open(dir.join("hexes.badf.ron")).unwrap();
    // The file has no name: it is written (its default, the file's name, would change under
    // another file name), so the preset keeps it wherever it is saved.
    let named = original.replace("1,\n", "1,\n    name: \"hexes\",\n");
    assert_eq!(doc.to_ron(), named);
    let blue = Rgba::new(0.2, 0.4, 0.6, 1.0);
    doc.edit(|p| p.badf.background = blue).unwrap();
    // A comment that ends an item's line goes with it.
    doc.move_layer(0, 1).unwrap();
    let text = save(&mut doc, &dir, "saved.badf.ron");
    let name = "\n    version: 1,\n    name: \"hexes\",\n";
    let background = "\n    background: (0.2, 0.4, 0.6), // navy\n";
    let orange = "Add),\n        (color: \"#ff8000\"), // orange\n    ],";
    check(&text, &[name, background, orange, "\"#fff\""], &[]);
    let back = parse_preset(&text, "saved.badf.ron").unwrap();
    assert_eq!(back.badf.background, blue);
}

#[test]
fn a_light_binding_is_set_refused_out_of_range_and_saved_with_the_file() {
    let dir = temp_dir("binding");
    let (mut doc, original) = open("figure1");
    let before = doc.preset().clone();
    // A channel past the last is refused with the file's field and the range; nothing changes.
    let bad = SceneLight::from(LightSource::Channel(MAX_CHANNELS as u8));
    let err = doc.set_light_binding(1, bad).unwrap_err().to_string();
    assert!(
        err.contains("layers[1].source") && err.contains("0 ..= 7"),
        "{err}"
    );
    assert_eq!(doc.preset(), &before);
    assert!(!doc.is_dirty());
    assert!(matches!(
        doc.set_light_binding(4, SceneLight::default()),
        Err(EditError::NoSuch { index: 4, .. })
    ));

    // The diffuse layer on channel 3 without tint and shadows, the highlight on the sun.
    let channel = SceneLight {
        source: LightSource::Channel(3),
        tint: false,
        intensity: true,
        shadows: false,
        ..SceneLight::default()
    };
    doc.set_light_binding(1, channel).unwrap();
    doc.set_light_binding(2, LightSource::Sun.into()).unwrap();
    assert_eq!(doc.light_binding(1), Some(channel));
    let want = |i: usize, scene: SceneLight| Layer {
        scene,
        ..before.badf.layers[i].clone()
    };
    assert_eq!(doc.preset().badf.layers[1], want(1, channel));
    assert_eq!(
        doc.preset().badf.layers[2],
        want(2, LightSource::Sun.into())
    );
    assert!(doc.is_dirty());

    // Saved: the fields written on the layers' own lines, the rest of the text kept.
    let text = save(&mut doc, &dir, "bound.badf.ron");
    assert_eq!(comments(&text), comments(&original), "{text}");
    let (o, t): (Vec<&str>, Vec<&str>) = (original.lines().collect(), text.lines().collect());
    assert_eq!(t.len(), o.len(), "{text}");
    let changed: Vec<usize> = (0..o.len()).filter(|&i| o[i] != t[i]).collect();
    assert_eq!(changed, [10, 13], "{text}");
    check(
        t[10],
        &["source: Channel(3)", "tint: false", "shadows: false"],
        &["intensity"],
    );
    check(t[13], &["source: Sun"], &["tint", "intensity", "shadows"]);
    // Reloaded: the same layers.
    let back = EditorDocument::open(dir.join("bound.badf.ron")).unwrap();
    assert_eq!(back.preset().badf.layers, doc.preset().badf.layers);

    // Back to the frame: the fields go, and the file is the original again.
    doc.set_light_binding(1, SceneLight::default()).unwrap();
    doc.set_light_binding(2, SceneLight::default()).unwrap();
    assert_eq!(doc.preset(), &before);
    assert_eq!(save(&mut doc, &dir, "bound.badf.ron"), original);
}

#[test]
fn a_bound_presets_binding_is_changed_in_place_and_removed_with_its_flags() {
    let dir = temp_dir("rebind");
    let (mut doc, original) = open("game_scene");
    // The sun's toon band to every point light (its flags kept), the sky back to the frame.
    let sun = doc.light_binding(2).unwrap();
    assert_eq!(sun, LightSource::Sun.into());
    let points = SceneLight {
        source: LightSource::PointLights,
        intensity: false,
        ..sun
    };
    doc.set_light_binding(2, points).unwrap();
    doc.set_light_binding(1, SceneLight::default()).unwrap();
    let text = save(&mut doc, &dir, "game.badf.ron");
    assert_eq!(comments(&text), comments(&original), "{text}");
    let (o, t): (Vec<&str>, Vec<&str>) = (original.lines().collect(), text.lines().collect());
    let changed: Vec<usize> = (0..o.len()).filter(|&i| o[i] != t[i]).collect();
    assert_eq!(changed, [20, 23], "{text}");
    check(
        t[20],
        &["(offset: 0.0, fall_off: 90.0"],
        &["source", "shadows"],
    );
    check(
        t[23],
        &["(source: PointLights, intensity: false, offset: 78.0"],
        &[],
    );
    let back = EditorDocument::open(dir.join("game.badf.ron")).unwrap();
    assert_eq!(back.preset().badf.layers, doc.preset().badf.layers);
    assert_eq!(back.light_binding(1), Some(SceneLight::default()));
}

/// The torches' layer of `game_scene` (`combine: Max, max_intensity: 6000.0`) set to
/// `Dominant` without a limit: only its first line changes (the two fields gone, the
/// comments kept), the status names the binding, and the file loads back as the document.
#[test]
fn a_per_light_layers_combination_and_limit_are_edited_in_place() {
    let dir = temp_dir("combine");
    let (mut doc, original) = open("game_scene");
    let torches = doc.light_binding(4).unwrap();
    assert_eq!(torches.combine, LightCombine::Max);
    assert_eq!(torches.max_intensity, Some(6000.0));
    assert_eq!(binding_name(&torches), "All lights (Max, ≤ 6000 lux)");
    let dominant = SceneLight {
        combine: LightCombine::Dominant,
        max_intensity: None,
        ..torches
    };
    assert_eq!(binding_name(&dominant), "All lights (Dominant)");
    doc.set_light_binding(4, dominant).unwrap();
    let text = save(&mut doc, &dir, "game.badf.ron");
    assert_eq!(comments(&text), comments(&original), "{text}");
    let (o, t): (Vec<&str>, Vec<&str>) = (original.lines().collect(), text.lines().collect());
    let changed: Vec<usize> = (0..o.len()).filter(|&i| o[i] != t[i]).collect();
    assert_eq!(changed.len(), 1, "{text}");
    check(
        t[changed[0]],
        &["(source: AllLights, combine: Dominant, offset: 20.0"],
        &["max_intensity", "Max"],
    );
    let back = EditorDocument::open(dir.join("game.badf.ron")).unwrap();
    assert_eq!(back.preset().badf.layers, doc.preset().badf.layers);
    assert_eq!(back.light_binding(4), Some(dominant));
}

#[test]
fn a_binding_is_the_base_layers_even_with_a_key_selected() {
    let (mut doc, _) = open("backlit_keys");
    let keys = doc.preset().keys.clone();
    doc.select_key(Some(1)).unwrap();
    doc.set_light_binding(0, LightSource::Sun.into()).unwrap();
    assert_eq!(doc.preset().badf.layers[0].scene.source, LightSource::Sun);
    assert_eq!(doc.layer_view(0).unwrap().scene.source, LightSource::Sun);
    assert_eq!(doc.preset().keys, keys, "bindings are not keyed");
    // The panel's edit of the layer as shown at the key, with its binding changed: the binding
    // goes to the base layer, the key keeps its values.
    let mut layer = doc.layer_view(1).unwrap();
    layer.scene = SceneLight::from(LightSource::AllLights);
    doc.set_layer(1, layer).unwrap();
    assert_eq!(
        doc.preset().badf.layers[1].scene.source,
        LightSource::AllLights
    );
    assert_eq!(doc.preset().keys, keys);
}

#[test]
fn a_sun_bound_layer_has_the_u_of_its_fixed_light_equivalent() {
    let to_sun = DVec3::new(-0.4, 0.8, 0.45);
    let lit = LitPoint {
        sun: Some(LightSample {
            direction: to_sun.normalize(),
            color: [1.0; 3],
            illuminance: DEFAULT_REFERENCE_ILLUMINANCE,
            in_range: true,
            visibility: 1.0,
        }),
        ..Default::default()
    };
    let profile = Profile {
        offset: 0.2,
        fall_off: 1.0,
        cut_off: 2.2,
    };
    let rotation = DQuat::from_euler(bevy::math::EulerRot::YXZ, 0.7, -0.3, 0.2);
    let world_from_view = DQuat::from_euler(bevy::math::EulerRot::YXZ, -0.4, 0.25, 0.0);
    for shading in ShadingType::ALL {
        for frame in [
            IlluminationFrame::world(rotation),
            IlluminationFrame::view(rotation),
        ] {
            let ctx = EvalContext {
                frame,
                world_from_view,
            };
            let layer = Layer::new(DVec3::X, shading, profile, Rgba::WHITE, Blend::Add)
                .unwrap()
                .lit_by(LightSource::Sun);
            let fixed = fixed_light_equivalent(&layer, to_sun, &ctx);
            assert_eq!(fixed.scene, SceneLight::default());
            let bound = Badf::new(Rgba::BLACK, vec![layer]).unwrap();
            let fixed = Badf::new(Rgba::BLACK, vec![fixed]).unwrap();
            let v = world_from_view * DVec3::new(0.1, -0.2, 1.0);
            let mut varied = 0.0f64;
            for k in 0..400 {
                // A Fibonacci sphere of normals.
                let z = 1.0 - 2.0 * (k as f64 + 0.5) / 400.0;
                let phi = k as f64 * 2.399963229728653;
                let r = (1.0 - z * z).sqrt();
                let n = DVec3::new(r * phi.cos(), r * phi.sin(), z);
                let a = bound.eval_lit(n, v, 0.0, &ctx, &lit);
                let b = fixed.eval(n, v, &ctx);
                assert!(
                    (a[0] - b[0]).abs() < 1e-9,
                    "{shading:?} {:?} at {n}: {a:?} vs {b:?}",
                    frame.space
                );
                varied = varied.max(a[0]);
            }
            assert!(varied > 0.5, "{shading:?}: the layer shows");
        }
    }
}

/// A frame turned in the editor is saved with its angles as the editor keeps them, multiples
/// of 0.01° (`110.99`, not `110.98622192035255`), and loads back as the same rotation: the
/// round trip is exact to that precision, and a second save writes the same text.
#[test]
fn a_turned_frame_is_saved_to_a_hundredth_of_a_degree_and_loads_back_the_same() {
    let dir = temp_dir("frame_angles");
    let (mut doc, _) = open("cartoon");
    for turn in [
        DQuat::from_euler(bevy::math::EulerRot::YXZ, 1.937, -0.4123, 0.0807),
        DQuat::from_rotation_x(0.123_456_789),
        DQuat::from_rotation_z(-2.5),
    ] {
        doc.rotate_frame(turn).unwrap();
    }
    let turned = doc.preset().frame.rotation;
    let text = save(&mut doc, &dir, "turned.badf.ron");
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("frame:"))
        .expect("the frame is written");
    let inside = line
        .split("rotation: (")
        .nth(1)
        .expect("a rotation")
        .split(')')
        .next();
    let angles: Vec<f64> = inside
        .unwrap()
        .split(',')
        .map(|a| a.trim().parse().expect("a number"))
        .collect();
    assert_eq!(angles.len(), 3, "{line}");
    let mut nonzero = 0;
    for a in &angles {
        let hundredths = a * 100.0;
        assert!(
            (hundredths - hundredths.round()).abs() < 1e-6,
            "{a} in {line}"
        );
        let decimals = a.to_string().split('.').nth(1).map_or(0, str::len);
        assert!(
            decimals <= 2,
            "{a} written with {decimals} decimals: {line}"
        );
        nonzero += usize::from(*a != 0.0);
    }
    assert!(nonzero >= 2, "{line}");
    let back = parse_preset(&text, "turned.badf.ron").unwrap();
    let dot = back.frame.rotation.dot(turned).abs();
    assert!(
        1.0 - dot < 1e-13,
        "{:?} against {turned:?}",
        back.frame.rotation
    );
    assert_eq!(save(&mut doc, &dir, "turned.badf.ron"), text);
    let reopened = EditorDocument::open(dir.join("turned.badf.ron")).unwrap();
    assert_eq!(reopened.to_ron(), text);
}

/// A warped layer's isocurves follow its warp (on a mesh with tangents): every point of every
/// curve has u' (the reference at the sphere's analytic tangent) at the curve's level, and the
/// warp moves them (a square shape: the offset's curve is longer than the unwarped circle).
#[test]
fn a_warped_layers_isocurves_follow_the_warp() {
    let mesh = meshes::sphere_y(128, 64);
    let surface = SurfaceMesh::new(&mesh, &GlobalTransform::IDENTITY).unwrap();
    assert!(surface.tangents.is_some());
    let light = DVec3::new(0.2, 0.3, 1.0).normalize();
    let layer = Layer::new(
        light,
        ShadingType::Diffuse,
        Profile::new(0.3, 0.5, 0.7).unwrap(),
        Rgba::WHITE,
        Blend::Add,
    )
    .unwrap();
    let warp = Warp {
        squareness: 1.0,
        rotation: 0.3,
        ..Warp::IDENTITY
    };
    let warped = Badf::new(Rgba::BLACK, vec![layer.clone().with_warp(warp)]).unwrap();
    let plain = Badf::new(Rgba::BLACK, vec![layer]).unwrap();
    let ctx = EvalContext::default();
    let eye = Vec3::new(0.0, 0.0, 5.0);
    let curves = surface.isocurves(&warped, 0, eye, &ctx, 0.0);
    let plain_curves = surface.isocurves(&plain, 0, eye, &ctx, 0.0);
    let (mut checked, mut close) = (0, 0);
    for ((param, segments), (_, round)) in curves.iter().zip(&plain_curves) {
        let want = param.get(&warped.layers[0].profile);
        for p in segments.iter().flatten() {
            let n = p.as_dvec3().normalize();
            let point = SurfacePoint::new(n, (eye - *p).as_dvec3())
                .with_tangent(meshes::sphere_y_tangent(n));
            let u = warped.layer_parameter_at(0, &point, &ctx).unwrap();
            // Crossings are interpolated linearly along the mesh's edges (0.05 rad long), and
            // the square's corners are kinks of u': close there, exact on the sides.
            assert!((u - want).abs() < 0.03, "{param:?}: u' = {u} vs {want}");
            close += usize::from((u - want).abs() < 2e-3);
            checked += 1;
        }
        let length = |s: &[[Vec3; 2]]| s.iter().map(|[a, b]| a.distance(*b)).sum::<f32>();
        // A square of half-width r is 4/π times as long as the circle of radius r.
        let ratio = length(segments) / length(round);
        assert!((ratio - 4.0 / PI as f32).abs() < 0.05, "{param:?}: {ratio}");
    }
    assert!(checked > 300, "{checked} points checked");
    assert!(
        close * 10 >= checked * 8,
        "{close} of {checked} within 2e-3 rad"
    );
}

/// A warp set in the editor: kept on the base layer even with a key selected (warps are not
/// keyed), saved as only its non-default steps on the layer's own line (the rest of the file
/// kept), read back the same, and an out-of-range step refused with its field and range.
#[test]
fn a_warp_is_edited_on_the_base_layer_and_saved_on_its_line() {
    let dir = temp_dir("warp");
    let (mut doc, original) = open("backlit_keys");
    let keys = doc.preset().keys.clone();
    doc.select_key(Some(1)).unwrap();
    let mut layer = doc.layer_view(1).unwrap();
    let warp = Warp {
        squareness: 1.0,
        rotation: 30f64.to_radians(),
        ..Warp::IDENTITY
    };
    layer.warp = Some(warp);
    doc.set_layer(1, layer.clone()).unwrap();
    assert_eq!(doc.preset().badf.layers[1].warp, Some(warp));
    assert_eq!(doc.preset().keys, keys, "a warp is not keyed");
    let text = save(&mut doc, &dir, "warped.badf.ron");
    let (o, t): (Vec<&str>, Vec<&str>) = (original.lines().collect(), text.lines().collect());
    assert_eq!(t.len(), o.len(), "{text}");
    let changed: Vec<usize> = (0..o.len()).filter(|&i| o[i] != t[i]).collect();
    assert_eq!(changed.len(), 1, "{text}");
    let line = t[changed[0]];
    // Only the steps set (the angle in degrees, to the last bits of the conversion).
    let warp_text = &line[line.find("warp: (").expect("the warp on the layer's line")..];
    assert!(
        warp_text.starts_with("warp: (rotation: 29.99")
            || warp_text.starts_with("warp: (rotation: 30"),
        "{line}"
    );
    assert!(warp_text.ends_with(", squareness: 1.0)),"), "{line}");
    let back = parse_preset(&text, "warped.badf.ron").unwrap();
    let got = back.badf.layers[1].warp.unwrap();
    assert!((got.rotation - warp.rotation).abs() < 1e-12);
    assert_eq!(
        (got.squareness, got.scale, got.split),
        (1.0, warp.scale, warp.split)
    );

    layer.warp = Some(Warp {
        scale: bevy::math::DVec2::new(1.0, -1.0),
        ..warp
    });
    let before = doc.preset().clone();
    let err = doc.set_layer(1, layer).unwrap_err().to_string();
    assert!(
        err.contains("layers[1].warp.scale") && err.contains("[0, 100]"),
        "{err}"
    );
    assert_eq!(doc.preset(), &before);
}

/// A texture picked at a key goes to the base layer (textures are never keyed) and is saved on
/// the layer's line; a bad axis is refused with its field and range, the document unchanged.
#[test]
fn layer_textures_are_edited_on_the_base_layer_and_saved_on_its_line() {
    let dir = temp_dir("textures");
    let (mut doc, original) = open("backlit_keys");
    let keys = doc.preset().keys.clone();
    doc.select_key(Some(1)).unwrap();
    let mut layer = doc.layer_view(0).unwrap();
    layer.textures.ramp = Some(Ramp {
        image: "textures/ramps/toon_bands.png".into(),
        filter: TextureFilter::Nearest,
        target: RampTarget::Color,
        axis: RampAxis::Orientation { exponent: 2.0 },
    });
    layer.textures.matcap = Some(MatCap {
        image: "textures/matcaps/clay.png".into(),
        filter: TextureFilter::Linear,
    });
    doc.set_layer(0, layer.clone()).unwrap();
    assert_eq!(doc.preset().badf.layers[0].textures, layer.textures);
    assert_eq!(doc.preset().keys, keys, "textures are not keyed");
    let text = save(&mut doc, &dir, "textured.badf.ron");
    let (o, t): (Vec<&str>, Vec<&str>) = (original.lines().collect(), text.lines().collect());
    // The layer's line, wrapped past 100 columns onto a second; every other line kept.
    let at = (0..o.len())
        .find(|&i| o[i] != t[i])
        .expect("a changed line");
    assert_eq!(t.len(), o.len() + 1, "{text}");
    assert_eq!(o[..at], t[..at]);
    assert_eq!(o[at + 1..], t[at + 2..], "{text}");
    let line = format!("{} {}", t[at], t[at + 1].trim_start());
    assert!(line.starts_with(o[at].trim_end_matches("),")), "{line}");
    assert!(
        line.contains(
            "ramp: (image: \"textures/ramps/toon_bands.png\", filter: Nearest, axis: \
             Orientation(exponent: 2.0))"
        ) && line.contains("matcap: (image: \"textures/matcaps/clay.png\")"),
        "only the set fields: {line}"
    );
    let back = parse_preset(&text, "textured.badf.ron").unwrap();
    assert_eq!(back.badf.layers[0].textures, layer.textures);

    layer.textures.ramp.as_mut().unwrap().axis = RampAxis::Depth {
        near: 5.0,
        far: 2.0,
    };
    let before = doc.preset().clone();
    let err = doc.set_layer(0, layer).unwrap_err().to_string();
    assert!(
        err.contains("layers[0].ramp.axis.far") && err.contains("near (5)"),
        "{err}"
    );
    assert_eq!(doc.preset(), &before);
}
