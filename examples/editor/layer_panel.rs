//! The editor's right panel: the selected layer (at the selected key, if any), every parameter
//! with its unit, and the live plot of its profile α(u).

use core::f64::consts::PI;

use bevy_badf::editor::{BadfEditor, EditorAction, ProfileParam, light_sources, source_name};
use bevy_badf::model::{
    Blend, ColorSource, DEFAULT_REFERENCE_ILLUMINANCE, Layer, LightCombine, LightSource,
    MAX_ILLUMINANCE, SceneLight, ShadingType, Shape,
};
use bevy_egui::egui;

use super::lights::{POINT_CHANNEL, SUN_CHANNEL};
use super::panels::{rgba_f32, rgba_f64};
use super::texture_panel::{TextureLibrary, Thumbnails};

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

/// The selected layer: every parameter in its unit, and the profile plot.
pub fn layer_panel(
    ui: &mut egui::Ui,
    editor: &BadfEditor,
    textures: (&TextureLibrary, &Thumbnails),
    out: &mut Vec<EditorAction>,
) {
    let doc = &editor.document;
    let Some(index) = doc.selected_layer else {
        ui.label("Select a layer.");
        return;
    };
    let Some(layer) = doc.layer_view(index) else {
        return;
    };
    ui.heading(match (doc.selected_axis_key, doc.selected_key) {
        (Some(m), _) => format!("Layer {index} at axis key {m}"),
        (None, Some(k)) => format!("Layer {index} at key {k}"),
        (None, None) => format!("Layer {index}"),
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
    binding(ui, &mut l.scene);
    let bound = l.scene.source.is_scene();
    ui.label(match (bound, l.shading) {
        (true, _) => "light l: from the scene (the fixed direction below is kept, unused)",
        (false, ShadingType::Screen) => "light l (view space, any length)",
        (false, _) => "light l (illumination frame, any length)",
    });
    ui.add_enabled_ui(!bound, |ui| {
        ui.horizontal(|ui| {
            for c in 0..3 {
                ui.add(
                    egui::DragValue::new(&mut l.light[c])
                        .speed(0.01)
                        .range(-1.0..=1.0),
                );
            }
        });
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
    let mut times_base = l.color_source == ColorSource::TimesBase;
    if ui
        .checkbox(
            &mut times_base,
            "× the surface's base colour (textured models)",
        )
        .changed()
    {
        l.color_source = if times_base {
            ColorSource::TimesBase
        } else {
            ColorSource::Own
        };
    }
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
    super::warp_panel::warp_controls(ui, &mut l);
    ui.collapsing("textures (ramp, MatCap, maps)", |ui| {
        super::texture_panel::texture_controls(ui, &mut l, textures.0, textures.1);
    });
    if l != layer {
        // A change of the binding alone is its own action (bindings are never keyed).
        let same_but_binding = Layer {
            scene: layer.scene,
            ..l.clone()
        } == layer;
        out.push(if same_but_binding {
            EditorAction::SetLightBinding {
                layer: index,
                binding: l.scene,
            }
        } else {
            EditorAction::SetLayer { index, layer: l }
        });
    }
}

/// Where the layer's light comes from (the frame, the sun, a channel, the point or spot
/// lights) and, for a scene light, its tint, intensity and shadows.
fn binding(ui: &mut egui::Ui, scene: &mut SceneLight) {
    let was = scene.source;
    egui::ComboBox::from_label("light from")
        .selected_text(source_name(scene.source))
        .show_ui(ui, |ui| {
            for s in light_sources() {
                let name = match s {
                    LightSource::Frame => "Frame (fixed direction)".to_string(),
                    LightSource::Channel(n) if n == SUN_CHANNEL => {
                        format!("{} (preview: the sun)", source_name(s))
                    }
                    LightSource::Channel(n) if n == POINT_CHANNEL => {
                        format!("{} (preview: the point light)", source_name(s))
                    }
                    _ => source_name(s),
                };
                ui.selectable_value(&mut scene.source, s, name);
            }
        });
    if !scene.source.is_scene() {
        if was.is_scene() {
            // Chosen back to the frame: the flags too, so the file leaves them out.
            *scene = SceneLight::default();
        }
        return;
    }
    ui.horizontal(|ui| {
        ui.checkbox(&mut scene.tint, "tint")
            .on_hover_text("multiply the colour by the light's colour");
        ui.checkbox(&mut scene.intensity, "intensity")
            .on_hover_text("scale the shading by the light's illuminance (and its falloff)");
        ui.checkbox(&mut scene.shadows, "shadows")
            .on_hover_text("the light's shadows move u to the dark side");
    });
    if scene.source.per_light() {
        egui::ComboBox::from_label("lights combine")
            .selected_text(scene.combine.name())
            .show_ui(ui, |ui| {
                for (mode, hint) in [
                    (LightCombine::Sum, "each light adds its band"),
                    (LightCombine::Max, "overlapping lights give one band"),
                    (
                        LightCombine::Dominant,
                        "only the light giving the most illuminance",
                    ),
                ] {
                    ui.selectable_value(&mut scene.combine, mode, mode.name())
                        .on_hover_text(hint);
                }
            });
    }
    if scene.intensity {
        ui.horizontal(|ui| {
            let mut limited = scene.max_intensity.is_some();
            ui.checkbox(&mut limited, "at most")
                .on_hover_text("the most illuminance the layer takes from one light");
            let mut lux = scene.max_intensity.unwrap_or(DEFAULT_REFERENCE_ILLUMINANCE);
            ui.add_enabled(
                limited,
                egui::DragValue::new(&mut lux)
                    .range(1.0..=MAX_ILLUMINANCE)
                    .speed(50.0)
                    .suffix(" lux"),
            );
            scene.max_intensity = limited.then_some(lux);
        });
    }
    let curves = match scene.source {
        LightSource::Sun => "isocurves: of the preview's sun",
        LightSource::Channel(n) if n == SUN_CHANNEL => "isocurves: of the preview's sun",
        LightSource::Channel(n) if n == POINT_CHANNEL => {
            "isocurves: none (a point light's direction varies over the surface)"
        }
        LightSource::Channel(_) => "no preview light carries this channel: unlit here",
        _ => "isocurves: none (one application per light)",
    };
    ui.label(curves);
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
