//! Biharmonic weights on the sphere (Section 3.4, Appendix B): minimise the squared
//! differences of the Jacobians of adjacent triangles, each pair unfolded onto a common plane,
//! subject to the weight vectors being the unit vectors at the keys.
//!
//! For a pair of triangles sharing edge (p, q), unfolding keeps the gradient component along
//! the edge equal (the two share the edge's values), so their Jacobian difference is the jump
//! of the normal derivative across the edge: with s_a, s_b the opposite vertices, h their
//! distances to the edge line and t the parameters of their feet on it,
//!
//! ```text
//! r_e(w) = (w_sa − (1 − t_a) w_p − t_a w_q)/h_a + (w_sb − (1 − t_b) w_p − t_b w_q)/h_b.
//! ```
//!
//! E(w) = Σ_e ω_e r_e(w)² with ω_e = l_e / d_e (edge length over the distance between the two
//! triangles' centroids, d_e = (h_a + h_b)/3) so that E approximates ∫ |∇²w|² at every level;
//! on the regular sphere ω_e is nearly constant, the paper's unweighted sum up to scale.
//!
//! Constraints: each key ω_j lies in a triangle with barycentric coordinates b, so the
//! interpolated weight there is `C w` with C a K × V matrix of 3 entries per row; we need
//! `C W = I` for the V × K weight matrix W. On that affine set `wᵀ(A + σ CᵀC) w` differs from
//! `wᵀ A w` by a constant, and `M = A + σ CᵀC` is positive definite (A's null space is the
//! constants, which C does not annihilate), so the minimiser is
//! `W = M⁻¹ Cᵀ (C M⁻¹ Cᵀ)⁻¹`: one sparse Cholesky factorisation of M (faer), K solves, and a
//! K × K inverse. Exact at the keys (`C W = I`) and summing to one (the constant function is
//! feasible with zero energy) up to round-off.

use std::time::Instant;

use bevy::math::DVec3;
use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, Side};

use super::error::KeyError;
use super::sphere::{KeySphere, Location};

/// Raw (unclamped) biharmonic weights of K keys at every vertex of a sphere.
#[derive(Clone, Debug)]
pub struct BiharmonicWeights {
    /// Number of keys K.
    pub keys: usize,
    /// Row-major V × K weights.
    pub values: Vec<f64>,
    /// Where each key fell on the sphere.
    pub key_locations: Vec<Location>,
    /// Time to assemble and factor M (seconds).
    pub factor_seconds: f64,
    /// Time for the K solves and the K × K system (seconds).
    pub solve_seconds: f64,
}

impl BiharmonicWeights {
    /// Weight row of vertex `v`.
    pub fn row(&self, v: u32) -> &[f64] {
        &self.values[v as usize * self.keys..(v as usize + 1) * self.keys]
    }
}

/// The energy matrix A = Σ_e ω_e r_e r_eᵀ as merged triplets (lower triangle and diagonal).
fn energy_triplets(sphere: &KeySphere) -> Vec<(usize, usize, f64)> {
    let mut edges: bevy::platform::collections::HashMap<(u32, u32), [u32; 2]> =
        bevy::platform::collections::HashMap::default();
    for t in &sphere.triangles {
        for k in 0..3 {
            let (a, b, opposite) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
            let key = (a.min(b), a.max(b));
            edges
                .entry(key)
                .and_modify(|e| e[1] = opposite)
                .or_insert([opposite, u32::MAX]);
        }
    }
    let mut triplets = Vec::with_capacity(edges.len() * 10);
    for (&(p, q), &[sa, sb]) in &edges {
        if sb == u32::MAX {
            continue;
        }
        let (pp, qq) = (sphere.vertex(p), sphere.vertex(q));
        let e = qq - pp;
        let l2 = e.length_squared();
        let foot = |s: u32| {
            let r = sphere.vertex(s) - pp;
            let t = r.dot(e) / l2;
            (t, (r - e * t).length())
        };
        let (ta, ha) = foot(sa);
        let (tb, hb) = foot(sb);
        let weight = l2.sqrt() / ((ha + hb) / 3.0);
        let row = [
            (sa as usize, 1.0 / ha),
            (sb as usize, 1.0 / hb),
            (p as usize, -(1.0 - ta) / ha - (1.0 - tb) / hb),
            (q as usize, -ta / ha - tb / hb),
        ];
        for &(i, ci) in &row {
            for &(j, cj) in &row {
                if i >= j {
                    triplets.push((i, j, weight * ci * cj));
                }
            }
        }
    }
    triplets
}

