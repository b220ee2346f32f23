//! A CPU rasterizer for the reference of arbitrary meshes (a loaded glTF model, not only the
//! swatch spheres): the triangles of each mesh under an orthographic camera looking down −Z,
//! sampled at pixel centres, with every attribute the shader reads interpolated in f64 as the
//! GPU interpolates it (linearly in screen space, which is perspective-correct under an
//! orthographic camera). Each pixel gets every fragment that covers it, nearest first, so a
//! reference can look through masked or blended surfaces.

use bevy::camera::{RenderTarget, ScalingMode};
use bevy::core_pipeline::tonemapping::{DebandDither, Tonemapping};
use bevy::math::{DAffine3, DMat3, DVec2, DVec3};
use bevy::mesh::{Indices, VertexAttributeValues};
use bevy::prelude::*;

/// An orthographic view down −Z: `width` × `height` pixels showing the world rectangle
/// centred on `center` (x, y), `pixels_per_unit` pixels per world unit. Pixel (0, 0) is the top
/// left; the pixel (px, py) has its centre at `center + ((px + ½ − width/2), −(py + ½ −
/// height/2)) / pixels_per_unit`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrthoView {
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// World x, y at the image centre.
    pub center: DVec2,
    /// Pixels per world unit (> 0).
    pub pixels_per_unit: f64,
}

impl OrthoView {
    /// The world (x, y) of a screen position in pixels (y down).
    pub fn world_xy(&self, sx: f64, sy: f64) -> DVec2 {
        DVec2::new(
            self.center.x + (sx - f64::from(self.width) / 2.0) / self.pixels_per_unit,
            self.center.y - (sy - f64::from(self.height) / 2.0) / self.pixels_per_unit,
        )
    }

    /// The screen position in pixels (y down) of world (x, y).
    pub fn screen(&self, p: DVec3) -> DVec2 {
        DVec2::new(
            (p.x - self.center.x) * self.pixels_per_unit + f64::from(self.width) / 2.0,
            (self.center.y - p.y) * self.pixels_per_unit + f64::from(self.height) / 2.0,
        )
    }

    /// World-space width and height of the view.
    pub fn world_size(&self) -> DVec2 {
        DVec2::new(f64::from(self.width), f64::from(self.height)) / self.pixels_per_unit
    }

    /// The camera of this view, rendering into `target` from height `z` (world units, above
    /// everything drawn) over a black clear colour, without tonemapping, dither or MSAA, so
    /// the target stores each fragment's value as the reference computes it.
    pub fn camera(&self, target: Handle<Image>, z: f32) -> impl Bundle + use<> {
        let size = self.world_size().as_vec2();
        (
            Camera3d::default(),
            Camera {
                clear_color: ClearColorConfig::Custom(Color::BLACK),
                ..default()
            },
            RenderTarget::Image(target.into()),
            Projection::from(OrthographicProjection {
                scaling_mode: ScalingMode::Fixed {
                    width: size.x,
                    height: size.y,
                },
                near: -2.0 * z,
                far: 2.0 * z,
                ..OrthographicProjection::default_3d()
            }),
            Transform::from_xyz(self.center.x as f32, self.center.y as f32, z),
            Tonemapping::None,
            DebandDither::Disabled,
            Msaa::Off,
        )
    }
}

/// One mesh to rasterize: its vertex data (as the GPU gets it) and where it is.
#[derive(Clone, Debug)]
pub struct RasterMesh {
    /// Which mesh this is (returned with each fragment: an index into the caller's list).
    pub id: usize,
    /// Local positions.
    pub positions: Vec<DVec3>,
    /// Local normals.
    pub normals: Vec<DVec3>,
    /// First UV set, if the mesh has one.
    pub uvs: Option<Vec<DVec2>>,
    /// Vertex colours (linear RGBA), if the mesh has them.
    pub colors: Option<Vec<[f64; 4]>>,
    /// Local tangents (xyz, handedness w), if the mesh has them.
    pub tangents: Option<Vec<[f64; 4]>>,
    /// Triangle list.
    pub indices: Vec<u32>,
    /// World from local.
    pub transform: DAffine3,
}

