//! Meshes the crate generates for previews, galleries and tests: a finely tessellated unit
//! sphere (the swatch), a torus and a blobby shape like the paper's Figure 2. Generated, so no
//! third-party asset or licence is involved.

use bevy::asset::RenderAssetUsages;
use bevy::math::{DVec3, DVec4, Vec3};
use bevy::mesh::{Indices, Mesh, PrimitiveTopology};
use bevy::prelude::*;

/// A unit sphere with `sectors` × `stacks` quads (UV sphere). With 512 × 256 its interpolated
/// normals match the analytic ones to ~1e-4 rad, which is what swatch tests need.
pub fn sphere(sectors: u32, stacks: u32) -> Mesh {
    Sphere::new(1.0).mesh().uv(sectors.max(3), stacks.max(2))
}

/// The unit UV sphere of [`sphere`] turned so its poles lie on ±Y (the texture's u runs
/// around +Y, its v from the north pole down), with tangents (`Mesh::generate_tangents`): the
/// swatch of warped layers, whose tangent frame at the front faces the viewer horizontally.
/// Its tangent at world normal `n` is [`sphere_y_tangent`].
pub fn sphere_y(sectors: u32, stacks: u32) -> Mesh {
    let mut mesh =
        sphere(sectors, stacks).rotated_by(Quat::from_rotation_x(-core::f32::consts::FRAC_PI_2));
    mesh.generate_tangents()
        .expect("a UV sphere has positions, normals, UVs and indices");
    mesh
}

/// The analytic tangent of [`sphere_y`] (placed without rotation) at unit normal `n`: the
/// direction of increasing u, `Y × n` normalized, with handedness +1 (the bitangent `n × t`
/// points north, as `generate_tangents` makes it for Bevy's flipped v), as the mesh has it
/// away from the poles; +X at a pole.
pub fn sphere_y_tangent(n: DVec3) -> DVec4 {
    DVec3::Y
        .cross(n)
        .try_normalize()
        .unwrap_or(DVec3::X)
        .extend(1.0)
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
            // Counter-clockwise seen from outside (b is one stack further south).
            indices.extend_from_slice(&[a, a + 1, b, a + 1, b + 1, b]);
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

/// r(u) and its gradient in R³ (evaluated at the unit direction u): Gaussian bumps and dents
/// `Σ a_k exp(s_k (u·d_k − 1))` on the unit sphere.
fn blob_radius(u: Vec3) -> (f32, Vec3) {
    const FEATURES: [([f32; 3], f32, f32); 6] = [
        ([0.0, 1.0, 0.2], 0.35, 3.0),
        ([0.9, -0.3, 0.3], 0.30, 4.0),
        ([-0.8, -0.5, 0.4], 0.25, 5.0),
        ([0.2, 0.1, 1.0], -0.18, 9.0),
        ([-0.4, 0.6, 0.7], 0.12, 14.0),
        ([0.3, -0.9, -0.3], 0.20, 4.0),
    ];
    let mut r = 1.0;
    let mut grad = Vec3::ZERO;
    for (d, a, s) in FEATURES {
        let d = Vec3::from(d).normalize();
        let e = a * (s * (u.dot(d) - 1.0)).exp();
        r += e;
        grad += s * e * d;
    }
    (r, grad)
}

/// The inside of a unit sphere: normals point to its centre and the winding is reversed, so a
/// camera outside sees the far half's inner surface, a concave spherical bowl of radius 1
/// (principal curvatures −1, −1 seen from the camera). For curvature tests and previews.
pub fn bowl(sectors: u32, stacks: u32) -> Mesh {
    let mut mesh = sphere(sectors, stacks);
    if let Some(bevy::mesh::VertexAttributeValues::Float32x3(normals)) =
        mesh.attribute_mut(Mesh::ATTRIBUTE_NORMAL)
    {
        normals.iter_mut().for_each(|n| *n = n.map(|x| -x));
    }
    mesh.invert_winding()
        .expect("a UV sphere is an indexed triangle list");
    mesh
}

/// A cylinder of radius 1 and height 2 along +Y with smooth side normals and `resolution`
/// sides: principal curvatures 1 and 0 on its side.
pub fn cylinder(resolution: u32) -> Mesh {
    Cylinder::new(1.0, 2.0)
        .mesh()
        .resolution(resolution.max(3))
        .build()
}
