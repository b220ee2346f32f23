//! The generated meshes are closed the right way round: every triangle is counter-clockwise
//! seen from outside, i.e. its face normal agrees with its vertex normals (else back-face
//! culling would show the inside).

use bevy::math::Vec3;
use bevy::mesh::{Indices, Mesh, VertexAttributeValues};
use bevy_badf::meshes;

fn check(name: &str, mesh: &Mesh) {
    let Some(VertexAttributeValues::Float32x3(p)) = mesh.attribute(Mesh::ATTRIBUTE_POSITION) else {
        panic!("{name}: positions")
    };
    let Some(VertexAttributeValues::Float32x3(n)) = mesh.attribute(Mesh::ATTRIBUTE_NORMAL) else {
        panic!("{name}: normals")
    };
    let idx: Vec<usize> = match mesh.indices().expect("indexed") {
        Indices::U16(i) => i.iter().map(|&x| x as usize).collect(),
        Indices::U32(i) => i.iter().map(|&x| x as usize).collect(),
    };
    let (mut agree, mut disagree) = (0, 0);
    for t in idx.chunks(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| Vec3::from(p[i]));
        let face = (b - a).cross(c - a);
        if face.length_squared() < 1e-14 {
            continue; // degenerate (a pole)
        }
        let normal = Vec3::from(n[t[0]]) + Vec3::from(n[t[1]]) + Vec3::from(n[t[2]]);
        if face.dot(normal) > 0.0 {
            agree += 1
        } else {
            disagree += 1
        }
    }
    assert!(
        agree > 100 && disagree == 0,
        "{name}: {agree} triangles agree, {disagree} are wound inside out"
    );
    for v in n {
        assert!(
            (Vec3::from(*v).length() - 1.0).abs() < 1e-4,
            "{name}: normal not unit"
        );
    }
}

#[test]
fn generated_meshes_face_outwards() {
    check("sphere", &meshes::sphere(64, 32));
    check("torus", &meshes::torus());
    check("blob", &meshes::blob(96, 48));
}

/// The warp swatch's tangents (Mesh::generate_tangents on the sphere turned to ±Y poles) are
/// `meshes::sphere_y_tangent`, the reference's, away from the poles (|n_y| ≤ 0.9): direction
/// within 0.03 rad (mikktspace averages the triangles around a vertex) and the same
/// handedness, at every such vertex.
#[test]
fn the_y_sphere_has_the_analytic_tangents() {
    let mesh = meshes::sphere_y(128, 64);
    check("sphere_y", &mesh);
    let Some(VertexAttributeValues::Float32x3(n)) = mesh.attribute(Mesh::ATTRIBUTE_NORMAL) else {
        panic!("normals")
    };
    let Some(VertexAttributeValues::Float32x4(t)) = mesh.attribute(Mesh::ATTRIBUTE_TANGENT) else {
        panic!("tangents")
    };
    let mut compared = 0;
    for (n, t) in n.iter().zip(t) {
        let n = Vec3::from(*n).as_dvec3();
        if n.y.abs() > 0.9 {
            continue;
        }
        let want = meshes::sphere_y_tangent(n);
        let got = bevy::math::Vec4::from(*t).as_dvec4();
        let angle = got.truncate().angle_between(want.truncate());
        assert!(angle < 0.03, "tangent at {n:?}: {got:?} vs {want:?}");
        assert_eq!(got.w, want.w, "handedness at {n:?}");
        compared += 1;
    }
    assert!(compared > 5000, "{compared} vertices compared");
}
