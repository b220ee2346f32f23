//! The regularly tessellated sphere of Appendix B: the icosahedron with each face split into an
//! n × n triangle grid (n = 2^level) in the face's plane and projected to the sphere
//! (gnomonic projection). Great-circle edges project to straight lines, so the triangle that
//! holds a direction is found in O(1): the nearest of 20 face centres, then the grid cell.

use bevy::math::DVec3;
use bevy::platform::collections::HashMap;

use crate::model::MAX_KEY_LEVEL;

/// Where a direction falls on the sphere: a triangle and barycentric coordinates in it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Location {
    /// Index into [`KeySphere::triangles`].
    pub triangle: usize,
    /// The triangle's vertices.
    pub vertices: [u32; 3],
    /// Barycentric coordinates (≥ 0, summing to 1) of the direction's gnomonic projection.
    pub bary: [f64; 3],
}

/// A tessellated unit sphere with O(1) point location.
#[derive(Clone, Debug)]
pub struct KeySphere {
    level: u32,
    n: usize,
    /// Unit vertex positions.
    pub vertices: Vec<DVec3>,
    /// Triangles, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
    /// Per icosahedron face, the global vertex index of each grid point.
    grid: Vec<u32>,
}

/// The icosahedron: 12 vertices, 20 counter-clockwise faces.
fn icosahedron() -> ([DVec3; 12], [[usize; 3]; 20]) {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let v = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .map(|(x, y, z)| DVec3::new(x, y, z).normalize());
    let f = [
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    (v, f)
}

/// Identity of a grid point shared between faces: a corner, a point on an edge, or interior.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum PointKey {
    Corner(usize),
    Edge(usize, usize, usize),
    Interior(usize, usize, usize),
}

impl KeySphere {
    /// The sphere at `level` (clamped to [`MAX_KEY_LEVEL`]): n = 2^level, 10·n² + 2 vertices,
    /// 20·n² triangles, edge length ≈ 1.1/n rad.
    pub fn new(level: u32) -> Self {
        let level = level.min(MAX_KEY_LEVEL);
        let n = 1usize << level;
        let (ico, faces) = icosahedron();
        let per_face = (n + 1) * (n + 2) / 2;
        let mut ids: HashMap<PointKey, u32> = HashMap::default();
        let mut vertices = Vec::with_capacity(10 * n * n + 2);
        let mut grid = vec![0u32; 20 * per_face];
        for (f, &[a, b, c]) in faces.iter().enumerate() {
            for i in 0..=n {
                for j in 0..=n - i {
                    let wa = n - i - j;
                    let key = match (wa, i, j) {
                        (_, 0, 0) => PointKey::Corner(a),
                        (0, _, 0) => PointKey::Corner(b),
                        (0, 0, _) => PointKey::Corner(c),
                        (_, _, 0) => edge_key(a, b, i, n),
                        (0, _, _) => edge_key(b, c, j, n),
                        (_, 0, _) => edge_key(a, c, j, n),
                        _ => PointKey::Interior(f, i, j),
                    };
                    let id = *ids.entry(key).or_insert_with(|| {
                        let p = ico[a] * wa as f64 + ico[b] * i as f64 + ico[c] * j as f64;
                        vertices.push(p.normalize());
                        (vertices.len() - 1) as u32
                    });
                    grid[f * per_face + grid_index(n, i, j)] = id;
                }
            }
        }
        let mut sphere = Self {
            level,
            n,
            vertices,
            triangles: Vec::with_capacity(20 * n * n),
            grid,
        };
        for f in 0..20 {
            for i in 0..n {
                for j in 0..n - i {
                    sphere.triangles.push([
                        sphere.grid_vertex(f, i, j),
                        sphere.grid_vertex(f, i + 1, j),
                        sphere.grid_vertex(f, i, j + 1),
                    ]);
                    if i + j + 1 < n {
                        sphere.triangles.push([
                            sphere.grid_vertex(f, i + 1, j),
                            sphere.grid_vertex(f, i + 1, j + 1),
                            sphere.grid_vertex(f, i, j + 1),
                        ]);
                    }
                }
            }
        }
        sphere
    }

    /// The subdivision level.
    pub fn level(&self) -> u32 {
        self.level
    }

    /// Grid subdivisions per icosahedron edge, 2^level.
    pub fn subdivisions(&self) -> usize {
        self.n
    }

