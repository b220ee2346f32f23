//! The editor's state, driven through its ECS API (`EditorAction` messages) as the `editor`
//! example's UI drives it: an isocurve dragged over the rendered surface to a given τ; mute and
//! solo; keys added at the current direction; a layer bound to the scene's sun; save, reload,
//! and the unsaved-change protection.
//! The GPU image of the edited swatch is compared with the f64 reference of the document.

use crate::common;

use bevy::math::{DQuat, DVec3, Vec3};
use bevy::prelude::*;
use bevy_badf::editor::*;
use bevy_badf::headless::{
    Headless, SheetLights, SwatchScene, SwatchSheet, Tolerance, compare_lit,
};
use bevy_badf::lights::BadfSun;
use bevy_badf::material::{BadfMaterial, KeyWeightImages};
use bevy_badf::model::*;
use bevy_badf::preset::{PresetFile, parse_preset};
use common::editor::{highlight, temp_dir};

/// A headless app with the editor, a 128-px swatch showing the document, and the swatch camera
/// as the editor's camera.
fn editor_app(doc: EditorDocument) -> (Headless, SwatchSheet, SwatchScene) {
    let mut app = Headless::quiet_with(|app| {
        app.add_plugins(BadfEditorPlugin);
    });
    let sheet = SwatchSheet::single(128);
    let material = BadfMaterial::new(doc.preset().badf.clone()).unwrap();
    app.world_mut().insert_resource(BadfEditor::new(doc));
    let scene = sheet.spawn(app.world_mut(), vec![material]);
    app.world_mut()
        .entity_mut(scene.swatches[0])
        .insert(EditorTarget);
    app.world_mut()
        .entity_mut(scene.camera)
        .insert(EditorCamera);
    (app, sheet, scene)
}

fn act(app: &mut Headless, action: EditorAction) -> EditorStatus {
    app.world_mut().write_message(action);
    app.update();
    app.world()
        .resource::<BadfEditor>()
        .status
        .clone()
        .expect("a status")
}

/// Adds the highlight layer on top, as the panel's "Add layer" does.
fn add_highlight(app: &mut Headless) -> EditorStatus {
    act(
        app,
        EditorAction::AddLayer {
            index: None,
            layer: highlight(),
        },
    )
}

fn editor(app: &Headless) -> &BadfEditor {
    app.world().resource::<BadfEditor>()
}

/// The GPU image of the swatch against the f64 reference of what the editor displays.
fn assert_renders_the_document(app: &mut Headless, sheet: &SwatchSheet, scene: &SwatchScene) {
    let image = app.capture(&scene.target).unwrap();
    let shown = editor(app).document.displayed();
    let cmp = common::compare_sheet(&image, sheet, 0.97, 0.02, 2.5 / 255.0, |_| {
        Some((
            shown.badf.clone(),
            EvalContext {
                frame: shown.frame,
                world_from_view: DQuat::IDENTITY,
            },
        ))
    })
    .unwrap();
    cmp.assert_clean(sheet.interior_pixels(0.97));
}

