//! A scalar key axis (the follow-up's variation by depth, time and game state, Vanderhaeghe et
//! al., NPAR 2011): keys at positions s_m along one scalar axis, each giving layers values of
//! their own, blended by the weights w_m(s) — combined with the key directions as a tensor
//! product, p(ω, s) = Σ_k Σ_m w_k(ω) w_m(s) p^{k,m} ([`super::Keys::blend`]).
//!
//! Between two neighbouring keys the weights follow the smooth step `3t² − 2t³` of the
//! fraction t of the way from one to the next: C¹ (the derivative is zero at every key, from
//! both sides), never below 0 or above 1, exactly one key's values at each key, at most two keys
//! non-zero anywhere (two table reads per fragment for `Depth`), and no overshoot or ringing
//! (a convex combination of two neighbours). The price is an ease-in and ease-out at every key:
//! a value moves fastest halfway between keys. A monotone cubic (Fritsch–Carlson) would keep
//! the speed through a key but needs every key's neighbours per parameter, not one pair of
//! weights shared by all of them. Outside the first and last key, the end key's values hold.

use bevy::reflect::Reflect;
use serde::{Deserialize, Serialize};

use super::badf::Badf;
use super::error::{BadfError, ErrorKind, Range, Unit, check};
use super::keys::{Keys, LayerKey, MAX_KEYS, check_key_layers};
use super::layer::Layer;

/// The most keys on a scalar axis (with `Depth`, also the most key directions × axis keys:
/// the GPU key table's size).
pub const MAX_AXIS_KEYS: usize = MAX_KEYS;

/// The largest view distance, time period or depth range an axis takes (world units or
/// seconds).
pub const MAX_AXIS_EXTENT: f64 = 1e9;

/// The largest magnitude of a `Value` axis key's position.
pub const MAX_AXIS_VALUE: f64 = 1e9;

/// What the scalar s of a key axis is read from, and how it is mapped.
#[derive(Clone, Copy, Debug, PartialEq, Reflect, Serialize, Deserialize)]
pub enum AxisSource {
    /// The fragment's distance d from the camera (world units), per pixel, mapped to
    /// s = log(d / near) / log(far / near) clamped to [0, 1] (X-Toon's depth axis, Barla et al.
    /// 2006): s = 0 at `near` and closer, 1 at `far` and beyond. Keys lie in [0, 1].
    Depth {
        /// Distance where s = 0, world units, `(0, 1e9]`.
        near: f64,
        /// Distance where s = 1, world units, `(near, 1e9]`.
        far: f64,
    },
    /// Seconds of Bevy's `Time` (virtual time, as systems in `Update` see it; 0 s in an app
    /// without Bevy's `TimePlugin`), per frame and draw: s = t, or t modulo `period` when one
    /// is given (a loop). Keys are seconds.
    Time {
        /// Loop length in seconds, `(0, 1e9]`; `None`: s = t, the last key holding after it.
        #[serde(default)]
        period: Option<f64>,
    },
    /// The entity's [`BadfValue`](crate::keys::BadfValue) (a number the game sets: health,
    /// wetness, a selection glow), per draw: s is the value. Keys are values, `[−1e9, 1e9]`.
    /// An entity without the component (or with a value that is not finite) takes the first
    /// key's position, with one warning.
    Value,
}

impl AxisSource {
    /// Whether s varies per pixel (`Depth`; the others are constant over a draw).
    pub fn per_pixel(self) -> bool {
        matches!(self, Self::Depth { .. })
    }

    /// The shader's code of the source (0 is "no axis").
    pub fn code(self) -> u32 {
        match self {
            Self::Depth { .. } => 1,
            Self::Time { .. } => 2,
            Self::Value => 3,
        }
    }

    /// The source's name, as presets write it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Depth { .. } => "Depth",
            Self::Time { .. } => "Time",
            Self::Value => "Value",
        }
    }

    /// The range key positions lie in.
    fn key_range(self) -> Range {
        match self {
            Self::Depth { .. } => Range::new(0.0, 1.0, Unit::Number),
            Self::Time { period: Some(p) } => Range::new(0.0, p, Unit::Number),
            Self::Time { period: None } => Range::new(0.0, MAX_AXIS_EXTENT, Unit::Number),
            Self::Value => Range::new(-MAX_AXIS_VALUE, MAX_AXIS_VALUE, Unit::Number),
        }
    }

    /// s for the axis input `x`: the view distance (`Depth`, world units), the clock (`Time`,
    /// seconds) or the entity's value (`Value`). A non-finite input gives `None`.
    pub fn s(self, x: f64) -> Option<f64> {
        if !x.is_finite() {
            return None;
        }
        Some(match self {
            Self::Depth { near, far } => {
                ((x.max(1e-30) / near).ln() / (far / near).ln()).clamp(0.0, 1.0)
            }
            Self::Time { period: Some(p) } => x.rem_euclid(p),
            Self::Time { period: None } | Self::Value => x,
        })
    }
}

/// One key on a scalar axis: its position s_m and the layers' values there.
#[derive(Clone, Debug, PartialEq, Reflect, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisKey {
    /// The key's position s_m, in the axis' unit ([`AxisSource`]).
    pub at: f64,
    /// Values per layer, in layer order; what a key leaves out takes the value of the key
    /// direction it is combined with (the layer's base value without key directions).
    #[serde(default)]
    pub layers: Vec<LayerKey>,
}

