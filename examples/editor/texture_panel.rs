//! The selected layer's textures (model::LayerTextures): a ramp, a MatCap, a shift and a mask
//! map, a face shadow (diffuse and specular layers), each picked from the images of `assets/textures` (ramps, matcaps, maps) and shown as
//! a thumbnail, with its filter and parameters in their units.

use bevy::image::ImageLoaderSettings;
use bevy::platform::collections::HashMap;
use bevy::prelude::*;
use bevy_badf::model::{
    FaceShadow, Layer, MAX_RAMP_EXPONENT, MIN_RAMP_EXPONENT, MaskMap, MatCap, Ramp, RampAxis,
    RampTarget, ShadingType, ShiftMap, TextureFilter,
};
use bevy_egui::egui;

/// The images the editor offers, by kind, as asset paths (`textures/ramps/x.png`), loaded as
/// stored (as the material loads them) for the thumbnails.
#[derive(Resource, Default)]
pub struct TextureLibrary {
    /// Ramp images (`assets/textures/ramps`).
    pub ramps: Vec<String>,
    /// MatCap images (`assets/textures/matcaps`).
    pub matcaps: Vec<String>,
    /// Parameter maps (`assets/textures/maps`).
    pub maps: Vec<String>,
    /// Every listed image's handle.
    pub handles: Vec<(String, Handle<Image>)>,
}

/// The egui texture of each listed image, for this frame's panels.
pub type Thumbnails = HashMap<String, egui::TextureId>;

/// The PNGs of `assets/textures/{folder}`, as asset paths, sorted.
fn list(folder: &str) -> Vec<String> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("assets/textures")
        .join(folder);
    let mut out: Vec<String> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok())
        .filter_map(|e| e.file_name().into_string().ok())
        .filter(|f| f.ends_with(".png"))
        .map(|f| format!("textures/{folder}/{f}"))
        .collect();
    out.sort();
    out
}

/// Lists and loads the library (a `Startup` system).
pub fn load_library(mut commands: Commands, server: Res<AssetServer>) {
    let (ramps, matcaps, maps) = (list("ramps"), list("matcaps"), list("maps"));
    let handles = ramps
        .iter()
        .chain(&matcaps)
        .chain(&maps)
        .map(|p| {
            let h = server
                .load_builder()
                .with_settings(|s: &mut ImageLoaderSettings| s.is_srgb = false)
                .load(p.clone());
            (p.clone(), h)
        })
        .collect();
    commands.insert_resource(TextureLibrary {
        ramps,
        matcaps,
        maps,
        handles,
    });
}

/// A combo box over `choices` for `image`, and its thumbnail.
fn pick(
    ui: &mut egui::Ui,
    label: &str,
    image: &mut String,
    choices: &[String],
    thumbs: &Thumbnails,
) {
    egui::ComboBox::from_label(label)
        .selected_text(image.rsplit('/').next().unwrap_or(image).to_string())
        .show_ui(ui, |ui| {
            for c in choices {
                let name = c.rsplit('/').next().unwrap_or(c);
                ui.selectable_value(image, c.clone(), name);
            }
        });
    if let Some(id) = thumbs.get(image.as_str()) {
        ui.add(egui::Image::new((*id, egui::vec2(160.0, 40.0))));
    } else {
        ui.label(format!(
            "{image}: not in assets/textures (drawn without it)"
        ));
    }
}

fn filter(ui: &mut egui::Ui, id: &str, f: &mut TextureFilter) {
    egui::ComboBox::from_id_salt(id)
        .selected_text(format!("{f:?}"))
        .show_ui(ui, |ui| {
            for v in [TextureFilter::Linear, TextureFilter::Nearest] {
                ui.selectable_value(f, v, format!("{v:?}"));
            }
        });
}

/// A checkbox that turns `slot` on (with `make()`) and off.
fn toggle<T>(
    ui: &mut egui::Ui,
    label: &str,
    slot: &mut Option<T>,
    make: impl FnOnce() -> Option<T>,
) {
    let mut on = slot.is_some();
    if ui.checkbox(&mut on, label).changed() {
        *slot = if on { make() } else { None };
    }
}