impl RasterMesh {
    /// The vertex data of a Bevy `mesh` (a triangle list with positions and normals; UVs and
    /// colours where it has them) at `transform`; `None` for a mesh without positions or
    /// normals.
    pub fn from_mesh(id: usize, mesh: &Mesh, transform: &GlobalTransform) -> Option<Self> {
        let vec3s = |attr| match mesh.attribute(attr)? {
            VertexAttributeValues::Float32x3(v) => Some(
                v.iter()
                    .map(|&p| Vec3::from(p).as_dvec3())
                    .collect::<Vec<_>>(),
            ),
            _ => None,
        };
        let positions = vec3s(Mesh::ATTRIBUTE_POSITION)?;
        let normals = vec3s(Mesh::ATTRIBUTE_NORMAL)?;
        let uvs = match mesh.attribute(Mesh::ATTRIBUTE_UV_0) {
            Some(VertexAttributeValues::Float32x2(v)) => {
                Some(v.iter().map(|&p| Vec2::from(p).as_dvec2()).collect())
            }
            _ => None,
        };
        let colors = match mesh.attribute(Mesh::ATTRIBUTE_COLOR) {
            Some(VertexAttributeValues::Float32x4(v)) => {
                Some(v.iter().map(|c| c.map(f64::from)).collect())
            }
            _ => None,
        };
        let tangents = match mesh.attribute(Mesh::ATTRIBUTE_TANGENT) {
            Some(VertexAttributeValues::Float32x4(v)) => {
                Some(v.iter().map(|c| c.map(f64::from)).collect())
            }
            _ => None,
        };
        let indices = match mesh.indices() {
            Some(Indices::U32(i)) => i.clone(),
            Some(Indices::U16(i)) => i.iter().map(|&x| u32::from(x)).collect(),
            None => (0..positions.len() as u32).collect(),
        };
        let a = transform.affine();
        Some(Self {
            id,
            positions,
            normals,
            uvs,
            colors,
            tangents,
            indices,
            transform: DAffine3::from_mat3_translation(
                DMat3::from_cols(
                    a.matrix3.x_axis.as_dvec3(),
                    a.matrix3.y_axis.as_dvec3(),
                    a.matrix3.z_axis.as_dvec3(),
                ),
                a.translation.as_dvec3(),
            ),
        })
    }
}

/// One fragment: a triangle of a mesh covering a pixel centre, its attributes there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fragment {
    /// The mesh's [`RasterMesh::id`].
    pub mesh: usize,
    /// World position.
    pub position: DVec3,
    /// World normal, interpolated from the vertices' unit world normals (not renormalized).
    pub normal: DVec3,
    /// UV, if the mesh has them.
    pub uv: Option<DVec2>,
    /// Vertex colour, if the mesh has them.
    pub color: Option<[f64; 4]>,
    /// World tangent (xyz interpolated from the vertices' unit world tangents, not
    /// renormalized; w the handedness, × the sign of the transform's determinant), if the mesh
    /// has them.
    pub tangent: Option<[f64; 4]>,
    /// Whether the triangle faces the camera (counter-clockwise seen from +Z).
    pub front: bool,
    /// Distance from the pixel centre to the nearest edge of the triangle that is an edge of
    /// the surface as seen (not shared with a triangle of the same mesh facing the same way:
    /// a silhouette, a boundary or a fold), pixels; infinite for a triangle without one.
    pub edge_distance: f64,
}

/// A mesh's attributes in world space, as Bevy's vertex stage gives them.
struct WorldMesh {
    positions: Vec<DVec3>,
    normals: Vec<DVec3>,
    /// xyz in world space, w the handedness (`mesh_tangent_local_to_world`).
    tangents: Option<Vec<[f64; 4]>>,
}

impl WorldMesh {
    fn new(m: &RasterMesh) -> Self {
        let normal_matrix = m.transform.matrix3.inverse().transpose();
        // As Bevy's `mesh_tangent_local_to_world`.
        let handedness = m.transform.matrix3.determinant().signum();
        let tangent = |t: &[f64; 4]| {
            let x = (m.transform.matrix3 * DVec3::new(t[0], t[1], t[2])).normalize_or_zero();
            [x.x, x.y, x.z, t[3] * handedness]
        };
        Self {
            positions: m
                .positions
                .iter()
                .map(|&p| m.transform.transform_point3(p))
                .collect(),
            normals: m
                .normals
                .iter()
                .map(|&n| (normal_matrix * n).normalize_or_zero())
                .collect(),
            tangents: m.tangents.as_ref().map(|t| t.iter().map(tangent).collect()),
        }
    }

    /// An edge by its end points' positions (a seam's split vertices are one edge).
    fn edge(&self, i: u32, j: u32) -> EdgeKey {
        let q = |p: DVec3| (p * 1e6).round().as_i64vec3().to_array();
        let (x, y) = (q(self.positions[i as usize]), q(self.positions[j as usize]));
        if x < y { (x, y) } else { (y, x) }
    }

