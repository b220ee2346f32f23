//! Key weights w_k(ω) (Eq. 9): the biharmonic solution, interpolated in ω's triangle, clamped
//! to [0, 1] with a smooth step and renormalised (Section 3.4).

use bevy::math::DVec3;

use super::biharmonic::{self, BiharmonicWeights};
use super::error::KeyError;
use super::sphere::KeySphere;
use crate::model::key_directions;

/// The weights of a key set on a sphere of a given level, ready for O(1) evaluation.
#[derive(Clone, Debug)]
pub struct KeyWeights {
    sphere: KeySphere,
    keys: Vec<DVec3>,
    raw: BiharmonicWeights,
}

/// `3x² − 2x³` on x clamped to [0, 1].
pub fn smooth_step(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

impl KeyWeights {
    /// Checks the key directions ([`key_directions`]: 1 ≤ K ≤ `MAX_KEYS`, finite, non-zero,
    /// pairwise farther apart than the sphere's resolution, level ≤ `MAX_KEY_LEVEL`) and solves
    /// for their weights at `level`. Directions need not be unit length.
    pub fn new(keys: &[DVec3], level: u32) -> Result<Self, KeyError> {
        let keys = key_directions(keys, level)?;
        let sphere = KeySphere::new(level);
        let raw = biharmonic::solve(&sphere, &keys)?;
        Ok(Self { sphere, keys, raw })
    }

    /// The unit key directions.
    pub fn keys(&self) -> &[DVec3] {
        &self.keys
    }

    /// The sphere the weights live on.
    pub fn sphere(&self) -> &KeySphere {
        &self.sphere
    }

    /// The raw solution (per-vertex weights and solve timings).
    pub fn raw(&self) -> &BiharmonicWeights {
        &self.raw
    }

    /// Raw biharmonic weights at direction `dir` (linear in its triangle; may leave [0, 1]),
    /// written into `out` (length K). O(1).
    pub fn eval_raw_into(&self, dir: DVec3, out: &mut [f64]) {
        let loc = self.sphere.locate(dir);
        out.fill(0.0);
        for (v, b) in loc.vertices.iter().zip(loc.bary) {
            for (o, w) in out.iter_mut().zip(self.raw.row(*v)) {
                *o += b * w;
            }
        }
    }

    /// The weights w_k(dir): raw weights through the smooth step, renormalised to sum to 1.
    /// Exactly the unit vectors at the keys; each in [0, 1]. O(1).
    pub fn eval_into(&self, dir: DVec3, out: &mut [f64]) {
        self.eval_raw_into(dir, out);
        out.iter_mut().for_each(|w| *w = smooth_step(*w));
        let sum: f64 = out.iter().sum();
        if sum > 0.0 {
            out.iter_mut().for_each(|w| *w /= sum);
        } else {
            // Unreachable for raw weights summing to 1 (one of them is ≥ 1/K); keep defined.
            out.fill(1.0 / out.len() as f64);
        }
    }

    /// [`KeyWeights::eval_into`] into a new vector.
    pub fn eval(&self, dir: DVec3) -> Vec<f64> {
        let mut out = vec![0.0; self.keys.len()];
        self.eval_into(dir, &mut out);
        out
    }

    /// [`KeyWeights::eval_raw_into`] into a new vector.
    pub fn eval_raw(&self, dir: DVec3) -> Vec<f64> {
        let mut out = vec![0.0; self.keys.len()];
        self.eval_raw_into(dir, &mut out);
        out
    }
}
