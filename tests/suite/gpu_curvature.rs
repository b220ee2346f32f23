//! The curvature pass on lavapipe against analytic curvatures (see `bevy_badf::curvature` for
//! the formula): spheres, a bowl, a cylinder and a plane, orthographic and perspective, and
//! silhouettes. Its behaviour in scenes is in `gpu_curvature_scenes.rs`.

use crate::common;

use bevy::prelude::*;
use bevy_badf::curvature::CurvatureSettings;
use bevy_badf::meshes;
use common::curvature::*;

#[test]
fn a_frontal_sphere_has_constant_kappa_one_over_its_screen_radius() {
    // r = ½ viewport height: κ = 2 over the whole disc.
    let mut s = make(vec![(sphere_mesh(), Transform::default())]);
    let k = kappa(&mut s);
    assert_close("sphere r = 1/2, centre", &k, 2.0, 0.05, 0.05);
    assert_close("sphere r = 1/2, disc", &k, 2.0, 0.9, 0.05);
    // Half the size on screen: twice the curvature.
    let mut s = make(vec![(
        sphere_mesh(),
        Transform::from_scale(Vec3::splat(0.5)),
    )]);
    let k = kappa(&mut s);
    assert_close("sphere r = 1/4, centre", &k, 4.0, 0.025, 0.05);
    assert_close("sphere r = 1/4, disc", &k, 4.0, 0.45, 0.05);
}

#[test]
fn settings_scale_kappa() {
    let mut s = make(vec![(sphere_mesh(), Transform::default())]);
    s.h.world_mut()
        .entity_mut(s.camera)
        .insert(CurvatureSettings {
            scale: -0.25,
            radius: 4,
            ..default()
        });
    let k = kappa(&mut s);
    assert_close("sphere, scale −¼, radius 4", &k, -0.5, 0.5, 0.02);
}

#[test]
fn a_perspective_sphere_matches_at_its_centre() {
    // κ = 2 tan(fov/2) (D − R)/R at the centre.
    let (d, fov) = (4.0f32, 0.8f32);
    let want = 2.0 * (fov as f64 / 2.0).tan() * (d as f64 - 1.0);
    let mut s = scene(
        vec![(sphere_mesh(), Transform::default())],
        shaped_material(),
        |t| perspective_camera(t, d, fov),
    );
    let k = kappa(&mut s);
    assert_close("perspective sphere, centre", &k, want, 0.03, 0.05);
}

#[test]
fn a_bowl_is_concave() {
    let mut s = make(vec![(meshes::bowl(512, 256), Transform::default())]);
    let k = kappa(&mut s);
    assert_close("bowl r = 1/2, centre", &k, -2.0, 0.05, 0.05);
    assert_close("bowl r = 1/2, disc", &k, -2.0, 0.9, 0.05);
}

/// The far half (z < 0) of the unit sphere, outward normals: an open bowl, seen from +Z as
/// its inside (back faces) and from −Z as its outside.
fn open_bowl() -> Mesh {
    use bevy::mesh::{Indices, VertexAttributeValues};
    let mut mesh = sphere_mesh();
    let Some(VertexAttributeValues::Float32x3(positions)) =
        mesh.attribute(Mesh::ATTRIBUTE_POSITION).cloned()
    else {
        panic!("a sphere has positions");
    };
    let indices: Vec<u32> = mesh
        .indices()
        .expect("indexed")
        .iter()
        .map(|i| i as u32)
        .collect();
    let kept: Vec<u32> = indices
        .chunks_exact(3)
        .filter(|t| t.iter().map(|&i| positions[i as usize][2]).sum::<f32>() < 0.0)
        .flatten()
        .copied()
        .collect();
    assert!(!kept.is_empty() && kept.len() < indices.len());
    mesh.insert_indices(Indices::U32(kept));
    mesh
}

/// A double-sided open bowl: from outside κ is that of the sphere (+2), from inside (its back
/// faces, whose normals the main pass flips towards the viewer) that of the bowl (−2). The
/// prepass must flip them too, or κ reads the outside's curvature on the inside.
#[test]
fn a_double_sided_open_bowl_has_its_curvature_from_either_side() {
    let double_sided = || {
        let mut m = shaped_material();
        m.double_sided = true;
        m
    };
    // Inside: the camera at +Z looks into the bowl.
    let mut s = scene(
        vec![(open_bowl(), Transform::default())],
        double_sided(),
        ortho_camera,
    );
    let k = kappa(&mut s);
    assert_close("open bowl, inside, centre", &k, -2.0, 0.05, 0.05);
    assert_close("open bowl, inside, disc", &k, -2.0, 0.85, 0.05);
    // Outside: the bowl turned to face the camera with its outer side.
    let mut s = scene(
        vec![(
            open_bowl(),
            Transform::from_rotation(Quat::from_rotation_y(core::f32::consts::PI)),
        )],
        double_sided(),
        ortho_camera,
    );
    let k = kappa(&mut s);
    assert_close("open bowl, outside, centre", &k, 2.0, 0.05, 0.05);
    assert_close("open bowl, outside, disc", &k, 2.0, 0.85, 0.05);
}