    /// The fragment of triangle (a, b, c) at barycentric `l`.
    fn fragment(&self, m: &RasterMesh, [a, b, c]: [usize; 3], l: [f64; 3]) -> Fragment {
        let lerp3 = |x: DVec3, y: DVec3, z: DVec3| x * l[0] + y * l[1] + z * l[2];
        let lerp4 = |v: &[[f64; 4]]| {
            core::array::from_fn(|k| v[a][k] * l[0] + v[b][k] * l[1] + v[c][k] * l[2])
        };
        let p = &self.positions;
        let n = &self.normals;
        Fragment {
            mesh: m.id,
            position: lerp3(p[a], p[b], p[c]),
            normal: lerp3(n[a], n[b], n[c]),
            uv: m
                .uvs
                .as_ref()
                .map(|uv| uv[a] * l[0] + uv[b] * l[1] + uv[c] * l[2]),
            color: m.colors.as_ref().map(|col| lerp4(col)),
            tangent: self.tangents.as_ref().map(|t| lerp4(t)),
            front: true,
            edge_distance: f64::INFINITY,
        }
    }
}

/// An edge's key: its end points' positions, quantised, in order.
type EdgeKey = ([i64; 3], [i64; 3]);

/// Every fragment of every mesh at every pixel centre of `view`, nearest (largest z) first:
/// `width × height` lists, row-major from the top left.
pub fn rasterize(meshes: &[RasterMesh], view: &OrthoView) -> Vec<Vec<Fragment>> {
    let (w, h) = (view.width as usize, view.height as usize);
    let mut out: Vec<Vec<Fragment>> = vec![Vec::new(); w * h];
    for m in meshes {
        let world = WorldMesh::new(m);
        let screen = |i: u32| view.screen(world.positions[i as usize]);
        let facing: Vec<Option<bool>> = m
            .indices
            .chunks_exact(3)
            .map(|tri| {
                let [sa, sb, sc] = [tri[0], tri[1], tri[2]].map(screen);
                // Signed area on screen (y down): negative for counter-clockwise in world xy.
                let area = (sb - sa).perp_dot(sc - sa);
                (area.abs() >= 1e-12).then_some(area < 0.0)
            })
            .collect();
        // How many triangles of each facing share each edge.
        let mut shared = bevy::platform::collections::HashMap::<EdgeKey, [u32; 2]>::default();
        for (tri, f) in m.indices.chunks_exact(3).zip(&facing) {
            let Some(front) = *f else { continue };
            for (i, j) in [(tri[1], tri[2]), (tri[2], tri[0]), (tri[0], tri[1])] {
                shared.entry(world.edge(i, j)).or_default()[usize::from(front)] += 1;
            }
        }
        for (tri, f) in m.indices.chunks_exact(3).zip(&facing) {
            let Some(front) = *f else { continue };
            let [sa, sb, sc] = [tri[0], tri[1], tri[2]].map(screen);
            let area = (sb - sa).perp_dot(sc - sa);
            let outline = [(tri[1], tri[2]), (tri[2], tri[0]), (tri[0], tri[1])]
                .map(|(i, j)| shared[&world.edge(i, j)][usize::from(front)] < 2);
            let min = sa.min(sb).min(sc).floor().max(DVec2::ZERO);
            let max = sa
                .max(sb)
                .max(sc)
                .ceil()
                .min(DVec2::new(w as f64, h as f64));
            let edges = [(sb, sc), (sc, sa), (sa, sb)];
            let corners = [tri[0], tri[1], tri[2]].map(|i| i as usize);
            for py in min.y as usize..max.y as usize {
                for px in min.x as usize..max.x as usize {
                    let p = DVec2::new(px as f64 + 0.5, py as f64 + 0.5);
                    let l = edges.map(|(e0, e1)| (e1 - e0).perp_dot(p - e0) / area);
                    if l.iter().any(|&x| x < 0.0) {
                        continue;
                    }
                    let edge_distance = edges
                        .iter()
                        .zip(l)
                        .zip(outline)
                        .filter(|(_, on_outline)| *on_outline)
                        .map(|((&(e0, e1), li), _)| li * area.abs() / (e1 - e0).length())
                        .fold(f64::INFINITY, f64::min);
                    out[py * w + px].push(Fragment {
                        front,
                        edge_distance,
                        ..world.fragment(m, corners, l)
                    });
                }
            }
        }
    }
    for list in &mut out {
        list.sort_by(|x, y| y.position.z.total_cmp(&x.position.z));
    }
    out
}
