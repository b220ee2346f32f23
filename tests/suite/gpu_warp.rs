//! Warped layers on lavapipe (model::Warp): a square, a split and a hair-sheen highlight, a
//! moved, turned and stretched diffuse shape, a warped screen layer and one in a frame that
//! follows the camera, and the limits (zero scale, full split, a quarter turn, the grazing
//! band of the swatch) — each swatch against the f64 reference at the sphere's analytic
//! tangent, per pixel; and a mesh without tangents, drawn unwarped with one warning until it
//! gains them.

use core::f64::consts::{FRAC_PI_2, PI};

use bevy::math::{DQuat, DVec2, DVec3};
use bevy::prelude::*;
use bevy_badf::headless::{Headless, SwatchSheet, Tolerance, compare_surfaces_with_tangents};
use bevy_badf::material::{BadfMaterial, SurfaceSample, UnwarpedMeshes};
use bevy_badf::meshes::{sphere_y, sphere_y_tangent};
use bevy_badf::model::*;

const TOL: f64 = 2.0 / 255.0;
/// Compared radius of each swatch: n · v down to 0.24 (the grazing band of a sphere seen
/// head-on).
const MAX_R: f64 = 0.97;

fn warp(f: impl FnOnce(&mut Warp)) -> Warp {
    let mut w = Warp::IDENTITY;
    f(&mut w);
    w
}

fn layer(shading: ShadingType, light: DVec3, profile: (f64, f64, f64), blend: Blend) -> Layer {
    let (t, f, c) = profile;
    Layer::new(
        light,
        shading,
        Profile::new(t, f, c).unwrap(),
        Rgba::rgb(1.0, 0.85, 0.6),
        blend,
    )
    .unwrap()
}

/// (name, BADF, frame): one warped layer over a fill each.
fn cases() -> Vec<(&'static str, Badf, IlluminationFrame)> {
    let key = DVec3::new(0.3, 0.4, 1.0);
    let bg = Rgba::rgb(0.12, 0.1, 0.2);
    let spec =
        |w: Warp| layer(ShadingType::Specular, key, (0.0, 0.25, 0.55), Blend::Add).with_warp(w);
    let one = |l: Layer| Badf::new(bg, vec![Layer::fill(Rgba::rgb(0.3, 0.25, 0.4)), l]).unwrap();
    let world = IlluminationFrame::world(DQuat::from_rotation_y(0.2));
    vec![
        ("square", one(spec(warp(|w| w.squareness = 1.0))), world),
        (
            "split",
            one(spec(warp(|w| w.split = DVec2::new(0.35, 0.0)))),
            world,
        ),
        (
            "hair sheen",
            one(spec(warp(|w| w.scale = DVec2::new(0.0, 2.5)))),
            world,
        ),
        (
            "moved, turned, stretched diffuse",
            one(
                layer(ShadingType::Diffuse, key, (0.1, 0.5, 1.1), Blend::Alpha).with_warp(warp(
                    |w| {
                        w.translation = DVec2::new(0.3, -0.2);
                        w.rotation = 0.6;
                        w.scale = DVec2::new(2.0, 0.7);
                        w.squareness = 0.3;
                    },
                )),
            ),
            world,
        ),
        (
            "screen",
            one(layer(
                ShadingType::Screen,
                DVec3::Z,
                (0.9, 1.1, 1.5),
                Blend::Multiply,
            )
            .with_warp(warp(|w| {
                w.scale = DVec2::new(1.0, 0.5);
                w.squareness = 0.5;
            }))),
            world,
        ),
        (
            "frame in view space",
            one(
                layer(ShadingType::Diffuse, key, (0.0, 0.4, 0.9), Blend::Add).with_warp(warp(
                    |w| {
                        w.rotation = -0.8;
                        w.scale = DVec2::new(0.4, 1.6);
                    },
                )),
            ),
            IlluminationFrame::view(DQuat::from_rotation_x(0.3)),
        ),
        (
            "zero scale",
            one(spec(warp(|w| w.scale = DVec2::ZERO))),
            world,
        ),
        (
            "full split",
            one(spec(warp(|w| w.split = DVec2::new(PI, 0.0)))),
            world,
        ),
        (
            "quarter turn",
            one(spec(warp(|w| {
                w.rotation = FRAC_PI_2;
                w.scale = DVec2::new(2.5, 0.0);
            }))),
            world,
        ),
        (
            "extreme scale",
            one(spec(warp(|w| {
                w.scale = DVec2::new(MAX_WARP_SCALE, 0.05);
                w.translation = DVec2::new(-PI, 0.1);
            }))),
            world,
        ),
    ]
}

