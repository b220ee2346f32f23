//! Key weights w_k(ω) (Eq. 9): the biharmonic solution, interpolated in ω's triangle, clamped
//! to [0, 1] with a smooth step and renormalised (Section 3.4).

use bevy::math::DVec3;

use super::MAX_KEYS;
use super::biharmonic::{self, BiharmonicWeights};
use super::error::KeyError;
use super::sphere::{KeySphere, MAX_EDGE_ANGLE, MAX_LEVEL};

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
    /// Checks the key directions (1 ≤ K ≤ [`MAX_KEYS`], finite, non-zero, pairwise farther
    /// apart than the sphere's edge length) and solves for their weights at `level`
    /// (≤ [`MAX_LEVEL`]). Directions need not be unit length.
    pub fn new(keys: &[DVec3], level: u32) -> Result<Self, KeyError> {
        let keys = check_spacing(keys, level)?;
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

/// [`check_keys`], and that no two keys are closer than the largest edge of the sphere at
/// `level` (which could not tell them apart); returns the unit directions.
pub fn check_spacing(keys: &[DVec3], level: u32) -> Result<Vec<DVec3>, KeyError> {
    if level > MAX_LEVEL {
        return Err(KeyError::Level {
            level,
            max: MAX_LEVEL,
        });
    }
    let keys = check_keys(keys)?;
    let resolution = MAX_EDGE_ANGLE[level as usize];
    for a in 0..keys.len() {
        for b in a + 1..keys.len() {
            let angle = crate::model::angle_between(keys[a], keys[b]);
            if angle < resolution {
                return Err(KeyError::TooClose {
                    a,
                    b,
                    angle_deg: angle.to_degrees(),
                    resolution_deg: resolution.to_degrees(),
                    level,
                });
            }
        }
    }
    Ok(keys)
}

/// Normalizes the key directions, rejecting an empty or too long list and zero, non-finite
/// directions.
pub fn check_keys(keys: &[DVec3]) -> Result<Vec<DVec3>, KeyError> {
    if keys.is_empty() {
        return Err(KeyError::Empty);
    }
    if keys.len() > MAX_KEYS {
        return Err(KeyError::TooMany {
            count: keys.len(),
            max: MAX_KEYS,
        });
    }
    keys.iter()
        .enumerate()
        .map(|(index, d)| {
            let len2 = d.length_squared();
            if len2.is_finite() && len2 > 1e-24 {
                Ok(*d / len2.sqrt())
            } else {
                Err(KeyError::BadDirection {
                    index,
                    x: d.x,
                    y: d.y,
                    z: d.z,
                })
            }
        })
        .collect()
}
