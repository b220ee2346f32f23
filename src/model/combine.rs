//! How the lights of a per-light layer combine at a point ([`LightCombine`]): added (the
//! default), the largest change, or the dominant light alone. `docs/lights.md` shows each.

use bevy::reflect::Reflect;
use serde::{Deserialize, Serialize};

/// How the lights of a per-light layer
/// ([`LightSource::per_light`](super::LightSource::per_light)) make one result at a point,
/// from C (the colour below the layer) and C_j (what the layer gives over C lit by light j
/// alone), over the lights that hold the point. With no such light every mode leaves
/// C as it is; with one, every mode gives C_j.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Reflect, Serialize, Deserialize)]
#[repr(u32)]
pub enum LightCombine {
    /// The changes added, `C' = clamp(C + Σ_j (C_j − C), 0, 1)`: each light adds its own band
    /// (the default, and the only mode before it could be chosen).
    #[default]
    Sum,
    /// Per channel, the largest change any one light makes, `C' = C + Δ` with Δ the
    /// `C_j − C` of largest magnitude (the larger one where two are equally large):
    /// overlapping lights give one band, not one each. For a layer that brightens it is the
    /// brightest light's contribution (lilToon's "lighten").
    Max,
    /// The layer applied once, for the light that gives the point the largest illuminance E
    /// (Bevy's falloff and cone, before shadows): a single-light look that follows the
    /// nearest or strongest light. Where two lights give exactly the same E, either one.
    Dominant,
}

impl LightCombine {
    /// Every mode, in code order.
    pub const ALL: [LightCombine; 3] = [Self::Sum, Self::Max, Self::Dominant];

    /// The shader's code of the mode (bits 8–9 of the layer's scene flags).
    pub const fn code(self) -> u32 {
        self as u32
    }

    /// The mode in words, as the editor lists it.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Sum => "Sum",
            Self::Max => "Max",
            Self::Dominant => "Dominant",
        }
    }

    /// The result at a point from `c` and the lights' `(C_j, E_j)` (what the layer gives over
    /// `c` lit by light j alone, and the illuminance j gives the point, lux), over the lights
    /// that hold the point.
    pub fn combine(self, c: [f64; 4], lit: impl IntoIterator<Item = ([f64; 4], f64)>) -> [f64; 4] {
        match self {
            Self::Sum => {
                let mut out = c;
                for (cj, _) in lit {
                    (0..4).for_each(|k| out[k] += cj[k] - c[k]);
                }
                out.map(|x| x.clamp(0.0, 1.0))
            }
            Self::Max => {
                let mut delta = [0.0f64; 4];
                for (cj, _) in lit {
                    for k in 0..4 {
                        let d = cj[k] - c[k];
                        if d.abs() > delta[k].abs() || (d.abs() == delta[k].abs() && d > delta[k]) {
                            delta[k] = d;
                        }
                    }
                }
                core::array::from_fn(|k| (c[k] + delta[k]).clamp(0.0, 1.0))
            }
            Self::Dominant => {
                let mut best: Option<([f64; 4], f64)> = None;
                for (cj, e) in lit {
                    if best.is_none_or(|(_, b)| e > b) {
                        best = Some((cj, e));
                    }
                }
                best.map_or(c, |(cj, _)| cj)
            }
        }
    }
}
