//! A BADF with key directions, evaluated in f64: the reference for keyed materials.

use bevy::math::{DQuat, DVec3};

use super::{KeyError, KeyWeights};
use crate::model::{Badf, EvalContext, FrameSpace, KeySource, Keys};

/// The direction ω that selects the key weights at one shading point.
///
/// `v` is the world-space view direction (surface → eye; read only by the per-pixel sources),
/// `object_rotation` the object's world rotation (local → world). The camera's direction is
/// its backward axis, `ctx.world_from_view · +Z`.
pub fn key_direction(
    source: KeySource,
    v: DVec3,
    ctx: &EvalContext,
    object_rotation: DQuat,
) -> DVec3 {
    let view = ctx.world_from_view.normalize();
    let v = v.normalize_or(view * DVec3::Z);
    match source {
        KeySource::LightInView => {
            let main = ctx.frame.to_space(DVec3::Z);
            match ctx.frame.space {
                FrameSpace::World => view.inverse() * main,
                FrameSpace::View => main,
            }
        }
        KeySource::ViewInWorld => view * DVec3::Z,
        KeySource::ViewInObject => object_rotation.normalize().inverse() * (view * DVec3::Z),
        KeySource::ViewInWorldPerPixel => v,
        KeySource::ViewInObjectPerPixel => object_rotation.normalize().inverse() * v,
    }
}

/// A BADF, its keys and their solved weights.
#[derive(Clone, Debug)]
pub struct KeyedBadf {
    /// The base BADF.
    pub badf: Badf,
    /// Its keys.
    pub keys: Keys,
    /// Weights of the keys' directions.
    pub weights: KeyWeights,
}

impl KeyedBadf {
    /// Validates `badf` and `keys` ([`crate::model::validate`]) and solves the weights at
    /// `keys.level`.
    pub fn new(badf: Badf, keys: Keys) -> Result<Self, KeyError> {
        crate::model::validate(&badf, &keys)?;
        let weights = KeyWeights::new(&keys.directions(), keys.level)?;
        Ok(Self {
            badf,
            keys,
            weights,
        })
    }

    /// The BADF in effect at key direction `omega`.
    pub fn at(&self, omega: DVec3) -> Badf {
        self.keys.interpolate(&self.badf, &self.weights.eval(omega))
    }

    /// The reference value at normal `n`, view `v` (world space), for an object of rotation
    /// `object_rotation`.
    pub fn eval(&self, n: DVec3, v: DVec3, ctx: &EvalContext, object_rotation: DQuat) -> [f64; 4] {
        let omega = key_direction(self.keys.source, v, ctx, object_rotation);
        self.at(omega).eval(n, v, ctx)
    }
}
