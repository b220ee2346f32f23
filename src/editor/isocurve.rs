//! The isocurve widgets of Figure 3 on a mesh: where a layer's parametrization u equals its
//! offset, fall-off or cut-off, as world-space line segments (marching triangles over the
//! mesh's vertex normals), and the surface point under a pointer ray, so a drag can read u there.

use bevy::math::{Affine3A, DVec3, Dir3, Ray3d, Vec2, Vec3, Vec4};
use bevy::mesh::{Indices, Mesh, VertexAttributeValues};
use bevy::picking::mesh_picking::ray_cast::{Backfaces, ray_mesh_intersection};
use bevy::transform::components::GlobalTransform;

use super::param::ProfileParam;
use crate::model::{Badf, EvalContext, SurfacePoint};

/// A mesh's triangles in world space, with vertex normals: what the isocurves and the picking
/// work on. Build it once per mesh and transform change.
#[derive(Clone, Debug, Default)]
pub struct SurfaceMesh {
    /// World-space vertex positions.
    pub positions: Vec<Vec3>,
    /// World-space unit vertex normals.
    pub normals: Vec<Vec3>,
    /// World-space unit vertex tangents (w the handedness), where the mesh has them: a warped
    /// layer's isocurves follow its warp there.
    pub tangents: Option<Vec<Vec4>>,
    /// Triangles, three vertex indices each.
    pub triangles: Vec<[u32; 3]>,
}

/// Why a mesh cannot be used for isocurves.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SurfaceMeshError {
    /// The mesh lacks positions or normals as `Float32x3`.
    #[error("the mesh has no {0} attribute as Float32x3 (isocurves need positions and normals)")]
    Missing(&'static str),
    /// Not a triangle list.
    #[error("the mesh is not a triangle list")]
    NotTriangles,
}

fn float3(mesh: &Mesh, id: bevy::mesh::MeshVertexAttribute) -> Option<&[[f32; 3]]> {
    match mesh.attribute(id)? {
        VertexAttributeValues::Float32x3(v) => Some(v),
        _ => None,
    }
}

impl SurfaceMesh {
    /// The triangles of `mesh` placed by `transform` (normals by its inverse transpose).
    pub fn new(mesh: &Mesh, transform: &GlobalTransform) -> Result<Self, SurfaceMeshError> {
        if mesh.primitive_topology() != bevy::mesh::PrimitiveTopology::TriangleList {
            return Err(SurfaceMeshError::NotTriangles);
        }
        let p =
            float3(mesh, Mesh::ATTRIBUTE_POSITION).ok_or(SurfaceMeshError::Missing("position"))?;
        let n = float3(mesh, Mesh::ATTRIBUTE_NORMAL).ok_or(SurfaceMeshError::Missing("normal"))?;
        let affine = transform.affine();
        let normal_matrix = affine.matrix3.inverse().transpose();
        let positions = p
            .iter()
            .map(|&x| affine.transform_point3(Vec3::from(x)))
            .collect();
        let normals = n
            .iter()
            .map(|&x| {
                (normal_matrix * bevy::math::Vec3A::from(Vec3::from(x)))
                    .normalize_or_zero()
                    .into()
            })
            .collect();
        let flat: Vec<u32> = match mesh.indices() {
            Some(Indices::U16(i)) => i.iter().map(|&x| x as u32).collect(),
            Some(Indices::U32(i)) => i.clone(),
            None => (0..p.len() as u32).collect(),
        };
        let triangles = flat
            .chunks_exact(3)
            .map(|t| [t[0], t[1], t[2]])
            .filter(|t| t.iter().all(|&i| (i as usize) < p.len()))
            .collect();
        // As Bevy's `mesh_tangent_local_to_world`: xyz by the transform, w × its handedness.
        let handedness = affine.matrix3.determinant().signum();
        let tangents = match mesh.attribute(Mesh::ATTRIBUTE_TANGENT) {
            Some(VertexAttributeValues::Float32x4(t)) => Some(
                t.iter()
                    .map(|&[x, y, z, w]| {
                        let t = Vec3::from(affine.matrix3 * bevy::math::Vec3A::new(x, y, z));
                        t.normalize_or_zero().extend(w * handedness)
                    })
                    .collect(),
            ),
            _ => None,
        };
        Ok(Self {
            positions,
            normals,
            tangents,
            triangles,
        })
    }

    /// The reference's view of vertex `i` seen from `eye`: its normal, view direction and
    /// tangent (where the mesh has them).
    fn point(&self, i: usize, eye: Vec3) -> SurfacePoint {
        let p = SurfacePoint::new(
            self.normals[i].as_dvec3(),
            (eye - self.positions[i]).as_dvec3(),
        );
        match &self.tangents {
            Some(t) => p.with_tangent(t[i].as_dvec4()),
            None => p,
        }
    }

    /// u (rad) of layer `layer` at every vertex, seen from `eye` (world position of the camera;
    /// the view direction at a vertex is towards it). `None` when there is no such layer.
    pub fn parameter(
        &self,
        badf: &Badf,
        layer: usize,
        eye: Vec3,
        ctx: &EvalContext,
    ) -> Option<Vec<f64>> {
        (0..self.positions.len())
            .map(|i| badf.layer_parameter_at(layer, &self.point(i, eye), ctx))
            .collect()
    }

