//! The editor's egui panels. They only read [`BadfEditor`] and write [`EditorAction`]s.

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_badf::editor::{BadfEditor, EditorAction, EditorStatus, source_name};
use bevy_badf::model::{AxisSource, Blend, KeySource, Layer, Profile, Rgba, ShadingType};
use bevy_egui::{EguiContexts, EguiTextureHandle, egui};

use super::texture_panel::{TextureLibrary, Thumbnails};

use super::layer_panel;
use super::lights::{PreviewLights, lights_panel};

/// Text fields and choices that live only in the UI.
#[derive(Resource)]
pub struct UiState {
    open_path: String,
    save_path: String,
    template: usize,
}

impl UiState {
    /// The text fields for a document opened from `path` (if any): open it again, or save a
    /// copy beside it.
    pub fn new(path: Option<&std::path::Path>) -> Self {
        Self {
            open_path: path.map_or("assets/presets/figure1.badf.ron".into(), |p| {
                p.display().to_string()
            }),
            save_path: "my_look.badf.ron".into(),
            template: 0,
        }
    }
}

/// Layers to start from, named as the paper names them.
fn templates() -> [(&'static str, Layer); 6] {
    let layer = |light: DVec3, shading, profile, color, blend| Layer {
        light,
        shading,
        profile,
        color,
        blend,
        shape: None,
        scene: Default::default(),
        color_source: Default::default(),
        warp: None,
        textures: Default::default(),
    };
    let deg = f64::to_radians;
    [
        (
            "Lambert (diffuse)",
            layer(
                DVec3::new(0.3, 0.5, 1.0),
                ShadingType::Diffuse,
                Profile::LAMBERT,
                Rgba::new(0.8, 0.5, 0.3, 1.0),
                Blend::Add,
            ),
        ),
        (
            "Half-Lambert fill",
            layer(
                DVec3::new(-0.5, 0.2, 1.0),
                ShadingType::Diffuse,
                Profile::HALF_LAMBERT,
                Rgba::new(0.25, 0.3, 0.45, 1.0),
                Blend::Add,
            ),
        ),
        (
            "Toon band (cartoon)",
            layer(
                DVec3::new(0.3, 0.5, 1.0),
                ShadingType::Diffuse,
                Profile {
                    offset: deg(60.0),
                    fall_off: deg(60.0),
                    cut_off: deg(60.0),
                },
                Rgba::new(0.0, 0.0, 0.0, 0.35),
                Blend::Subtract,
            ),
        ),
        (
            "Phong highlight (specular)",
            layer(
                DVec3::new(0.3, 0.5, 1.0),
                ShadingType::Specular,
                Profile {
                    offset: 0.0,
                    fall_off: deg(8.0),
                    cut_off: deg(30.0),
                },
                Rgba::new(1.0, 1.0, 1.0, 1.0),
                Blend::Add,
            ),
        ),
        (
            "Rim (screen)",
            layer(
                DVec3::Z,
                ShadingType::Screen,
                Profile {
                    offset: deg(70.0),
                    fall_off: deg(80.0),
                    cut_off: deg(90.0),
                },
                Rgba::new(0.1, 0.1, 0.1, 1.0),
                Blend::Alpha,
            ),
        ),
        ("Ambient fill", Layer::fill(Rgba::new(0.1, 0.1, 0.12, 1.0))),
    ]
}

/// A model colour for egui's colour editors.
pub fn rgba_f32(c: Rgba) -> [f32; 4] {
    c.to_array().map(|x| x as f32)
}

/// An egui colour back as a model colour.
pub fn rgba_f64(c: [f32; 4]) -> Rgba {
    Rgba::new(c[0] as f64, c[1] as f64, c[2] as f64, c[3] as f64)
}

/// Draws the panels and writes what the user asked for.
pub fn panels(
    mut contexts: EguiContexts,
    editor: Res<BadfEditor>,
    mut ui_state: ResMut<UiState>,
    mut lights: ResMut<PreviewLights>,
    mut actions: MessageWriter<EditorAction>,
    library: Res<TextureLibrary>,
) -> Result {
    let thumbs: Thumbnails = library
        .handles
        .iter()
        .map(|(p, h)| {
            (
                p.clone(),
                contexts.add_image(EguiTextureHandle::Weak(h.id())),
            )
        })
        .collect();
    let ctx = contexts.ctx_mut()?;
    let mut root = egui::Ui::new(
        ctx.clone(),
        "editor".into(),
        egui::UiBuilder::new()
            .layer_id(egui::LayerId::background())
            .max_rect(ctx.viewport_rect()),
    );
    let mut out = Vec::new();
    egui::Panel::left("document")
        .default_size(300.0)
        .show(&mut root, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                document_panel(ui, &editor, &mut ui_state, &mut out);
                ui.separator();
                lights_panel(ui, &mut lights);
            });
        });
    egui::Panel::right("layer")
        .default_size(330.0)
        .show(&mut root, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                layer_panel::layer_panel(ui, &editor, (&library, &thumbs), &mut out)
            });
        });
    if let Some(pending) = &editor.pending {
        let what = match pending {
            EditorAction::Load { path, .. } => format!("open {}", path.display()),
            EditorAction::New { .. } => "start a new document".into(),
            _ => "quit".into(),
        };
        egui::Modal::new("unsaved".into()).show(ctx, |ui| {
            ui.heading("Unsaved changes");
            ui.label(format!(
                "The preset has changes that are not saved. Discard them and {what}?"
            ));
            ui.horizontal(|ui| {
                if ui.button("Discard changes").clicked() {
                    out.push(EditorAction::Confirm);
                }
                if ui.button("Keep editing").clicked() {
                    out.push(EditorAction::Cancel);
                }
            });
        });
    }
    for action in out {
        actions.write(action);
    }
    Ok(())
}