#[test]
fn warped_layers_render_like_the_reference() {
    let cases = cases();
    let sheet = SwatchSheet::for_count(cases.len(), 64);
    let mut app = Headless::quiet();
    let materials = cases
        .iter()
        .map(|(_, b, f)| BadfMaterial::new(b.clone()).unwrap().with_frame(*f))
        .collect();
    let scene = sheet.spawn(app.world_mut(), materials);
    let (sectors, stacks) = sheet.tessellation();
    *app.world_mut()
        .resource_mut::<Assets<Mesh>>()
        .get_mut(&scene.mesh)
        .unwrap() = sphere_y(sectors, stacks);
    let image = app.capture(&scene.target).unwrap();
    let tolerance = Tolerance {
        max_r: MAX_R,
        delta: 3e-3,
        color: TOL,
    };
    let reference = |i: u32| {
        cases.get(i as usize).map(|(_, b, f)| {
            let ctx = EvalContext {
                frame: *f,
                ..Default::default()
            };
            (b.clone(), ctx)
        })
    };
    let cmp = compare_surfaces_with_tangents(
        &image,
        &sheet,
        tolerance,
        &[],
        |_, _| true,
        None,
        sphere_y_tangent,
        reference,
        |_| SurfaceSample::PLAIN,
    )
    .unwrap();
    for (i, (name, ..)) in cases.iter().enumerate() {
        println!(
            "{name}: {} pixels, {} outside",
            cmp.per_swatch[i], cmp.outside_per_swatch[i]
        );
    }
    println!("warps: max error {:.3}/255", cmp.max_err);
    cmp.assert_clean(cases.len() * sheet.interior_pixels(MAX_R));
    assert!(cmp.max_err <= 2.0, "max error {}/255", cmp.max_err);
    // The warps change the picture: each warped swatch differs from its unwarped layer on a
    // good share of its pixels (the full split and zero scale most of all).
    let unwarped = |b: &Badf| {
        let mut b = b.clone();
        b.layers.iter_mut().for_each(|l| l.warp = None);
        b
    };
    let data = image.data.as_ref().unwrap();
    let (w, h) = sheet.size();
    for (i, (name, badf, frame)) in cases.iter().enumerate() {
        let plain = unwarped(badf);
        let ctx = EvalContext {
            frame: *frame,
            ..Default::default()
        };
        let mut changed = 0;
        for py in 0..h {
            for px in 0..w {
                let Some((s, n)) = sheet.normal_at(px, py, MAX_R) else {
                    continue;
                };
                if s as usize != i {
                    continue;
                }
                let want = plain.eval(n, DVec3::Z, &ctx);
                let o = ((py * w + px) * 4) as usize;
                let got = f64::from(data[o]) / 255.0;
                changed += usize::from((got - want[0]).abs() > 4.0 / 255.0);
            }
        }
        assert!(
            changed > 100,
            "{name}: only {changed} pixels differ from the unwarped layer"
        );
    }
}

#[test]
fn a_mesh_without_tangents_draws_the_layer_unwarped_with_one_warning() {
    let (_, badf, frame) = cases().swap_remove(0);
    let sheet = SwatchSheet::single(64);
    let mut app = Headless::quiet();
    let scene = sheet.spawn(
        app.world_mut(),
        vec![BadfMaterial::new(badf.clone()).unwrap().with_frame(frame)],
    );
    // The sheet's own sphere has no tangents.
    assert!(
        !app.world()
            .resource::<Assets<Mesh>>()
            .get(&scene.mesh)
            .unwrap()
            .contains_attribute(Mesh::ATTRIBUTE_TANGENT)
    );
    let tolerance = Tolerance {
        max_r: MAX_R,
        delta: 3e-3,
        color: TOL,
    };
    let ctx = EvalContext {
        frame,
        ..Default::default()
    };
    let compare = |image: &Image, tangents: bool| {
        let reference = |i: u32| (i == 0).then(|| (badf.clone(), ctx));
        let surface = |_| SurfaceSample::PLAIN;
        if tangents {
            compare_surfaces_with_tangents(
                image,
                &sheet,
                tolerance,
                &[],
                |_, _| true,
                None,
                sphere_y_tangent,
                reference,
                surface,
            )
        } else {
            // Without tangents the reference draws the warped layer unwarped.
            bevy_badf::headless::compare_surfaces(
                image,
                &sheet,
                tolerance,
                &[],
                |_, _| true,
                None,
                reference,
                surface,
            )
        }
        .unwrap()
    };
    let image = app.capture(&scene.target).unwrap();
    compare(&image, false).assert_clean(sheet.interior_pixels(MAX_R));
    let warned = |app: &Headless| app.world().resource::<UnwarpedMeshes>().0.clone();
    let pair = (scene.mesh.id(), scene.materials[0].id());
    assert_eq!(warned(&app).into_iter().collect::<Vec<_>>(), vec![pair]);
    // More frames: still the one pair (warned once).
    app.update();
    assert_eq!(warned(&app).len(), 1);
    // The mesh gains tangents: warped from then on, and no longer listed.
    let (sectors, stacks) = sheet.tessellation();
    *app.world_mut()
        .resource_mut::<Assets<Mesh>>()
        .get_mut(&scene.mesh)
        .unwrap() = sphere_y(sectors, stacks);
    let image = app.capture(&scene.target).unwrap();
    compare(&image, true).assert_clean(sheet.interior_pixels(MAX_R));
    assert!(warned(&app).is_empty());
}
