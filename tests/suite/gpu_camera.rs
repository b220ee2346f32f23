//! BADF materials under the cameras and passes games use, against the f64 reference: distance
//! fog (as on `StandardMaterial`, off per material), an HDR camera with MSAA, a camera whose
//! opaque materials render deferred (BADF materials draw forward there), and outlines from
//! `bevy_mod_outline`.

use bevy::camera::Hdr;
use bevy::core_pipeline::prepass::{DeferredPrepass, DepthPrepass};
use bevy::pbr::{DefaultOpaqueRendererMethod, DistanceFog, FogFalloff};
use bevy::prelude::*;
use bevy_badf::headless::{Headless, SwatchSheet, Tolerance, compare};
use bevy_badf::material::{BadfMaterial, fog_reference};
use bevy_badf::model::*;

/// A smooth look (no hard step, so every interior pixel is compared exactly): a half-Lambert
/// fill and a soft highlight.
fn smooth() -> Badf {
    Badf::new(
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
            Layer::new(
                bevy::math::DVec3::new(-0.3, 0.5, 0.8),
                ShadingType::Specular,
                Profile::new(0.0, 0.3, 0.9).unwrap(),
                Rgba::new(1.0, 1.0, 0.9, 0.7),
                Blend::Add,
            )
            .unwrap(),
        ],
    )
    .unwrap()
}

fn tolerance() -> Tolerance {
    Tolerance {
        max_r: 0.95,
        delta: 2e-3,
        color: 2.0 / 255.0,
    }
}

/// Linear fog from 4.3 to 5.5 units (the swatches lie 4–5 units from the camera): the fogged
/// swatch matches the reference fogged at each pixel's distance, the one with
/// `fog_enabled: false` the plain reference; both are compared pixel by pixel.
#[test]
fn distance_fog_applies_as_on_standard_material() {
    let mut app = Headless::quiet();
    let badf = smooth();
    let fogged = BadfMaterial::new(badf.clone()).unwrap();
    let mut clear = fogged.clone();
    clear.fog_enabled = false;
    let sheet = SwatchSheet::for_count(2, 96);
    let scene = sheet.spawn(app.world_mut(), vec![fogged, clear]);
    let fog = DistanceFog {
        color: Color::srgb(0.6, 0.7, 0.8),
        falloff: FogFalloff::Linear {
            start: 4.3,
            end: 5.5,
        },
        ..default()
    };
    app.world_mut().entity_mut(scene.camera).insert(fog.clone());
    let image = app.capture(&scene.target).unwrap();
    let data = image.data.as_ref().unwrap();
    let (w, h) = sheet.size();
    let camera = bevy::math::DVec3::new(0.0, 0.0, 5.0);
    let ctx = EvalContext::default();
    let mut compared = [0usize; 2];
    let mut max_err = 0.0f64;
    let mut fog_moved = 0usize;
    for py in 0..h {
        for px in 0..w {
            let Some((i, n)) = sheet.normal_at(px, py, 0.95) else {
                continue;
            };
            let c = badf.eval(n, bevy::math::DVec3::Z, &ctx);
            let centre = sheet.center(i).as_dvec2().extend(0.0);
            let distance = (centre + n - camera).length();
            let lin = [0, 1, 2].map(|k| srgb_to_linear(c[k]));
            let out = if i == 0 {
                fog_reference(&fog, lin, distance, [0.0; 3])
            } else {
                lin
            };
            let want = out.map(|x| linear_to_srgb(x.clamp(0.0, 1.0)));
            let o = ((py * w + px) * 4) as usize;
            let err = (0..3)
                .map(|k| (f64::from(data[o + k]) - want[k] * 255.0).abs())
                .fold(0.0, f64::max);
            assert!(
                err <= 2.0,
                "swatch {i} pixel ({px}, {py}) at {distance:.3}: GPU {:?}, reference {:?}",
                &data[o..o + 3],
                want.map(|x| x * 255.0)
            );
            max_err = max_err.max(err);
            compared[i as usize] += 1;
            fog_moved +=
                usize::from(i == 0 && (0..3).any(|k| (want[k] - c[k]).abs() > 10.0 / 255.0));
        }
    }
    let interior = sheet.interior_pixels(0.95);
    assert_eq!(
        compared,
        [interior, interior],
        "every interior pixel compared"
    );
    assert!(
        fog_moved > interior / 2,
        "the fog changes most of the fogged swatch ({fog_moved})"
    );
    println!("fog: {compared:?} pixels compared, max error {max_err:.3}/255");
}

