//! Outlines from `bevy_mod_outline` on BADF meshes: the outline is drawn around the silhouette
//! in its colour, and the BADF inside it still matches the f64 reference.

use bevy::prelude::*;
use bevy_badf::headless::{Headless, SwatchSheet, Tolerance, compare};
use bevy_badf::material::BadfMaterial;
use bevy_badf::model::*;
use bevy_mod_outline::{OutlinePlugin, OutlineVolume};

#[test]
fn an_outlined_badf_mesh_renders_its_outline_and_its_badf() {
    let mut app = Headless::quiet_with(|app| {
        app.add_plugins(OutlinePlugin::EXTRUDE_VERTEX);
    });
    let badf = Badf::new(
        Rgba::rgb(0.1, 0.1, 0.15),
        vec![
            Layer::new(
                bevy::math::DVec3::new(-0.4, 0.6, 0.7),
                ShadingType::Diffuse,
                Profile::HALF_LAMBERT,
                Rgba::rgb(0.85, 0.55, 0.3),
                Blend::Alpha,
            )
            .unwrap(),
        ],
    )
    .unwrap();
    // One swatch in a sheet twice as wide: the outline has room on the empty side.
    let sheet = SwatchSheet {
        cols: 2,
        rows: 1,
        cell: 96,
    };
    let scene = sheet.spawn(
        app.world_mut(),
        vec![BadfMaterial::new(badf.clone()).unwrap()],
    );
    let width = 6.0;
    app.world_mut()
        .entity_mut(scene.swatches[0])
        .insert(OutlineVolume {
            visible: true,
            width,
            colour: Color::srgb(1.0, 0.0, 0.0),
        });
    let image = app.capture(&scene.target).unwrap();
    // Inside: the BADF.
    let cmp = compare(
        &image,
        &sheet,
        Tolerance {
            max_r: 0.9,
            delta: 2e-3,
            color: 2.0 / 255.0,
        },
        &[],
        |_, _| true,
        |i| (i == 0).then(|| (badf.clone(), EvalContext::default())),
    )
    .unwrap();
    cmp.assert_clean(sheet.interior_pixels(0.9));
    // A ring just outside the silhouette (1.5 to width − 1.5 pixels out): the outline's red;
    // farther than 0.3 radii (in both cells): the clear colour.
    let data = image.data.as_ref().unwrap();
    let (w, _) = sheet.size();
    let c = f64::from(sheet.cell) / 2.0;
    let mut ring = 0;
    let mut far = 0;
    for py in 0..sheet.cell {
        for px in 0..w {
            let (x, y) = (f64::from(px) + 0.5 - c, f64::from(py) + 0.5 - c);
            let r = (x * x + y * y).sqrt() / c;
            let o = ((py * w + px) * 4) as usize;
            let rgb = &data[o..o + 3];
            if r > 1.0 + 1.5 / c && r < 1.0 + (f64::from(width) - 1.5) / c {
                assert!(
                    rgb[0] > 240 && rgb[1] < 15 && rgb[2] < 15,
                    "({px}, {py}) at r = {r:.3}: {rgb:?}, not the outline"
                );
                ring += 1;
            } else if r > 1.3 {
                assert!(
                    rgb.iter().all(|&v| v < 5),
                    "({px}, {py}) at r = {r:.3}: {rgb:?}, not the background"
                );
                far += 1;
            }
        }
    }
    assert!(ring > 500, "{ring} outline pixels checked");
    assert!(far > 1000, "{far} background pixels checked");
    println!(
        "outline: {ring} outline pixels, {far} background, {} BADF pixels (max error {:.3}/255)",
        cmp.pixels, cmp.max_err
    );
}