fn document_panel(
    ui: &mut egui::Ui,
    editor: &BadfEditor,
    state: &mut UiState,
    out: &mut Vec<EditorAction>,
) {
    let doc = &editor.document;
    let preset = doc.preset();
    ui.heading("Preset");
    let mut name = preset.name.clone();
    ui.horizontal(|ui| {
        ui.label("Name");
        if ui.text_edit_singleline(&mut name).changed() {
            out.push(EditorAction::Rename(name.clone()));
        }
    });
    ui.label(match doc.path() {
        Some(p) => format!(
            "{}{}",
            p.display(),
            if doc.is_dirty() { " (changed)" } else { "" }
        ),
        None => "not saved yet".into(),
    });
    ui.horizontal(|ui| {
        if ui.button("New").clicked() {
            out.push(EditorAction::New { discard: false });
        }
        if ui
            .add_enabled(doc.path().is_some(), egui::Button::new("Save"))
            .clicked()
        {
            out.push(EditorAction::Save(None));
        }
    });
    ui.horizontal(|ui| {
        ui.text_edit_singleline(&mut state.open_path);
        if ui.button("Open").clicked() {
            out.push(EditorAction::Load {
                path: state.open_path.clone().into(),
                discard: false,
            });
        }
    });
    ui.horizontal(|ui| {
        ui.text_edit_singleline(&mut state.save_path);
        if ui.button("Save as").clicked() {
            out.push(EditorAction::Save(Some(state.save_path.clone().into())));
        }
    });
    match &editor.status {
        Some(EditorStatus::Failed(m)) => {
            ui.colored_label(egui::Color32::from_rgb(255, 110, 90), m);
        }
        Some(EditorStatus::Done(m)) if !m.is_empty() => {
            ui.label(m);
        }
        _ => {}
    }

    ui.separator();
    ui.heading("Layers (top first)");
    let n = preset.badf.layers.len();
    for i in (0..n).rev() {
        let layer = &preset.badf.layers[i];
        ui.horizontal(|ui| {
            let mut label = format!("{i}: {:?} {:?}", layer.shading, layer.blend);
            if layer.scene.source.is_scene() {
                label += &format!(" · {}", source_name(layer.scene.source));
            }
            if ui
                .selectable_label(doc.selected_layer == Some(i), label)
                .clicked()
            {
                out.push(EditorAction::SelectLayer(Some(i)));
            }
            let mut muted = doc.is_muted(i);
            if ui.checkbox(&mut muted, "mute").changed() {
                out.push(EditorAction::SetMuted { layer: i, muted });
            }
            let solo = doc.solo() == Some(i);
            if ui.selectable_label(solo, "solo").clicked() {
                out.push(EditorAction::SetSolo((!solo).then_some(i)));
            }
            if ui.add_enabled(i + 1 < n, egui::Button::new("⬆")).clicked() {
                out.push(EditorAction::MoveLayer { from: i, to: i + 1 });
            }
            if ui.add_enabled(i > 0, egui::Button::new("⬇")).clicked() {
                out.push(EditorAction::MoveLayer { from: i, to: i - 1 });
            }
            if ui.button("✖").clicked() {
                out.push(EditorAction::RemoveLayer(i));
            }
        });
    }
    let templates = templates();
    ui.horizontal(|ui| {
        egui::ComboBox::from_id_salt("template")
            .selected_text(templates[state.template].0)
            .show_ui(ui, |ui| {
                for (k, (name, _)) in templates.iter().enumerate() {
                    ui.selectable_value(&mut state.template, k, *name);
                }
            });
        if ui.button("Add layer").clicked() {
            out.push(EditorAction::AddLayer {
                index: None,
                layer: templates[state.template].1.clone(),
            });
        }
    });
    let mut bg = rgba_f32(preset.badf.background);
    ui.horizontal(|ui| {
        ui.label("Background C₀");
        if ui.color_edit_button_rgba_unmultiplied(&mut bg).changed() {
            out.push(EditorAction::SetBackground(rgba_f64(bg)));
        }
    });

    ui.separator();
    ui.heading("Key directions");
    let mut source = preset.keys.source;
    egui::ComboBox::from_label("ω follows")
        .selected_text(format!("{source:?}"))
        .show_ui(ui, |ui| {
            for s in KeySource::ALL {
                ui.selectable_value(&mut source, s, format!("{s:?}"));
            }
        });
    if source != preset.keys.source {
        out.push(EditorAction::SetKeySource(source));
    }
    if ui
        .selectable_label(
            doc.selected_key.is_none() && doc.selected_axis_key.is_none(),
            "base values",
        )
        .clicked()
    {
        out.push(EditorAction::SelectKey(None));
    }
    for (k, key) in preset.keys.keys.iter().enumerate() {
        ui.horizontal(|ui| {
            let d = key.direction.normalize_or_zero();
            let label = format!("key {k}: ({:.2}, {:.2}, {:.2})", d.x, d.y, d.z);
            if ui
                .selectable_label(doc.selected_key == Some(k), label)
                .clicked()
            {
                out.push(EditorAction::SelectKey(Some(k)));
            }
            if ui.button("✖").clicked() {
                out.push(EditorAction::RemoveKey(k));
            }
        });
    }
    if ui
        .button("Add key at the current direction")
        .on_hover_text("ω now: the frame's main light in view space, or the view direction")
        .clicked()
    {
        out.push(EditorAction::AddKeyHere);
    }
    axis_panel(ui, editor, out);

    ui.separator();
    let mut curvature = editor.curvature_view;
    if ui.checkbox(&mut curvature, "Show curvature κ").changed() {
        out.push(EditorAction::SetCurvatureView(curvature));
    }
    ui.label("Drag an isocurve to move it; drag elsewhere to turn the illumination frame; right-drag to orbit.");
}

