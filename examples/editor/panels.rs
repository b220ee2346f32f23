//! The editor's egui panels. They only read [`BadfEditor`] and write [`EditorAction`]s.

use core::f64::consts::PI;

use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_badf::editor::{BadfEditor, EditorAction, EditorStatus, ProfileParam};
use bevy_badf::model::{Blend, KeySource, Layer, Profile, Rgba, ShadingType, Shape};
use bevy_egui::{EguiContexts, egui};

/// Text fields and choices that live only in the UI.
#[derive(Resource)]
pub struct UiState {
    open_path: String,
    save_path: String,
    template: usize,
}

impl Default for UiState {
    fn default() -> Self {
        Self {
            open_path: "assets/presets/figure1.badf.ron".into(),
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

fn rgba_f32(c: Rgba) -> [f32; 4] {
    c.to_array().map(|x| x as f32)
}

fn rgba_f64(c: [f32; 4]) -> Rgba {
    Rgba::new(c[0] as f64, c[1] as f64, c[2] as f64, c[3] as f64)
}

/// Draws the panels and writes what the user asked for.
pub fn panels(
    mut contexts: EguiContexts,
    editor: Res<BadfEditor>,
    mut ui_state: ResMut<UiState>,
    mut actions: MessageWriter<EditorAction>,
) -> Result {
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
                document_panel(ui, &editor, &mut ui_state, &mut out)
            });
        });
    egui::Panel::right("layer")
        .default_size(330.0)
        .show(&mut root, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| layer_panel(ui, &editor, &mut out));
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
            let label = format!("{i}: {:?} {:?}", layer.shading, layer.blend);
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
            for s in [
                KeySource::LightInView,
                KeySource::ViewInWorld,
                KeySource::ViewInObject,
            ] {
                ui.selectable_value(&mut source, s, format!("{s:?}"));
            }
        });
    if source != preset.keys.source {
        out.push(EditorAction::SetKeySource(source));
    }
    if ui
        .selectable_label(doc.selected_key.is_none(), "base values")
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

    ui.separator();
    let mut curvature = editor.curvature_view;
    if ui.checkbox(&mut curvature, "Show curvature κ").changed() {
        out.push(EditorAction::SetCurvatureView(curvature));
    }
    ui.label("Drag an isocurve to move it; drag elsewhere to turn the illumination frame; right-drag to orbit.");
}

fn degrees(ui: &mut egui::Ui, label: &str, rad: f64) -> Option<f64> {
    let mut d = rad.to_degrees();
    let changed = ui
        .add(
            egui::Slider::new(&mut d, 0.0..=180.0)
                .suffix("°")
                .text(label),
        )
        .changed();
    changed.then(|| d.to_radians())
}

