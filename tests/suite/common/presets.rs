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

/// Spawns `materials` on `sheet` in `app` with the sheet's sphere swapped for
/// `meshes::sphere_y` (with tangents), so that the warped presets are drawn warped.
#[cfg(feature = "headless")]
pub fn spawn_on_tangent_spheres(
    app: &mut bevy_badf::headless::Headless,
    sheet: &bevy_badf::headless::SwatchSheet,
    materials: Vec<BadfMaterial>,
) -> bevy_badf::headless::SwatchScene {
    use bevy::prelude::{Assets, Mesh};
    let scene = sheet.spawn(app.world_mut(), materials);
    let (sectors, stacks) = sheet.tessellation();
    *app.world_mut()
        .resource_mut::<Assets<Mesh>>()
        .get_mut(&scene.mesh)
        .expect("the sheet's sphere") = bevy_badf::meshes::sphere_y(sectors, stacks);
    scene
}

/// Compares a sheet spawned by [`spawn_on_tangent_spheres`] with `refs` at each pixel's κ and
/// the sphere's analytic tangent: every pixel within radius 0.95, normal tolerance 3 × 10⁻³
/// rad, 2/255.
#[cfg(feature = "headless")]
pub fn compare(
    image: &bevy::image::Image,
    sheet: &bevy_badf::headless::SwatchSheet,
    kappa: &[f32],
    refs: &[(Badf, EvalContext)],
) -> bevy_badf::headless::Comparison {
    let tolerance = bevy_badf::headless::Tolerance {
        max_r: 0.95,
        delta: 3e-3,
        color: 2.0 / 255.0,
    };
    bevy_badf::headless::compare_surfaces_with_tangents(
        image,
        sheet,
        tolerance,
        kappa,
        |_, _| true,
        None,
        bevy_badf::meshes::sphere_y_tangent,
        |i| refs.get(i as usize).cloned(),
        |_| bevy_badf::material::SurfaceSample::PLAIN,
    )
    .expect("pixels compared")
}