/// One swatch of the smooth look seen by a camera with `camera` added (and `app` set up by
/// `setup`): every interior pixel matches the reference within 2/255.
fn swatch_matches_the_reference(
    label: &str,
    setup: impl FnOnce(&mut Headless),
    camera: impl Bundle,
) {
    let mut app = Headless::quiet();
    setup(&mut app);
    let badf = smooth();
    let sheet = SwatchSheet::for_count(1, 96);
    let scene = sheet.spawn(
        app.world_mut(),
        vec![BadfMaterial::new(badf.clone()).unwrap()],
    );
    app.world_mut().entity_mut(scene.camera).insert(camera);
    let image = app.capture(&scene.target).unwrap();
    let cmp = compare(
        &image,
        &sheet,
        tolerance(),
        &[],
        |_, _| true,
        |_| Some((badf.clone(), EvalContext::default())),
    )
    .unwrap();
    cmp.assert_clean(sheet.interior_pixels(0.95));
    println!(
        "{label}: {} pixels, max error {:.3}/255",
        cmp.pixels, cmp.max_err
    );
}

/// An HDR camera with 4× MSAA (and no tonemapping) draws what the LDR camera draws: the
/// reference, within 2/255, on every interior pixel.
#[test]
fn an_hdr_camera_with_msaa_draws_the_reference() {
    swatch_matches_the_reference("HDR + MSAA", |_| {}, (Hdr, Msaa::Sample4));
}

/// With deferred rendering as the default opaque method and a deferred prepass on the camera,
/// a BADF material still draws (forward) and matches the reference.
#[test]
fn a_deferred_camera_draws_badf_materials_forward() {
    swatch_matches_the_reference(
        "deferred camera",
        |app| {
            app.world_mut()
                .insert_resource(DefaultOpaqueRendererMethod::deferred());
        },
        (DepthPrepass, DeferredPrepass),
    );
}

/// `bevy_mod_outline` on a BADF mesh: the outline ring around the silhouette in its colour, the
/// BADF inside it (the reference) and the background beyond.
#[test]
fn an_outlined_badf_mesh_renders_its_outline_and_its_badf() {
    use bevy_mod_outline::{OutlinePlugin, OutlineVolume};
    let mut app = Headless::quiet_with(|app| {
        app.add_plugins(OutlinePlugin::EXTRUDE_VERTEX);
    });
    let badf = smooth();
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

/// Bloom on an HDR camera: an emissive BADF swatch (emission well above 1) spreads a halo over
/// the background around it, where without bloom the background is exactly the clear colour;
/// inside the swatch bloom only adds light (no interior pixel darker than without it).
#[test]
fn an_emissive_badf_blooms_on_an_hdr_camera() {
    let mut app = Headless::quiet();
    let mut glowing = BadfMaterial::new(smooth()).unwrap();
    glowing.surface.emissive = LinearRgba::rgb(6.0, 4.0, 2.0);
    let sheet = SwatchSheet::for_count(1, 96);
    let scene = sheet.spawn(app.world_mut(), vec![glowing]);
    app.world_mut().entity_mut(scene.camera).insert(Hdr);
    let plain = app.capture(&scene.target).unwrap();
    app.world_mut()
        .entity_mut(scene.camera)
        .insert(bevy::post_process::bloom::Bloom::NATURAL);
    let bloomed = app.capture(&scene.target).unwrap();
    let (plain, bloomed) = (plain.data.unwrap(), bloomed.data.unwrap());
    let (w, h) = sheet.size();
    let (mut background, mut haloed, mut interior, mut darker) = (0, 0, 0, 0);
    for py in 0..h {
        for px in 0..w {
            let o = ((py * w + px) * 4) as usize;
            let rgb = |d: &[u8]| [d[o], d[o + 1], d[o + 2]].map(i32::from);
            let (a, b) = (rgb(&plain), rgb(&bloomed));
            if sheet.normal_at(px, py, 0.95).is_some() {
                interior += 1;
                darker += usize::from((0..3).any(|c| b[c] < a[c] - 1));
            } else if sheet.normal_at(px, py, 1.1).is_none() {
                // Beyond the silhouette (and its antialiased edge): the clear colour without
                // bloom, lit by the halo with it.
                background += 1;
                assert_eq!(a, [0, 0, 0], "pixel ({px},{py}) without bloom");
                haloed += usize::from(b.iter().any(|&v| v >= 3));
            }
        }
    }
    println!(
        "bloom: {haloed} of {background} background pixels haloed, {darker} of {interior} interior pixels darker"
    );
    assert!(
        background > 1000 && interior > 5000,
        "{background}, {interior}"
    );
    assert!(
        haloed * 2 > background,
        "only {haloed} of {background} background pixels haloed"
    );
    assert_eq!(darker, 0);
}
