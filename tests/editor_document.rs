//! The editor's document without an app: layers added, removed, reordered, muted and soloed,
//! invalid edits refused with their field, isocurve drags, and the isocurves and ray picking on
//! a mesh.

mod common;

use core::f64::consts::PI;

use bevy::math::{DVec3, Vec3};
use bevy::prelude::*;
use bevy_badf::editor::*;
use bevy_badf::meshes;
use bevy_badf::model::*;
use common::editor::highlight;

#[test]
fn layers_are_added_removed_reordered_muted_and_soloed() {
    let mut doc = EditorDocument::starter();
    let base = doc.preset().badf.layers[0].clone();
    assert_eq!(doc.add_layer(usize::MAX, highlight()).unwrap(), 1);
    assert_eq!(doc.selected_layer, Some(1));
    doc.add_layer(0, Layer::fill(Rgba::new(0.1, 0.2, 0.3, 1.0)))
        .unwrap();
    let shading = |d: &EditorDocument| -> Vec<ShadingType> {
        d.preset().badf.layers.iter().map(|l| l.shading).collect()
    };
    use ShadingType::*;
    assert_eq!(shading(&doc), [Diffuse, Diffuse, Specular]);
    assert_eq!(doc.preset().badf.layers[1], base);

    doc.move_layer(2, 0).unwrap();
    assert_eq!(shading(&doc), [Specular, Diffuse, Diffuse]);
    assert_eq!(doc.preset().badf.layers[2], base);

    doc.set_muted(2, true).unwrap();
    let shown = doc.displayed();
    assert_eq!(shown.badf.layers.len(), 2);
    assert!(!shown.badf.layers.contains(&base));
    assert_eq!(
        doc.preset().badf.layers.len(),
        3,
        "muting does not edit the file"
    );

    doc.set_solo(Some(0)).unwrap();
    assert_eq!(doc.displayed().badf.layers, [highlight()]);
    doc.set_solo(None).unwrap();

    // Removing a layer below the muted one keeps the mute on the same layer.
    doc.remove_layer(0).unwrap();
    assert_eq!(doc.preset().badf.layers[1], base);
    assert!(doc.is_muted(1) && !doc.is_muted(0));

    assert!(matches!(
        doc.remove_layer(7),
        Err(EditError::NoSuch {
            what: "layer",
            index: 7,
            count: 2
        })
    ));
    for _ in 0..MAX_LAYERS - 2 {
        doc.add_layer(0, highlight()).unwrap();
    }
    assert!(matches!(
        doc.add_layer(0, highlight()),
        Err(EditError::Full { max: 16, .. })
    ));
}

#[test]
fn an_invalid_edit_is_refused_with_its_field_and_range_and_changes_nothing() {
    let mut doc = EditorDocument::starter();
    let before = doc.preset().clone();
    let mut bad = before.badf.layers[0].clone();
    bad.light = DVec3::ZERO;
    let err = doc.set_layer(0, bad).unwrap_err().to_string();
    assert!(err.contains("layers[0].light"), "{err}");
    let mut bad = before.badf.layers[0].clone();
    bad.color.g = f64::NAN;
    let err = doc.set_layer(0, bad).unwrap_err().to_string();
    assert!(err.contains("layers[0].color"), "{err}");
    let mut bad = before.badf.layers[0].clone();
    bad.profile.fall_off = 3.5;
    let err = doc.set_layer(0, bad).unwrap_err().to_string();
    assert!(
        err.contains("layers[0].fall_off") && err.contains("180"),
        "{err}"
    );
    assert_eq!(doc.preset(), &before);
}

#[test]
fn dragging_one_isocurve_pushes_the_others_to_keep_their_order() {
    let p = Profile {
        offset: 0.2,
        fall_off: 0.6,
        cut_off: 1.0,
    };
    let moved = ProfileParam::Offset.set(p, 1.2);
    assert_eq!(
        (moved.offset, moved.fall_off, moved.cut_off),
        (1.2, 1.2, 1.2)
    );
    let moved = ProfileParam::CutOff.set(p, 0.1);
    assert_eq!(
        (moved.offset, moved.fall_off, moved.cut_off),
        (0.1, 0.1, 0.1)
    );
    let moved = ProfileParam::FallOff.set(p, 9.0);
    assert_eq!((moved.offset, moved.fall_off, moved.cut_off), (0.2, PI, PI));
    assert_eq!(ProfileParam::FallOff.set(p, f64::NAN), p, "NaN is ignored");
}

#[test]
fn isocurves_on_a_sphere_lie_where_u_equals_the_parameter() {
    let mesh = meshes::sphere(128, 64);
    let surface = SurfaceMesh::new(&mesh, &GlobalTransform::IDENTITY).unwrap();
    let light = DVec3::new(0.3, 0.4, 1.0).normalize();
    let badf = Badf {
        background: Rgba::BLACK,
        layers: vec![Layer {
            light,
            shading: ShadingType::Diffuse,
            profile: Profile {
                offset: 0.4,
                fall_off: 0.9,
                cut_off: 1.6,
            },
            color: Rgba::WHITE,
            blend: Blend::Add,
            shape: None,
        }],
    };
    let ctx = EvalContext::default();
    let curves = surface.isocurves(&badf, 0, Vec3::new(0.0, 0.0, 5.0), &ctx, 0.0);
    assert_eq!(curves.len(), 3);
    for (param, segments) in &curves {
        let want = param.get(&badf.layers[0].profile);
        // A full circle on the sphere: its length is 2π sin(u).
        let length: f32 = segments.iter().map(|[a, b]| a.distance(*b)).sum();
        let circle = 2.0 * PI * want.sin();
        assert!(
            ((length as f64) - circle).abs() < 0.01 * circle,
            "{param:?}: length {length} vs {circle}"
        );
        for p in segments.iter().flatten() {
            let u = angle_between(p.as_dvec3().normalize(), light);
            assert!((u - want).abs() < 2e-3, "{param:?}: u = {u} vs {want}");
        }
    }
}

#[test]
fn a_ray_hits_the_surface_at_the_interpolated_normal() {
    let mesh = meshes::sphere(128, 64);
    let t = GlobalTransform::from(Transform::from_xyz(1.0, 0.0, 0.0).with_scale(Vec3::splat(2.0)));
    let surface = SurfaceMesh::new(&mesh, &t).unwrap();
    let (p, n) = surface
        .ray_hit(Vec3::new(1.6, 0.8, 10.0), -Vec3::Z)
        .unwrap();
    let want = Vec3::new(0.3, 0.4, (1.0f32 - 0.25).sqrt());
    assert!(n.distance(want) < 2e-3, "{n} vs {want}");
    assert!(
        p.distance(Vec3::new(1.0, 0.0, 0.0) + 2.0 * want) < 5e-3,
        "{p}"
    );
    assert!(
        surface
            .ray_hit(Vec3::new(4.0, 0.0, 10.0), -Vec3::Z)
            .is_none()
    );
    assert!(
        surface.ray_hit(Vec3::ZERO, Vec3::ZERO).is_none(),
        "a zero direction"
    );
}
