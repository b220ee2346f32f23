//! The selected layer's warp (model::Warp): turned on and off, and each step's parameter in its
//! unit. The viewport's isocurves follow it (on a mesh with tangents).

use bevy::math::DVec2;
use bevy_badf::model::{Layer, MAX_WARP_SCALE, Warp};
use bevy_egui::egui;

/// A slider in degrees for an angle in radians, over `[lo, hi]` degrees.
fn angle(ui: &mut egui::Ui, label: &str, rad: &mut f64, lo: f64, hi: f64) {
    let mut d = rad.to_degrees();
    if ui
        .add(egui::Slider::new(&mut d, lo..=hi).suffix("°").text(label))
        .changed()
    {
        *rad = d.to_radians();
    }
}

/// Both axes of a warp step, each in degrees over `[lo, hi]`.
fn angles(ui: &mut egui::Ui, label: &str, v: &mut DVec2, lo: f64, hi: f64) {
    angle(ui, &format!("{label} along t"), &mut v.x, lo, hi);
    angle(ui, &format!("{label} along b"), &mut v.y, lo, hi);
}

/// The warp controls of layer `l`: a checkbox (the identity warp when turned on) and, while
/// warped, translation, rotation, split (degrees), scale and squareness.
pub fn warp_controls(ui: &mut egui::Ui, l: &mut Layer) {
    let mut warped = l.warp.is_some();
    if ui
        .checkbox(
            &mut warped,
            "warp: shaped, anisotropic (needs the mesh's tangents)",
        )
        .changed()
    {
        l.warp = warped.then_some(Warp::IDENTITY);
    }
    let Some(w) = &mut l.warp else {
        return;
    };
    angles(ui, "move", &mut w.translation, -180.0, 180.0);
    angle(ui, "turn", &mut w.rotation, -180.0, 180.0);
    angles(ui, "split", &mut w.split, 0.0, 180.0);
    for (label, s) in [
        ("scale along t", &mut w.scale.x),
        ("scale along b", &mut w.scale.y),
    ] {
        ui.add(
            egui::Slider::new(s, 0.0..=MAX_WARP_SCALE)
                .logarithmic(true)
                .smallest_positive(0.01)
                .text(label),
        );
    }
    ui.add(egui::Slider::new(&mut w.squareness, 0.0..=1.0).text("squareness (round … square)"));
    if ui.button("no warp steps (identity)").clicked() {
        *w = Warp::IDENTITY;
    }
}