/// The scalar key axis: its source and parameters, its keys (select one to edit the layers
/// there), a key added at the current depth, time or value, and the preview value of a `Value`
/// axis.
fn axis_panel(ui: &mut egui::Ui, editor: &BadfEditor, out: &mut Vec<EditorAction>) {
    let doc = &editor.document;
    ui.separator();
    ui.heading("Key axis");
    let current = doc.axis_source();
    let name = |s: Option<AxisSource>| s.map_or("none", |s| s.name());
    let choices = [
        None,
        Some(AxisSource::Depth {
            near: 2.0,
            far: 40.0,
        }),
        Some(AxisSource::Time { period: Some(2.0) }),
        Some(AxisSource::Value),
    ];
    egui::ComboBox::from_label("s follows")
        .selected_text(name(current))
        .show_ui(ui, |ui| {
            for choice in choices {
                let selected = name(choice) == name(current);
                if ui.selectable_label(selected, name(choice)).clicked() && !selected {
                    out.push(EditorAction::SetAxisSource(choice));
                }
            }
        });
    let Some(source) = current else {
        return;
    };
    let mut changed = source;
    match &mut changed {
        AxisSource::Depth { near, far } => {
            ui.horizontal(|ui| {
                ui.add(egui::DragValue::new(near).speed(0.1).prefix("near "));
                ui.add(egui::DragValue::new(far).speed(0.1).prefix("far "));
            });
        }
        AxisSource::Time { period } => {
            let mut looped = period.is_some();
            let mut p = period.unwrap_or(2.0);
            ui.horizontal(|ui| {
                ui.checkbox(&mut looped, "loop every");
                ui.add_enabled(
                    looped,
                    egui::DragValue::new(&mut p).speed(0.05).suffix(" s"),
                );
            });
            *period = looped.then_some(p);
        }
        AxisSource::Value => {
            let mut v = editor.axis_value;
            if ui
                .add(
                    egui::DragValue::new(&mut v)
                        .speed(0.01)
                        .prefix("preview value "),
                )
                .changed()
            {
                out.push(EditorAction::SetAxisValue(v));
            }
        }
    }
    if changed != source {
        out.push(EditorAction::SetAxisSource(Some(changed)));
    }
    let keys = doc
        .preset()
        .keys
        .axis
        .as_ref()
        .map_or(&[][..], |a| &a.keys[..]);
    for (m, key) in keys.iter().enumerate() {
        ui.horizontal(|ui| {
            let label = format!("axis key {m}: s = {:.3}", key.at);
            if ui
                .selectable_label(doc.selected_axis_key == Some(m), label)
                .clicked()
            {
                out.push(EditorAction::SelectAxisKey(Some(m)));
            }
            if ui.button("✖").clicked() {
                out.push(EditorAction::RemoveAxisKey(m));
            }
        });
    }
    let here = match source {
        AxisSource::Depth { .. } => "Add key at the current depth",
        AxisSource::Time { .. } => "Add key at the current time",
        AxisSource::Value => "Add key at the preview value",
    };
    if ui
        .button(here)
        .on_hover_text(
            "s now: the camera's distance to the model, Bevy's clock, or the preview value",
        )
        .clicked()
    {
        out.push(EditorAction::AddAxisKeyHere);
    }
}