fn layer_panel(ui: &mut egui::Ui, editor: &BadfEditor, out: &mut Vec<EditorAction>) {
    let doc = &editor.document;
    let Some(index) = doc.selected_layer else {
        ui.label("Select a layer.");
        return;
    };
    let Some(layer) = doc.layer_view(index) else {
        return;
    };
    ui.heading(match doc.selected_key {
        Some(k) => format!("Layer {index} at key {k}"),
        None => format!("Layer {index}"),
    });
    let mut l = layer.clone();
    egui::ComboBox::from_label("shading d")
        .selected_text(format!("{:?}", l.shading))
        .show_ui(ui, |ui| {
            for s in ShadingType::ALL {
                ui.selectable_value(&mut l.shading, s, format!("{s:?}"));
            }
        });
    egui::ComboBox::from_label("blend")
        .selected_text(format!("{:?}", l.blend))
        .show_ui(ui, |ui| {
            for b in Blend::ALL {
                ui.selectable_value(&mut l.blend, b, format!("{b:?}"));
            }
        });
    ui.label(if l.shading == ShadingType::Screen {
        "light l (view space, any length)"
    } else {
        "light l (illumination frame, any length)"
    });
    ui.horizontal(|ui| {
        for c in 0..3 {
            ui.add(
                egui::DragValue::new(&mut l.light[c])
                    .speed(0.01)
                    .range(-1.0..=1.0),
            );
        }
    });
    ui.label("profile (angles of u, 0° – 180°)");
    for param in ProfileParam::ALL {
        if let Some(v) = degrees(ui, param.name(), param.get(&l.profile)) {
            l.profile = param.set(l.profile, v);
        }
    }
    profile_plot(ui, index, &l, out);
    let mut color = rgba_f32(l.color);
    ui.horizontal(|ui| {
        ui.label("colour c (sRGB, straight alpha)");
        if ui.color_edit_button_rgba_unmultiplied(&mut color).changed() {
            l.color = rgba_f64(color);
        }
    });
    let mut shaped = l.shape.is_some();
    if ui
        .checkbox(&mut shaped, "shape features (curvature)")
        .changed()
    {
        l.shape = shaped.then(|| Shape::flat(l.color));
    }
    if let Some(s) = &mut l.shape {
        ui.add(
            egui::Slider::new(&mut s.slope, -50.0..=50.0)
                .text("slope s (1/κ)")
                .clamping(egui::SliderClamping::Never),
        );
        let mut t = s.offset.to_degrees();
        if ui
            .add(
                egui::Slider::new(&mut t, -180.0..=180.0)
                    .suffix("°")
                    .text("shape offset t"),
            )
            .changed()
        {
            s.offset = t.to_radians();
        }
        for (label, c) in [("convex ĉ", &mut s.convex), ("concave č", &mut s.concave)] {
            let mut v = rgba_f32(*c);
            ui.horizontal(|ui| {
                ui.label(label);
                if ui.color_edit_button_rgba_unmultiplied(&mut v).changed() {
                    *c = rgba_f64(v);
                }
            });
        }
    }
    if l != layer {
        out.push(EditorAction::SetLayer { index, layer: l });
    }
}

/// α(u) over u ∈ [0°, 180°] with τ, f and c marked; dragging in the plot moves the nearest mark.
fn profile_plot(ui: &mut egui::Ui, index: usize, layer: &Layer, out: &mut Vec<EditorAction>) {
    let size = egui::vec2(ui.available_width().min(300.0), 120.0);
    let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 2.0, egui::Color32::from_gray(24));
    let to_x = |u: f64| rect.left() + (u / PI) as f32 * rect.width();
    let to_y = |a: f64| rect.bottom() - a as f32 * (rect.height() - 8.0) - 4.0;
    let points: Vec<egui::Pos2> = (0..=180)
        .map(|k| {
            let u = PI * k as f64 / 180.0;
            egui::pos2(to_x(u), to_y(layer.profile.eval(u)))
        })
        .collect();
    painter.add(egui::Shape::line(
        points,
        egui::Stroke::new(2.0, egui::Color32::LIGHT_GRAY),
    ));
    let marks = [
        (
            ProfileParam::Offset,
            egui::Color32::from_rgb(255, 230, 50),
            "τ",
        ),
        (
            ProfileParam::FallOff,
            egui::Color32::from_rgb(255, 140, 25),
            "f",
        ),
        (
            ProfileParam::CutOff,
            egui::Color32::from_rgb(240, 40, 40),
            "c",
        ),
    ];
    for (param, color, name) in marks {
        let x = to_x(param.get(&layer.profile));
        painter.line_segment(
            [egui::pos2(x, rect.top()), egui::pos2(x, rect.bottom())],
            egui::Stroke::new(1.5, color),
        );
        painter.text(
            egui::pos2(x + 2.0, rect.top() + 2.0),
            egui::Align2::LEFT_TOP,
            name,
            egui::FontId::proportional(13.0),
            color,
        );
    }
    if let Some(pos) = response.interact_pointer_pos()
        && (response.dragged() || response.clicked())
    {
        let u = (((pos.x - rect.left()) / rect.width()) as f64 * PI).clamp(0.0, PI);
        let nearest = ProfileParam::ALL
            .into_iter()
            .min_by(|a, b| {
                let da = (a.get(&layer.profile) - u).abs();
                let db = (b.get(&layer.profile) - u).abs();
                da.total_cmp(&db)
            })
            .expect("three params");
        out.push(EditorAction::DragIsocurve {
            layer: index,
            param: nearest,
            value: u,
        });
    }
    ui.label("α(u): drag in the plot to move the nearest of τ, f, c");
}