impl AxisKey {
    /// Layer `index` at this key over `under` (the layer at a key direction, or the base).
    pub fn layer(&self, index: usize, under: &Layer) -> Layer {
        match self.layers.get(index) {
            Some(k) => k.apply(under),
            None => under.clone(),
        }
    }
}

/// Keys along one scalar axis.
#[derive(Clone, Debug, PartialEq, Reflect, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KeyAxis {
    /// Where s comes from.
    pub source: AxisSource,
    /// The keys, 1 ..= [`MAX_AXIS_KEYS`], in strictly increasing order of `at`.
    pub keys: Vec<AxisKey>,
}

impl KeyAxis {
    /// Checks the source's parameters and the keys' count, positions and order; paths
    /// `axis.source.near`, `axis.keys[2].at`, …. The keys' layer values are checked by
    /// [`super::Keys::validate`].
    pub fn validate(&self) -> Result<(), BadfError> {
        match self.source {
            AxisSource::Depth { near, far } => {
                check(
                    "axis.source.near",
                    near,
                    Range::open_min(0.0, MAX_AXIS_EXTENT, Unit::Number),
                )?;
                check(
                    "axis.source.far",
                    far,
                    Range {
                        min_field: Some("near"),
                        min_open: true,
                        ..Range::new(near, MAX_AXIS_EXTENT, Unit::Number)
                    },
                )?;
            }
            AxisSource::Time { period: Some(p) } => check(
                "axis.source.period",
                p,
                Range::open_min(0.0, MAX_AXIS_EXTENT, Unit::Number),
            )?,
            AxisSource::Time { period: None } | AxisSource::Value => {}
        }
        if self.keys.is_empty() {
            return Err(BadfError::new("axis.keys", ErrorKind::NoAxisKeys));
        }
        if self.keys.len() > MAX_AXIS_KEYS {
            return Err(BadfError::new(
                "axis.keys",
                ErrorKind::TooMany {
                    what: "axis keys",
                    count: self.keys.len(),
                    max: MAX_AXIS_KEYS,
                },
            ));
        }
        let range = self.source.key_range();
        for (m, key) in self.keys.iter().enumerate() {
            let path = format!("axis.keys[{m}].at");
            check(&path, key.at, range)?;
            if m > 0 {
                let before = self.keys[m - 1].at;
                let after = Range {
                    min_field: Some("the previous key's at"),
                    min_open: true,
                    ..Range::new(before, range.max, Unit::Number)
                };
                check(&path, key.at, after)?;
            }
        }
        Ok(())
    }

    /// The keys' positions.
    pub fn positions(&self) -> Vec<f64> {
        self.keys.iter().map(|k| k.at).collect()
    }

    /// The weights w_m(s), one per key: the smooth step between the two keys around s (see the
    /// module docs), the end key's alone outside them. Sums to 1; at most two are non-zero.
    /// A non-finite s takes the first key.
    pub fn weights(&self, s: f64) -> Vec<f64> {
        axis_weights(&self.positions(), s)
    }
}

/// [`KeyAxis::weights`] for keys at `positions` (increasing; empty gives no weights).
pub fn axis_weights(positions: &[f64], s: f64) -> Vec<f64> {
    let mut w = vec![0.0; positions.len()];
    let (Some(&first), Some(&last)) = (positions.first(), positions.last()) else {
        return w;
    };
    if !s.is_finite() || s <= first {
        w[0] = 1.0;
        return w;
    }
    if s >= last {
        w[positions.len() - 1] = 1.0;
        return w;
    }
    let m = positions.partition_point(|&p| p <= s).max(1) - 1;
    let x = ((s - positions[m]) / (positions[m + 1] - positions[m])).clamp(0.0, 1.0);
    let t = x * x * (3.0 - 2.0 * x);
    w[m] = 1.0 - t;
    w[m + 1] = t;
    w
}

impl Keys {
    /// Checks the axis (its source, positions and order, [`KeyAxis::validate`]), its keys'
    /// layer values (paths `axis.keys[m].layers[i].cut_off`), that it combines with the key
    /// directions (a `Depth` axis with at most [`MAX_KEYS`] entries in their tensor product; a
    /// `Time` or `Value` axis with a per-draw key source or none), and every entry of the
    /// product.
    pub(super) fn validate_axis(&self, axis: &KeyAxis, badf: &Badf) -> Result<(), BadfError> {
        axis.validate()?;
        let directional = !self.keys.is_empty();
        match axis.source {
            AxisSource::Depth { .. } if self.grid_len() > MAX_KEYS => {
                return Err(BadfError::new(
                    "axis.keys",
                    ErrorKind::TooMany {
                        what: "key directions × Depth axis keys",
                        count: self.grid_len(),
                        max: MAX_KEYS,
                    },
                ));
            }
            AxisSource::Time { .. } | AxisSource::Value
                if directional && self.source.per_pixel() =>
            {
                return Err(BadfError::new(
                    "axis.source",
                    ErrorKind::Unsupported(
                        "a Time or Value axis combines with per-draw key directions or none; \
                         this key source is per pixel",
                    ),
                ));
            }
            _ => {}
        }
        for (m, key) in axis.keys.iter().enumerate() {
            let path = format!("axis.keys[{m}]");
            for k in 0..self.keys.len().max(1) {
                check_key_layers(&path, &key.layers, badf, |i, base| {
                    self.grid_layer(k, m, i, base)
                })?;
            }
        }
        Ok(())
    }
}
