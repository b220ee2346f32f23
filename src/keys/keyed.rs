//! A BADF with key directions, evaluated in f64: the reference for keyed materials.

use bevy::math::{DQuat, DVec3};

use super::{KeyError, KeyWeights};
use crate::model::{Badf, EvalContext, FrameSpace, KeySource, Keys, axis_weights};

/// Where a drawn object is, for the key sources that read it: its rotation (the `…InObject`
/// sources) and the direction to its proximity target ([`KeySource::Proximity`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KeyObject {
    /// The object's world rotation (local → world).
    pub rotation: DQuat,
    /// World-space vector (any length) from the object's origin to its proximity target, if
    /// it has one.
    pub to_target: Option<DVec3>,
    /// The input of a scalar key axis ([`crate::model::AxisSource`]): the point's distance
    /// from the camera (`Depth`, world units), the clock (`Time`, seconds) or the entity's
    /// [`BadfValue`](super::BadfValue) (`Value`). `None` (or not finite): the axis' first key.
    pub axis: Option<f64>,
}

impl Default for KeyObject {
    fn default() -> Self {
        DQuat::IDENTITY.into()
    }
}

impl From<DQuat> for KeyObject {
    /// An object of `rotation` without a proximity target.
    fn from(rotation: DQuat) -> Self {
        Self {
            rotation,
            to_target: None,
            axis: None,
        }
    }
}

impl KeyObject {
    /// The direction to the target in the object's own space; `None` without a target, or
    /// for one at the object's origin (or not finite).
    pub fn target_in_object(&self) -> Option<DVec3> {
        let d = self.to_target?.try_normalize()?;
        Some(self.rotation.normalize().inverse() * d)
    }
}

/// The direction ω that selects the key weights at one shading point.
///
/// `v` is the world-space view direction (surface → eye; read only by the per-pixel sources),
/// `object` the object's world rotation (local → world; a [`DQuat`] converts) and, for
/// [`KeySource::Proximity`], the vector to its target — without one, ω is +Z (the object's
/// front). The camera's direction is its backward axis, `ctx.world_from_view · +Z`.
pub fn key_direction(
    source: KeySource,
    v: DVec3,
    ctx: &EvalContext,
    object: impl Into<KeyObject>,
) -> DVec3 {
    let object = object.into();
    let object_rotation = object.rotation;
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
        KeySource::Proximity => object.target_in_object().unwrap_or(DVec3::Z),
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

    /// The BADF in effect at key direction `omega`, the axis (if any) at its first key.
    pub fn at(&self, omega: DVec3) -> Badf {
        self.at_axis(omega, None)
    }

    /// The BADF in effect at key direction `omega` and axis input `input` ([`KeyObject::axis`]):
    /// the tensor product of the key directions' and the axis keys' weights ([`Keys::blend`]).
    pub fn at_axis(&self, omega: DVec3, input: Option<f64>) -> Badf {
        let w = self.weights.eval(omega);
        let a = self.axis_weights(input);
        self.keys.blend(&self.badf, &w, &a)
    }

    /// The axis weights w_m(s) at axis input `input` (`[1]` without an axis; the first key for
    /// `None` or a non-finite input).
    pub fn axis_weights(&self, input: Option<f64>) -> Vec<f64> {
        match &self.keys.axis {
            Some(axis) => {
                let s = input.and_then(|x| axis.source.s(x)).unwrap_or(f64::NAN);
                axis_weights(&axis.positions(), s)
            }
            None => vec![1.0],
        }
    }

    /// The reference value at normal `n`, view `v` (world space), for `object` (its rotation,
    /// its proximity target if the keys read one, and the axis input if they have an axis).
    pub fn eval(
        &self,
        n: DVec3,
        v: DVec3,
        ctx: &EvalContext,
        object: impl Into<KeyObject>,
    ) -> [f64; 4] {
        let object = object.into();
        let omega = key_direction(self.keys.source, v, ctx, object);
        self.at_axis(omega, object.axis).eval(n, v, ctx)
    }
}
