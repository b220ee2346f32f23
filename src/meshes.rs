//! Meshes the crate generates for previews, galleries and tests: a finely tessellated unit
//! sphere (the swatch), a torus and a blobby shape like the paper's Figure 2. Generated, so no
//! third-party asset or licence is involved.

use bevy::asset::RenderAssetUsages;
use bevy::math::Vec3;
use bevy::mesh::{Indices, Mesh, PrimitiveTopology};
use bevy::prelude::*;

/// A unit sphere with `sectors` × `stacks` quads (UV sphere). With 512 × 256 its interpolated
/// normals match the analytic ones to ~1e-4 rad, which is what swatch tests need.
pub fn sphere(sectors: u32, stacks: u32) -> Mesh {
    Sphere::new(1.0).mesh().uv(sectors.max(3), stacks.max(2))
}

/// A torus of major radius 0.7 and minor radius 0.3 (fits the unit sphere's bounds).
pub fn torus() -> Mesh {
    Torus::new(0.4, 1.0)
        .mesh()
        .major_resolution(128)
        .minor_resolution(64)
        .build()
}

/// A blobby, star-shaped surface r(u) = 1 + a f(u) over the unit directions u, with analytic
/// normals: bumps, a saddle and a concave dent, for showing how shading follows shape.
pub fn blob(sectors: u32, stacks: u32) -> Mesh {
    let (sectors, stacks) = (sectors.max(8), stacks.max(4));
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut uvs = Vec::new();
    for j in 0..=stacks {
        let theta = core::f32::consts::PI * j as f32 / stacks as f32;
        for i in 0..=sectors {
            let phi = core::f32::consts::TAU * i as f32 / sectors as f32;
            let u = Vec3::new(
                theta.sin() * phi.cos(),
                theta.cos(),
                theta.sin() * phi.sin(),
            );
            let (r, grad) = blob_radius(u);
            // Tangential gradient of r; the normal of p = r(u) u is ∝ r u − ∇_S r.
            let grad_s = grad - grad.dot(u) * u;
            positions.push((r * u).to_array());
            normals.push((r * u - grad_s).normalize_or(u).to_array());
            uvs.push([i as f32 / sectors as f32, j as f32 / stacks as f32]);
        }
    }
    let mut indices = Vec::new();
    let row = sectors + 1;
    for j in 0..stacks {
        for i in 0..sectors {
            let (a, b) = (j * row + i, (j + 1) * row + i);
            indices.extend_from_slice(&[a, b, a + 1, a + 1, b, b + 1]);
        }
    }
    Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::default(),
    )
    .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
    .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, normals)
    .with_inserted_attribute(Mesh::ATTRIBUTE_UV_0, uvs)
    .with_inserted_indices(Indices::U32(indices))
}

/// r(u) and its gradient in R³ (evaluated at the unit direction u).
fn blob_radius(u: Vec3) -> (f32, Vec3) {
    let (a, b, c) = (0.18, 0.12, 0.25);
    let f1 = (3.0 * u.x).sin() * (2.0 * u.y).sin();
    let g1 = Vec3::new(
        3.0 * (3.0 * u.x).cos() * (2.0 * u.y).sin(),
        2.0 * (3.0 * u.x).sin() * (2.0 * u.y).cos(),
        0.0,
    );
    let f2 = (4.0 * u.z).cos() * u.y;
    let g2 = Vec3::new(0.0, (4.0 * u.z).cos(), -4.0 * (4.0 * u.z).sin() * u.y);
    // A dent around the direction d.
    let d = Vec3::new(0.5, 0.5, 0.707).normalize();
    let s = u.dot(d);
    let f3 = -(8.0 * (s - 1.0)).exp();
    let g3 = -8.0 * (8.0 * (s - 1.0)).exp() * d;
    (1.0 + a * f1 + b * f2 + c * f3, a * g1 + b * g2 + c * g3)
}