#[test]
fn the_editor_drags_an_isocurve_saves_and_reloads() {
    let dir = temp_dir("drag");
    let (mut app, sheet, scene) = editor_app(EditorDocument::starter());

    // Add a highlight on top, then turn the frame a little, as a drag on the viewport does.
    let status = add_highlight(&mut app);
    assert_eq!(status, EditorStatus::Done("added layer 1".into()));
    act(
        &mut app,
        EditorAction::RotateFrame(DQuat::from_rotation_y(0.3)),
    );
    act(&mut app, EditorAction::SelectLayer(Some(0)));
    assert_renders_the_document(&mut app, &sheet, &scene);

    // Drag the base layer's offset isocurve onto the surface point under pixel (88, 40): the
    // editor reads u there by casting the pixel's ray onto the mesh.
    let mesh = app
        .world()
        .resource::<Assets<Mesh>>()
        .get(&scene.mesh)
        .unwrap()
        .clone();
    let transform = *app
        .world()
        .get::<GlobalTransform>(scene.swatches[0])
        .unwrap();
    let surface = SurfaceMesh::new(&mesh, &transform).unwrap();
    let (px, py) = (88u32, 40u32);
    let origin = Vec3::new(
        (px as f32 + 0.5) / 64.0 - 1.0,
        1.0 - (py as f32 + 0.5) / 64.0,
        5.0,
    );
    let hit = surface.ray_hit_point(origin, -Vec3::Z).unwrap();
    let (point, normal) = (hit.point, hit.normal);
    let (_, analytic) = sheet.normal_at(px, py, 1.0).unwrap();
    assert!(normal.as_dvec3().distance(analytic) < 2e-3);
    let doc = &editor(&app).document;
    let ctx = EvalContext {
        frame: doc.preset().frame,
        world_from_view: DQuat::IDENTITY,
    };
    let one = Badf {
        background: Rgba::BLACK,
        layers: vec![doc.layer_view(0).unwrap()],
    };
    let tau = parameter_at(&one, 0, &hit, Vec3::new(point.x, point.y, 5.0), &ctx).unwrap();
    let want_tau = angle_between(analytic, ctx.frame.to_space(one.layers[0].light_dir()));
    assert!((tau - want_tau).abs() < 2e-3, "{tau} vs {want_tau}");
    act(
        &mut app,
        EditorAction::DragIsocurve {
            layer: 0,
            param: ProfileParam::Offset,
            value: tau,
        },
    );
    let layer = &editor(&app).document.preset().badf.layers[0];
    assert_eq!(layer.profile.offset, tau);
    assert!(layer.profile.fall_off >= tau && layer.profile.cut_off >= layer.profile.fall_off);
    assert_renders_the_document(&mut app, &sheet, &scene);

    // Save, then check the file: the dragged offset in degrees, both layers, the frame.
    let path = dir.join("dragged.badf.ron");
    assert!(editor(&app).document.is_dirty());
    let status = act(&mut app, EditorAction::Save(Some(path.clone())));
    assert_eq!(
        status,
        EditorStatus::Done(format!("saved {}", path.display()))
    );
    assert!(!editor(&app).document.is_dirty());
    let text = std::fs::read_to_string(&path).unwrap();
    let file = PresetFile::from_ron(&text).unwrap();
    assert_eq!(file.layers.len(), 2);
    assert!(
        (file.layers[0].offset - tau.to_degrees()).abs() < 1e-9,
        "{text}"
    );
    assert_eq!(file.layers[1].shading, ShadingType::Specular);
    let reloaded = parse_preset(&text, "dragged.badf.ron").unwrap();
    assert!((reloaded.badf.layers[0].profile.offset - tau).abs() < 1e-12);
    // (Compared by the dot product: `angle_between` is an acos, good to only ~1e-8 near 0.)
    // The editor keeps the turned frame's angles to 0.01° (round_frame_rotation).
    let dot = reloaded
        .frame
        .rotation
        .dot(bevy_badf::preset::round_frame_rotation(
            DQuat::from_rotation_y(0.3),
        ))
        .abs();
    assert!(1.0 - dot < 1e-12, "{:?}", reloaded.frame.rotation);

    // Reload through the editor: same preset, no unsaved changes.
    act(
        &mut app,
        EditorAction::Load {
            path: path.clone(),
            discard: false,
        },
    );
    assert!(!editor(&app).document.is_dirty());
    assert_eq!(editor(&app).document.preset().badf.layers.len(), 2);
    assert_renders_the_document(&mut app, &sheet, &scene);
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn muted_and_soloed_layers_change_the_render_not_the_file() {
    let (mut app, sheet, scene) = editor_app(EditorDocument::starter());
    add_highlight(&mut app);
    act(
        &mut app,
        EditorAction::SetMuted {
            layer: 0,
            muted: true,
        },
    );
    assert_renders_the_document(&mut app, &sheet, &scene);
    let m = app.world().resource::<Assets<BadfMaterial>>();
    let m = m.get(&scene.materials[0]).unwrap();
    assert_eq!(m.badf.layers, [highlight()]);
    act(
        &mut app,
        EditorAction::SetMuted {
            layer: 0,
            muted: false,
        },
    );
    act(&mut app, EditorAction::SetSolo(Some(0)));
    assert_renders_the_document(&mut app, &sheet, &scene);
    assert_eq!(editor(&app).document.preset().badf.layers.len(), 2);
    assert!(editor(&app).document.to_ron().contains("Specular"));
}

#[test]
fn unsaved_changes_are_kept_until_the_user_confirms() {
    let dir = temp_dir("confirm");
    let other = dir.join("other.badf.ron");
    std::fs::copy("assets/presets/cartoon.badf.ron", &other).unwrap();
    let (mut app, _, _) = editor_app(EditorDocument::starter());
    // Untouched, the starting document opens another without asking.
    assert!(!editor(&app).document.is_dirty());
    add_highlight(&mut app);

    act(
        &mut app,
        EditorAction::Load {
            path: other.clone(),
            discard: false,
        },
    );
    assert_eq!(
        editor(&app).document.preset().badf.layers.len(),
        2,
        "not loaded yet"
    );
    assert!(editor(&app).pending.is_some());
    act(&mut app, EditorAction::Cancel);
    assert!(editor(&app).pending.is_none());
    assert_eq!(editor(&app).document.preset().badf.layers.len(), 2);

    act(&mut app, EditorAction::Quit { discard: false });
    assert!(
        editor(&app).pending.is_some(),
        "quit waits for confirmation"
    );
    act(&mut app, EditorAction::Cancel);

    act(
        &mut app,
        EditorAction::Load {
            path: other.clone(),
            discard: false,
        },
    );
    act(&mut app, EditorAction::Confirm);
    assert_eq!(editor(&app).document.preset().name, "Cartoon");
    assert!(!editor(&app).document.is_dirty());

    // A broken file is reported with its position, and the document stays.
    let broken = dir.join("broken.badf.ron");
    std::fs::write(&broken, "(version: 1, layers: [(offset: 500.0)])").unwrap();
    let status = act(
        &mut app,
        EditorAction::Load {
            path: broken.clone(),
            discard: true,
        },
    );
    let EditorStatus::Failed(message) = status else {
        panic!("{status:?}")
    };
    assert!(
        message.contains("broken.badf.ron:1:") && message.contains("offset"),
        "{message}"
    );
    assert_eq!(editor(&app).document.preset().name, "Cartoon");
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn a_key_is_added_at_the_current_direction_and_edited_there() {
    let (mut app, sheet, scene) = editor_app(EditorDocument::starter());
    // The swatch camera looks down −Z with +Y up; the frame's main light is +Z: ω = +Z.
    let status = act(&mut app, EditorAction::AddKeyHere);
    assert!(
        matches!(&status, EditorStatus::Done(m) if m.starts_with("added key 0")),
        "{status:?}"
    );
    let key = &editor(&app).document.preset().keys.keys[0];
    assert!(
        key.direction.distance(DVec3::Z) < 1e-9,
        "{:?}",
        key.direction
    );
    // A second key from behind: selecting it turns the frame so that its direction is the
    // current one; back to key 0, then edit the layer's colour there only.
    act(&mut app, EditorAction::AddKey(-DVec3::Z));
    act(&mut app, EditorAction::SelectKey(Some(1)));
    let frame = editor(&app).document.preset().frame;
    assert!((frame.rotation * DVec3::Z).distance(-DVec3::Z) < 1e-9);
    act(&mut app, EditorAction::SelectKey(Some(0)));
    let frame = editor(&app).document.preset().frame;
    assert!((frame.rotation * DVec3::Z).distance(DVec3::Z) < 1e-9);
    let mut layer = editor(&app).document.layer_view(0).unwrap();
    layer.color = Rgba::new(0.2, 0.9, 0.3, 1.0);
    act(&mut app, EditorAction::SetLayer { index: 0, layer });
    let doc = &editor(&app).document;
    assert_eq!(
        doc.preset().keys.keys[0].layers[0].color,
        Some(Rgba::new(0.2, 0.9, 0.3, 1.0))
    );
    assert_eq!(
        doc.preset().keys.keys[0].layers[0].offset,
        None,
        "only what changed is keyed"
    );
    assert_ne!(
        doc.preset().badf.layers[0].color,
        Rgba::new(0.2, 0.9, 0.3, 1.0)
    );
    // At ω = key 0 the keyed material draws key 0's colour (weights solved off-frame).
    let text = doc.to_ron();
    assert!(text.contains("keys"), "{text}");
    wait_for_weights(&mut app, &scene);
    let image = app.capture(&scene.target).unwrap();
    let centre = ((64 * 128 + 64) * 4) as usize;
    let data = image.data.as_ref().unwrap();
    let keyed = doc_color_at_centre(&app);
    for k in 0..3 {
        let got = data[centre + k] as f64 / 255.0;
        assert!(
            (got - keyed[k]).abs() < 3.0 / 255.0,
            "channel {k}: {got} vs {}",
            keyed[k]
        );
    }
    let _ = sheet;
}

/// Runs frames until the key weights of the swatch's material are solved.
fn wait_for_weights(app: &mut Headless, scene: &SwatchScene) {
    app.run_until("the key weights solved", |w| {
        let keys = &w
            .resource::<Assets<BadfMaterial>>()
            .get(&scene.materials[0])
            .unwrap()
            .keys;
        w.resource::<KeyWeightImages>().get(keys).is_some()
    })
    .unwrap();
}

/// The reference colour at the swatch centre (n = v = +Z) of the keyed document at ω = +Z.
fn doc_color_at_centre(app: &Headless) -> [f64; 4] {
    let p = editor(app).document.preset().clone();
    let keyed = bevy_badf::keys::KeyedBadf::new(p.badf.clone(), p.keys.clone()).unwrap();
    let ctx = EvalContext {
        frame: p.frame,
        world_from_view: DQuat::IDENTITY,
    };
    keyed.eval(DVec3::Z, DVec3::Z, &ctx, DQuat::IDENTITY)
}

#[test]
fn a_layer_bound_to_the_sun_is_lit_by_it_and_a_bad_channel_is_refused() {
    let dir = temp_dir("bind");
    let (mut app, sheet, scene) = editor_app(EditorDocument::starter());
    let rotation = Quat::from_euler(EulerRot::YXZ, -0.6, 0.5, 0.0);
    app.world_mut().spawn((
        DirectionalLight::default(),
        BadfSun,
        Transform::from_rotation(rotation),
    ));
    let status = act(
        &mut app,
        EditorAction::SetLightBinding {
            layer: 0,
            binding: LightSource::Sun.into(),
        },
    );
    assert_eq!(status, EditorStatus::Done("layer 0 lit by Sun".into()));
    let bad = SceneLight::from(LightSource::Channel(9));
    let status = act(
        &mut app,
        EditorAction::SetLightBinding {
            layer: 0,
            binding: bad,
        },
    );
    let EditorStatus::Failed(message) = status else {
        panic!("{status:?}")
    };
    assert!(
        message.contains("layers[0].source") && message.contains("0 ..= 7"),
        "{message}"
    );
    let doc = &editor(&app).document;
    assert_eq!(doc.light_binding(0), Some(LightSource::Sun.into()), "kept");
    // The material shows the binding, and the GPU draws the layer lit by the sun.
    let m = app.world().resource::<Assets<BadfMaterial>>();
    let m = m.get(&scene.materials[0]).unwrap();
    assert_eq!(m.badf.layers[0].scene.source, LightSource::Sun);
    let image = app.capture(&scene.target).unwrap();
    let shown = editor(&app).document.displayed();
    let lights = SheetLights {
        sun: Some(ModelLight {
            kind: LightKind::Directional {
                direction_to_light: (rotation * Vec3::Z).as_dvec3(),
            },
            color: [1.0; 3],
            intensity: f64::from(DirectionalLight::default().illuminance),
        }),
        ..Default::default()
    };
    let tolerance = Tolerance {
        max_r: 0.97,
        delta: 0.02,
        color: 2.5 / 255.0,
    };
    let cmp = compare_lit(
        &image,
        &sheet,
        tolerance,
        &[],
        |_, _| true,
        Some(&lights),
        |_| Some((shown.badf.clone(), EvalContext::default())),
    )
    .unwrap();
    cmp.assert_clean(sheet.interior_pixels(0.97));
    // The fixed direction would light the front (+Z, towards the camera): the sun, from the
    // left (and below), leaves the right edge dark.
    let data = image.data.as_ref().unwrap();
    let (left, right) = ((64 * 128 + 8) * 4, (64 * 128 + 120) * 4);
    assert!(
        data[left] > data[right] + 40,
        "{} vs {}",
        data[left],
        data[right]
    );

    // Saved and reopened through the editor: the same binding.
    let path = dir.join("sun.badf.ron");
    act(&mut app, EditorAction::Save(Some(path.clone())));
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("source: Sun"), "{text}");
    act(
        &mut app,
        EditorAction::Load {
            path,
            discard: false,
        },
    );
    let doc = &editor(&app).document;
    assert_eq!(doc.light_binding(0), Some(LightSource::Sun.into()));
    std::fs::remove_dir_all(dir).ok();
}

/// A key axis edited as the UI does: a `Value` axis, a key added at the preview value, the
/// layer's colour edited at that key alone, a layer added below (the axis key's values move
/// with their layer); the swatch draws the reference at the preview value, and a changed
/// preview value moves the look; a key where one already is, and a non-finite preview value,
/// are refused and change nothing.
#[test]
fn an_axis_key_is_added_at_the_preview_value_and_edited_there() {
    let (mut app, _sheet, scene) = editor_app(EditorDocument::starter());
    let status = act(
        &mut app,
        EditorAction::SetAxisSource(Some(AxisSource::Value)),
    );
    assert!(matches!(status, EditorStatus::Done(_)), "{status:?}");
    act(&mut app, EditorAction::SetAxisValue(2.0));
    let status = act(&mut app, EditorAction::AddAxisKeyHere);
    assert!(
        matches!(&status, EditorStatus::Done(m) if m.starts_with("added axis key 1 at 2.000")),
        "{status:?}"
    );
    let mut layer = editor(&app).document.layer_view(0).unwrap();
    layer.color = Rgba::new(0.1, 0.4, 0.95, 1.0);
    act(&mut app, EditorAction::SetLayer { index: 0, layer });
    let axis = editor(&app).document.preset().keys.axis.clone().unwrap();
    assert_eq!(axis.keys.len(), 2);
    assert_eq!(axis.keys[1].at, 2.0);
    assert_eq!(
        axis.keys[1].layers[0].color,
        Some(Rgba::new(0.1, 0.4, 0.95, 1.0))
    );
    assert_eq!(
        axis.keys[1].layers[0].offset, None,
        "only what changed is keyed"
    );
    assert_ne!(
        editor(&app).document.preset().badf.layers[0].color,
        Rgba::new(0.1, 0.4, 0.95, 1.0)
    );
    // A layer added below: the axis key's values stay with layer 0, now layer 1.
    act(
        &mut app,
        EditorAction::AddLayer {
            index: Some(0),
            layer: highlight(),
        },
    );
    let axis = editor(&app).document.preset().keys.axis.clone().unwrap();
    assert_eq!(axis.keys[1].layers[0], LayerKey::default());
    assert_eq!(
        axis.keys[1].layers[1].color,
        Some(Rgba::new(0.1, 0.4, 0.95, 1.0))
    );
    // Refused: a second key at s = 2, a NaN preview value.
    let before = editor(&app).document.preset().clone();
    let status = act(&mut app, EditorAction::AddAxisKeyHere);
    assert!(
        matches!(&status, EditorStatus::Failed(m) if m.contains("keys.axis.keys[2].at")),
        "{status:?}"
    );
    let status = act(&mut app, EditorAction::SetAxisValue(f32::NAN));
    assert!(matches!(status, EditorStatus::Failed(_)), "{status:?}");
    assert_eq!(editor(&app).document.preset(), &before);
    assert_eq!(editor(&app).axis_value, 2.0);
    // The swatch centre at preview values 2 (the key) and 1 (halfway), as the reference.
    for value in [2.0f32, 1.0] {
        act(&mut app, EditorAction::SetAxisValue(value));
        wait_for_weights(&mut app, &scene);
        let image = app.capture(&scene.target).unwrap();
        let p = editor(&app).document.preset().clone();
        let keyed = bevy_badf::keys::KeyedBadf::new(p.badf.clone(), p.keys.clone()).unwrap();
        let ctx = EvalContext {
            frame: p.frame,
            world_from_view: DQuat::IDENTITY,
        };
        let object = bevy_badf::keys::KeyObject {
            axis: Some(f64::from(value)),
            ..Default::default()
        };
        let want = keyed.eval(DVec3::Z, DVec3::Z, &ctx, object);
        let first = keyed.eval(DVec3::Z, DVec3::Z, &ctx, DQuat::IDENTITY);
        assert!((want[2] - first[2]).abs() > 0.1, "the axis moves the look");
        let centre = ((64 * 128 + 64) * 4) as usize;
        let data = image.data.as_ref().unwrap();
        for k in 0..3 {
            let got = f64::from(data[centre + k]) / 255.0;
            assert!(
                (got - want[k]).abs() < 3.0 / 255.0,
                "value {value}, channel {k}: {got} vs {}",
                want[k]
            );
        }
    }
}