    /// The largest angle (rad) between two vertices joined by an edge: the resolution below
    /// which two keys cannot be told apart.
    pub fn max_edge_angle(&self) -> f64 {
        self.triangles
            .iter()
            .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
            .map(|(a, b)| crate::model::angle_between(self.vertex(a), self.vertex(b)))
            .fold(0.0, f64::max)
    }

    /// Per icosahedron face, the global vertex index of each grid point (i, j), row-major in
    /// i with rows of n + 1 − i points: the table `keys.wgsl` locates directions with.
    pub fn grid(&self) -> &[u32] {
        &self.grid
    }

    /// Vertex `i`.
    pub fn vertex(&self, i: u32) -> DVec3 {
        self.vertices[i as usize]
    }

    fn grid_vertex(&self, f: usize, i: usize, j: usize) -> u32 {
        let per_face = (self.n + 1) * (self.n + 2) / 2;
        self.grid[f * per_face + grid_index(self.n, i, j)]
    }

    /// The triangle holding unit direction `dir` and the barycentric coordinates of its
    /// gnomonic projection there: O(1) (20 dot products and one grid lookup).
    pub fn locate(&self, dir: DVec3) -> Location {
        let (ico, faces) = icosahedron();
        let dir = dir.normalize_or(DVec3::Z);
        // The projected faces of a regular icosahedron are the Voronoi cells of their centres.
        let (f, _) = faces
            .iter()
            .enumerate()
            .map(|(f, &[a, b, c])| (f, (ico[a] + ico[b] + ico[c]).dot(dir)))
            .fold((0, f64::MIN), |best, x| if x.1 > best.1 { x } else { best });
        let [a, b, c] = faces[f].map(|k| ico[k]);
        // Ray–plane intersection, then coordinates in the face: P = A + u (B − A) + v (C − A).
        let normal = (b - a).cross(c - a);
        let p = dir * (normal.dot(a) / normal.dot(dir));
        let (e1, e2, r) = (b - a, c - a, p - a);
        let (d11, d12, d22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
        let (r1, r2) = (r.dot(e1), r.dot(e2));
        let det = d11 * d22 - d12 * d12;
        let n = self.n as f64;
        let x = ((d22 * r1 - d12 * r2) / det * n).clamp(0.0, n);
        let y = ((d11 * r2 - d12 * r1) / det * n).clamp(0.0, n - x);
        let i = (x.floor() as usize).min(self.n - 1);
        let j = (y.floor() as usize).min(self.n - 1 - i);
        let (fx, fy) = (x - i as f64, y - j as f64);
        let down = fx + fy > 1.0 && i + j + 1 < self.n;
        let (vertices, bary) = if down {
            (
                [
                    self.grid_vertex(f, i + 1, j),
                    self.grid_vertex(f, i + 1, j + 1),
                    self.grid_vertex(f, i, j + 1),
                ],
                [1.0 - fy, fx + fy - 1.0, 1.0 - fx],
            )
        } else {
            // On the face's outer edge rounding can put fx + fy just above 1.
            let s = (fx + fy).max(1.0);
            let (fx, fy) = (fx / s, fy / s);
            (
                [
                    self.grid_vertex(f, i, j),
                    self.grid_vertex(f, i + 1, j),
                    self.grid_vertex(f, i, j + 1),
                ],
                [1.0 - fx - fy, fx, fy],
            )
        };
        let bary = bary.map(|w| w.max(0.0));
        let sum = bary[0] + bary[1] + bary[2];
        Location {
            triangle: self.triangle_index(f, i, j, down),
            vertices,
            bary: bary.map(|w| w / sum),
        }
    }

    /// Index of the up (`down = false`) or down triangle of grid cell (i, j) of face `f`.
    fn triangle_index(&self, f: usize, i: usize, j: usize, down: bool) -> usize {
        // Per face n² triangles; row i holds n − i up and n − i − 1 down triangles.
        let n = self.n;
        let before_row: usize = (0..i).map(|r| 2 * (n - r) - 1).sum();
        f * n * n + before_row + 2 * j + down as usize
    }
}

fn edge_key(a: usize, b: usize, k: usize, n: usize) -> PointKey {
    if a < b {
        PointKey::Edge(a, b, k)
    } else {
        PointKey::Edge(b, a, n - k)
    }
}

/// Index of grid point (i, j), i + j ≤ n, within one face: rows i hold n + 1 − i points.
fn grid_index(n: usize, i: usize, j: usize) -> usize {
    i * (n + 1) - i * i.saturating_sub(1) / 2 + j
}