#[test]
fn a_cylinder_has_the_mean_of_its_principal_curvatures() {
    // Principal curvatures 1/r and 0, r = ½ viewport height: κ = ½ · 2 = 1.
    let mut s = make(vec![(meshes::cylinder(1024), Transform::default())]);
    let k = kappa(&mut s);
    let strip: Vec<usize> = (0..SIZE * SIZE)
        .filter(|i| {
            let (x, y) = ((i % SIZE) as f64 + 0.5, (i / SIZE) as f64 + 0.5);
            let c = SIZE as f64 / 2.0;
            ((x - c) / c).abs() <= 0.8 && ((y - c) / c).abs() <= 0.8
        })
        .map(|i| i as usize)
        .collect();
    assert!(strip.iter().all(|&i| k[i].is_finite()), "κ not written");
    let max = strip
        .iter()
        .map(|&i| (k[i] as f64 - 1.0).abs())
        .fold(0.0, f64::max);
    println!("cylinder: max relative error {max:.4} over |x|, |y| ≤ 0.8");
    assert!(max <= 0.05, "cylinder: {max}");
}

#[test]
fn a_plane_is_flat() {
    // The plane fills the view: every pixel has geometry, a written κ of 0 and the normal +Z.
    let plane = Plane3d::new(Vec3::Z, Vec2::ONE).mesh().build();
    let mut s = make(vec![(plane, Transform::default())]);
    let k = kappa(&mut s);
    let normals = s.h.read_f32(&s.aov.normal.clone()).unwrap();
    assert_eq!(k.len(), (SIZE * SIZE) as usize);
    let mut max = 0.0f32;
    for (i, (&kappa, n)) in k.iter().zip(normals.chunks_exact(4)).enumerate() {
        assert!(kappa.is_finite(), "κ of pixel {i} is {kappa} (not written)");
        assert!(n[3] == 1.0 && n[2] > 0.999, "pixel {i}: normal {n:?}");
        max = max.max(kappa.abs());
    }
    println!("plane: max |κ| {max:.2e} over {} pixels", k.len());
    assert!(max < 1e-3, "plane: {max}");
}

#[test]
fn silhouettes_have_no_false_curvature() {
    // A sphere of r = 1/4 in front of a plane: across the sphere's silhouette the depth jumps,
    // so the plane stays flat and the sphere keeps its own κ up to its rim.
    let plane = Plane3d::new(Vec3::Z, Vec2::ONE).mesh().build();
    let mut s = make(vec![
        (sphere_mesh(), Transform::from_scale(Vec3::splat(0.5))),
        (plane, Transform::from_xyz(0.0, 0.0, -1.0)),
    ]);
    let k = kappa(&mut s);
    assert!(k.iter().all(|x| x.is_finite()), "NaN or ∞ in κ");
    let c = SIZE as f64 / 2.0;
    let (mut plane_max, mut rim_min, mut rim_max) = (0.0f64, f64::MAX, 0.0f64);
    for (i, &x) in k.iter().enumerate() {
        let (px, py) = (
            (i as u32 % SIZE) as f64 + 0.5,
            (i as u32 / SIZE) as f64 + 0.5,
        );
        let r = ((px - c).powi(2) + (py - c).powi(2)).sqrt() / c;
        if r > 0.5 {
            plane_max = plane_max.max((x as f64).abs());
        } else if r > 0.4 && r < 0.48 {
            rim_min = rim_min.min(x as f64);
            rim_max = rim_max.max(x as f64);
        }
    }
    println!(
        "plane beside the silhouette: max |κ| {plane_max:.3}; sphere rim κ ∈ [{rim_min:.3}, {rim_max:.3}] (want 4)"
    );
    assert!(
        plane_max < 0.05,
        "false curvature on the plane: {plane_max}"
    );
    assert!(
        rim_min > 3.0 && rim_max < 5.0,
        "sphere rim κ ∈ [{rim_min}, {rim_max}]"
    );
}