fn ramp_axis(ui: &mut egui::Ui, axis: &mut RampAxis) {
    let name = |a: &RampAxis| match a {
        RampAxis::Flat => "flat (1D)",
        RampAxis::Depth { .. } => "depth (X-Toon)",
        RampAxis::Orientation { .. } => "orientation (X-Toon)",
    };
    egui::ComboBox::from_label("ramp y axis")
        .selected_text(name(axis))
        .show_ui(ui, |ui| {
            for a in [
                RampAxis::Flat,
                RampAxis::Depth {
                    near: 2.0,
                    far: 20.0,
                },
                RampAxis::Orientation { exponent: 1.0 },
            ] {
                let label = name(&a);
                if ui.selectable_label(name(axis) == label, label).clicked() {
                    *axis = a;
                }
            }
        });
    match axis {
        RampAxis::Flat => {}
        RampAxis::Depth { near, far } => {
            ui.add(
                egui::Slider::new(near, 0.01..=1000.0)
                    .logarithmic(true)
                    .text("near (world units)"),
            );
            let lo = *near * 1.001;
            ui.add(
                egui::Slider::new(far, lo..=1e4)
                    .logarithmic(true)
                    .text("far"),
            );
        }
        RampAxis::Orientation { exponent } => {
            ui.add(
                egui::Slider::new(exponent, MIN_RAMP_EXPONENT..=MAX_RAMP_EXPONENT)
                    .logarithmic(true)
                    .text("exponent r (|n·v|^r)"),
            );
        }
    }
}

/// The texture controls of layer `l`.
pub fn texture_controls(
    ui: &mut egui::Ui,
    l: &mut Layer,
    lib: &TextureLibrary,
    thumbs: &Thumbnails,
) {
    let t = &mut l.textures;
    let first = |v: &[String]| v.first().cloned();
    toggle(
        ui,
        "ramp: α or the colour from T(u/π, y)",
        &mut t.ramp,
        || {
            first(&lib.ramps).map(|image| Ramp {
                image,
                filter: TextureFilter::Linear,
                target: RampTarget::Color,
                axis: RampAxis::Flat,
            })
        },
    );
    if let Some(r) = &mut t.ramp {
        pick(ui, "ramp image", &mut r.image, &lib.ramps, thumbs);
        filter(ui, "ramp filter", &mut r.filter);
        egui::ComboBox::from_label("ramp gives")
            .selected_text(format!("{:?}", r.target))
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut r.target, RampTarget::Color, "Color (× the colour)");
                ui.selectable_value(&mut r.target, RampTarget::Profile, "Profile (ρ = red)");
            });
        ramp_axis(ui, &mut r.axis);
    }
    toggle(
        ui,
        "MatCap: the colour × a lit sphere",
        &mut t.matcap,
        || {
            first(&lib.matcaps).map(|image| MatCap {
                image,
                filter: TextureFilter::Linear,
            })
        },
    );
    if let Some(m) = &mut t.matcap {
        pick(ui, "MatCap image", &mut m.image, &lib.matcaps, thumbs);
        filter(ui, "matcap filter", &mut m.filter);
    }
    toggle(
        ui,
        "shift map: u − s (2m − 1) at the UVs",
        &mut t.shift_map,
        || {
            first(&lib.maps).map(|image| ShiftMap {
                image,
                filter: TextureFilter::Linear,
                amount: 0.35,
            })
        },
    );
    if let Some(m) = &mut t.shift_map {
        pick(ui, "shift map image", &mut m.image, &lib.maps, thumbs);
        let mut d = m.amount.to_degrees();
        if ui
            .add(
                egui::Slider::new(&mut d, 0.0..=180.0)
                    .suffix("°")
                    .text("amount s"),
            )
            .changed()
        {
            m.amount = d.to_radians();
        }
    }
    toggle(ui, "mask map: ρ × m at the UVs", &mut t.mask_map, || {
        first(&lib.maps).map(|image| MaskMap {
            image,
            filter: TextureFilter::Linear,
        })
    });
    if let Some(m) = &mut t.mask_map {
        pick(ui, "mask map image", &mut m.image, &lib.maps, thumbs);
    }
    if l.shading == ShadingType::Screen {
        return;
    }
    let t = &mut l.textures;
    toggle(
        ui,
        "face shadow: u from the light around +Y, lit while θ ≤ 180°·m",
        &mut t.face_shadow,
        || {
            first(&lib.maps).map(|image| FaceShadow {
                image,
                filter: TextureFilter::Linear,
            })
        },
    );
    if let Some(m) = &mut t.face_shadow {
        pick(ui, "face shadow map", &mut m.image, &lib.maps, thumbs);
    }
}