    /// Line segments (world space) where `values` (one per vertex) crosses `level`, lifted by
    /// `lift` along the normal so they draw over the surface.
    pub fn isoline(&self, values: &[f64], level: f64, lift: f32) -> Vec<[Vec3; 2]> {
        let mut segments = Vec::new();
        for tri in &self.triangles {
            let idx = tri.map(|i| i as usize);
            let d = idx.map(|i| values[i] - level);
            let mut points = [Vec3::ZERO; 2];
            let mut found = 0;
            for (a, b) in [(0, 1), (1, 2), (2, 0)] {
                // A crossing on the half-open edge: each vertex exactly on the level counts once.
                if (d[a] < 0.0) != (d[b] < 0.0) && found < 2 {
                    let t = (d[a] / (d[a] - d[b])) as f32;
                    let (ia, ib) = (idx[a], idx[b]);
                    let p = self.positions[ia].lerp(self.positions[ib], t);
                    let n = self.normals[ia]
                        .lerp(self.normals[ib], t)
                        .normalize_or_zero();
                    points[found] = p + n * lift;
                    found += 1;
                }
            }
            if found == 2 {
                segments.push(points);
            }
        }
        segments
    }

    /// The isocurves u = τ, f, c of layer `layer` (see [`SurfaceMesh::isoline`]).
    pub fn isocurves(
        &self,
        badf: &Badf,
        layer: usize,
        eye: Vec3,
        ctx: &EvalContext,
        lift: f32,
    ) -> Vec<(ProfileParam, Vec<[Vec3; 2]>)> {
        let (Some(values), Some(l)) = (
            self.parameter(badf, layer, eye, ctx),
            badf.layers.get(layer),
        ) else {
            return Vec::new();
        };
        ProfileParam::ALL
            .iter()
            .map(|&param| (param, self.isoline(&values, param.get(&l.profile), lift)))
            .collect()
    }

    /// The nearest surface point hit by the ray from `origin` along `dir` (world space): its
    /// position and the interpolated unit normal there, front or back faces (Bevy's mesh
    /// picking intersection). `None` when the ray misses.
    pub fn ray_hit(&self, origin: Vec3, dir: Vec3) -> Option<(Vec3, Vec3)> {
        self.ray_hit_point(origin, dir).map(|h| (h.point, h.normal))
    }

    /// As [`SurfaceMesh::ray_hit`], with the interpolated tangent there (where the mesh has
    /// tangents), for [`parameter_at`].
    pub fn ray_hit_point(&self, origin: Vec3, dir: Vec3) -> Option<SurfaceHit> {
        let ray = Ray3d::new(origin, Dir3::new(dir).ok()?);
        let hit = ray_mesh_intersection(
            ray,
            &Affine3A::IDENTITY,
            bytemuck::cast_slice::<Vec3, [f32; 3]>(&self.positions),
            Some(bytemuck::cast_slice::<Vec3, [f32; 3]>(&self.normals)),
            Some(self.triangles.as_flattened()),
            None,
            Backfaces::Include,
        )?;
        let tangent = match (&self.tangents, hit.triangle_index) {
            (Some(t), Some(k)) => self.triangles.get(k).map(|tri| {
                let b = hit.barycentric_coords;
                let [x, y, z] = tri.map(|i| t[i as usize]);
                (x * b.x + y * b.y + z * b.z).truncate().extend(x.w)
            }),
            _ => None,
        };
        Some(SurfaceHit {
            point: hit.point,
            normal: hit.normal.normalize_or_zero(),
            tangent,
        })
    }
}

/// A surface point under a pointer ray ([`SurfaceMesh::ray_hit_point`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceHit {
    /// World position.
    pub point: Vec3,
    /// Interpolated unit normal.
    pub normal: Vec3,
    /// Interpolated world tangent (w the handedness), where the mesh has tangents.
    pub tangent: Option<Vec4>,
}

/// The isocurve nearest to `cursor` (viewport pixels) and its distance in pixels, with
/// `project` mapping a world point to the viewport (`None` when behind the camera).
pub fn nearest_isocurve(
    curves: &[(ProfileParam, Vec<[Vec3; 2]>)],
    cursor: Vec2,
    project: impl Fn(Vec3) -> Option<Vec2>,
) -> Option<(ProfileParam, f32)> {
    let mut best: Option<(ProfileParam, f32)> = None;
    for (param, segments) in curves {
        for [a, b] in segments {
            let (Some(a), Some(b)) = (project(*a), project(*b)) else {
                continue;
            };
            let ab = b - a;
            let t = ((cursor - a).dot(ab) / ab.length_squared().max(1e-12)).clamp(0.0, 1.0);
            let d = cursor.distance(a + ab * t);
            if best.is_none_or(|(_, bd)| d < bd) {
                best = Some((*param, d));
            }
        }
    }
    best
}

/// The value u (rad) of layer `layer` at a surface point `hit`, seen from `eye` (u' of a warped
/// layer where the hit has a tangent): what an isocurve dragged onto that point is set to.
pub fn parameter_at(
    badf: &Badf,
    layer: usize,
    hit: &SurfaceHit,
    eye: Vec3,
    ctx: &EvalContext,
) -> Option<f64> {
    let p = SurfacePoint::new(hit.normal.as_dvec3(), DVec3::from(eye - hit.point));
    let p = match hit.tangent {
        Some(t) => p.with_tangent(t.as_dvec4()),
        None => p,
    };
    badf.layer_parameter_at(layer, &p, ctx)
}