/// Sorts and sums duplicate entries.
fn merge(mut t: Vec<(usize, usize, f64)>) -> Vec<Triplet<usize, usize, f64>> {
    t.sort_unstable_by_key(|&(i, j, _)| (j, i));
    let mut out: Vec<Triplet<usize, usize, f64>> = Vec::with_capacity(t.len() / 2);
    for (i, j, v) in t {
        match out.last_mut() {
            Some(last) if last.row == i && last.col == j => last.val += v,
            _ => out.push(Triplet::new(i, j, v)),
        }
    }
    out
}

/// Solves for the raw weights of `keys` (unit directions, already checked for spacing) on
/// `sphere`.
pub fn solve(sphere: &KeySphere, keys: &[DVec3]) -> Result<BiharmonicWeights, KeyError> {
    let k = keys.len();
    let v = sphere.vertices.len();
    let locations: Vec<Location> = keys.iter().map(|&d| sphere.locate(d)).collect();
    if k == 1 {
        return Ok(BiharmonicWeights {
            keys: 1,
            values: vec![1.0; v],
            key_locations: locations,
            factor_seconds: 0.0,
            solve_seconds: 0.0,
        });
    }
    let start = Instant::now();
    let mut t = energy_triplets(sphere);
    let diag_mean = t.iter().filter(|e| e.0 == e.1).map(|e| e.2).sum::<f64>() / v as f64;
    let sigma = diag_mean.max(1e-12);
    for loc in &locations {
        for a in 0..3 {
            for b in 0..3 {
                let (i, j) = (loc.vertices[a] as usize, loc.vertices[b] as usize);
                if i >= j {
                    t.push((i, j, sigma * loc.bary[a] * loc.bary[b]));
                }
            }
        }
    }
    let m = SparseColMat::<usize, f64>::try_new_from_triplets(v, v, &merge(t))
        .map_err(|e| KeyError::Solver(format!("assembling the system: {e:?}")))?;
    let llt = m
        .sp_cholesky(Side::Lower)
        .map_err(|e| KeyError::Solver(format!("factoring the system: {e:?}")))?;
    let factor_seconds = start.elapsed().as_secs_f64();
    let start = Instant::now();
    // Y = M⁻¹ Cᵀ, S = C Y, W = Y S⁻¹.
    let mut y = Mat::<f64>::zeros(v, k);
    for (j, loc) in locations.iter().enumerate() {
        for a in 0..3 {
            y[(loc.vertices[a] as usize, j)] += loc.bary[a];
        }
    }
    llt.solve_in_place(y.as_mut());
    let mut s = Mat::<f64>::zeros(k, k);
    for (i, loc) in locations.iter().enumerate() {
        for j in 0..k {
            s[(i, j)] = (0..3)
                .map(|a| loc.bary[a] * y[(loc.vertices[a] as usize, j)])
                .sum();
        }
    }
    let s_llt = s
        .llt(Side::Lower)
        .map_err(|_| KeyError::Solver("the key constraints are degenerate".into()))?;
    // W = Y S⁻¹ ⇔ Wᵀ = S⁻¹ Yᵀ (S symmetric).
    let mut wt = y.transpose().to_owned();
    s_llt.solve_in_place(wt.as_mut());
    let mut values = vec![0.0; v * k];
    for vi in 0..v {
        for j in 0..k {
            values[vi * k + j] = wt[(j, vi)];
        }
    }
    Ok(BiharmonicWeights {
        keys: k,
        values,
        key_locations: locations,
        factor_seconds,
        solve_seconds: start.elapsed().as_secs_f64(),
    })
}
