//! The precomputed inverses ([`InverseTable`]) of the tonemappers without a closed form:
//! Bevy's LUT-based ones (TonyMcMapface, AgX, BlenderFilmic), solved against Bevy's own LUTs,
//! and SomewhatBoringDisplayTransform.

use bevy::core_pipeline::tonemapping::Tonemapping;
use bevy::math::DVec3;

use super::inverse::{CLIP_STEPS, cube_samples};
use super::refine::refine;
use super::tonemap::{
    AGX_EV_RANGE, FILMIC_EV_RANGE, Lut3d, ToneLuts, encode_srgb, luminance, tonemap, trilinear,
};
use crate::model::{linear_to_srgb, srgb_to_linear};

/// Grid points per axis of an [`InverseTable`] (over the sRGB-encoded display cube).
pub const TABLE_SIZE: usize = 33;

/// The tonemappers an [`InverseTable`] serves, in slab order.
pub const TABLE_TONEMAPPERS: [Tonemapping; 4] = [
    Tonemapping::TonyMcMapface,
    Tonemapping::AgX,
    Tonemapping::BlenderFilmic,
    Tonemapping::SomewhatBoringDisplayTransform,
];

/// The edge of the forward LUT reserved for each LUT tonemapper's slab in the inverse
/// texture, in [`TABLE_TONEMAPPERS`] order: Bevy 0.19's own LUTs (TonyMcMapface 48³, AgX 32³,
/// BlenderFilmic 64³). A larger LUT is not stored, and its table is not refined.
pub const FORWARD_LUT_SIZES: [usize; 3] = [48, 32, 64];

/// `t`'s slab in the inverse table texture, if `t` is inverted by table.
pub(crate) fn table_slab(t: Tonemapping) -> Option<usize> {
    TABLE_TONEMAPPERS.iter().position(|x| *x == t)
}

/// How a table stores a stimulus x ≥ 0 in `[0, 1]`, per channel: what the tonemapper's LUT is
/// indexed by, so that the stored value interpolates well.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Encoding {
    /// e = x / (1 + x) (TonyMcMapface's own LUT coordinate; SomewhatBoringDisplayTransform).
    Rational,
    /// e = (log2(x / 0.18) − min_ev) / (max_ev − min_ev) (AgX −10..6.5, Filmic −11..12).
    Log2 {
        /// Darkest stop, EV from mid grey.
        min_ev: f64,
        /// Brightest stop, EV from mid grey.
        max_ev: f64,
    },
}

/// The largest e a [`Encoding::Rational`] table stores (x ≤ 999).
pub(crate) const MAX_RATIONAL: f64 = 0.999;

impl Encoding {
    /// The encoding `t`'s table uses.
    pub fn of(t: Tonemapping) -> Self {
        match t {
            Tonemapping::AgX => Self::Log2 {
                min_ev: AGX_EV_RANGE.0,
                max_ev: AGX_EV_RANGE.1,
            },
            Tonemapping::BlenderFilmic => Self::Log2 {
                min_ev: FILMIC_EV_RANGE.0,
                max_ev: FILMIC_EV_RANGE.1,
            },
            _ => Self::Rational,
        }
    }

    /// x from e (`[0, 1]`, clamped).
    pub fn decode(self, e: DVec3) -> DVec3 {
        match self {
            Self::Rational => {
                let e = e.clamp(DVec3::ZERO, DVec3::splat(MAX_RATIONAL));
                e / (1.0 - e)
            }
            Self::Log2 { min_ev, max_ev } => {
                let e = e.clamp(DVec3::ZERO, DVec3::ONE);
                DVec3::from(
                    (e * (max_ev - min_ev) + min_ev)
                        .to_array()
                        .map(|s| 0.18 * s.exp2()),
                )
            }
        }
    }
}

/// The stored inverse of one table tonemapper: for each point g of a [`TABLE_SIZE`]³ grid
/// over the sRGB-encoded display cube, the encoded stimulus e ([`Encoding`]) whose displayed
/// colour is g (least squares in sRGB units, as the 8-bit target stores it), or, where the
/// tonemapper cannot show g, the most saturated colour between g and its grey it can show.
#[derive(Clone, Debug, PartialEq)]
pub struct InverseTable {
    /// The tonemapper.
    pub tonemapping: Tonemapping,
    /// `TABLE_SIZE`³ encoded stimuli, red fastest.
    pub e: Vec<[f32; 3]>,
    /// The largest distance, in 1/255 sRGB units (largest channel), between a grid point and
    /// what its stored stimulus displays: how far the tonemapper falls short of the cube.
    pub max_residual: f64,
    /// The grid point (sRGB-encoded) where that is.
    pub worst: DVec3,
    /// The forward tonemapper's LUT the table was solved against (`None` for
    /// SomewhatBoringDisplayTransform, which has none), which [`InverseTable::invert`] refines
    /// against ([`refine`]).
    pub forward: Option<Lut3d>,
}

fn displayed_srgb(t: Tonemapping, x: DVec3, luts: &ToneLuts) -> Option<DVec3> {
    Some(encode_srgb(tonemap(t, x, luts)?))
}

/// The displayed luminance (sRGB-encoded) of the grey stimulus e·(1, 1, 1).
fn shown_grey(t: Tonemapping, enc: Encoding, e: f64, luts: &ToneLuts) -> f64 {
    let y = tonemap(t, enc.decode(DVec3::splat(e)), luts).unwrap_or(DVec3::ZERO);
    linear_to_srgb(luminance(y.clamp(DVec3::ZERO, DVec3::ONE)))
}

/// The weight of the stimulus in [`solve`]'s cost: among stimuli that show the same colour
/// (a tonemapper's flat white, for one) the dimmest is kept, so that the stored inverse is
/// continuous where the tonemapper is flat; small enough to move a shown colour by < 0.01/255.
const DIMMEST_WEIGHT: f64 = 1e-5;

/// Solves `displayed_srgb(decode(e)) ≈ g` for e in `[0, 1]³` from `start`: damped
/// Gauss–Newton on the box (numerical Jacobian), least squares in sRGB units plus
/// [`DIMMEST_WEIGHT`]² |e|².
fn solve(t: Tonemapping, enc: Encoding, g: DVec3, start: DVec3, luts: &ToneLuts) -> DVec3 {
    let f = |e: DVec3| displayed_srgb(t, enc.decode(e), luts).unwrap_or(DVec3::ZERO) - g;
    let mu = DIMMEST_WEIGHT * DIMMEST_WEIGHT;
    let cost = |r: DVec3, e: DVec3| r.length_squared() + mu * e.length_squared();
    let mut e = start;
    let mut r = f(e);
    let mut lambda = 1e-6;
    for _ in 0..25 {
        let h = 1e-5;
        let cols: [DVec3; 3] = core::array::from_fn(|k| {
            let mut d = DVec3::ZERO;
            d[k] = h;
            let (lo, hi) = ((e - d).max(DVec3::ZERO), (e + d).min(DVec3::ONE));
            (f(hi) - f(lo)) / (hi[k] - lo[k]).max(1e-12)
        });
        let j = bevy::math::DMat3::from_cols(cols[0], cols[1], cols[2]);
        let jt = j.transpose();
        let gradient = jt * r + mu * e;
        let mut improved = false;
        for _ in 0..6 {
            let a = jt * j + bevy::math::DMat3::from_diagonal(DVec3::splat(mu + lambda));
            let next = (e - a.inverse() * gradient).clamp(DVec3::ZERO, DVec3::ONE);
            let rn = f(next);
            if cost(rn, next) < cost(r, e) {
                let moved = (next - e).abs().max_element();
                e = next;
                r = rn;
                lambda = (lambda * 0.3).max(1e-9);
                improved = moved > 1e-7;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    e
}

/// For each grid level g (sRGB-encoded), the grey stimulus e·(1, 1, 1) whose displayed
/// luminance is g: bisection along the grey axis, where every tonemapper is monotone.
fn grey_levels(t: Tonemapping, enc: Encoding, luts: &ToneLuts) -> Vec<f64> {
    let n = TABLE_SIZE;
    (0..n)
        .map(|i| {
            let g = i as f64 / (n - 1) as f64;
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..50 {
                let mid = 0.5 * (lo + hi);
                if shown_grey(t, enc, mid, luts) < g {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        })
        .collect()
}

/// A solve whose displayed colour is within this of its target (1/255) reached it.
const REACHED: f64 = 0.05;

/// For a colour g (sRGB-encoded) the tonemapper cannot show: the most saturated colour it can
/// show between g and the grey of g's luminance (lowered to the brightest grey it shows), and
/// its stimulus, with the distance from g (1/255). Clipping towards grey keeps the hue and
/// makes the stored inverse continuous across the edge of the tonemapper's range, so that it
/// interpolates there.
fn clip_chroma(
    t: Tonemapping,
    enc: Encoding,
    g: DVec3,
    grey: &[f64],
    luts: &ToneLuts,
) -> (DVec3, f64) {
    let brightest = shown_grey(t, enc, *grey.last().expect("grid levels"), luts);
    let l = linear_to_srgb(luminance(DVec3::from(g.to_array().map(srgb_to_linear)))).min(brightest);
    let base = DVec3::splat(l);
    let start = DVec3::splat(grey[((l * (TABLE_SIZE - 1) as f64).round()) as usize]);
    let mut e = solve(t, enc, base, start, luts);
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..CLIP_STEPS {
        let mid = 0.5 * (lo + hi);
        let target = base + (g - base) * mid;
        let candidate = solve(t, enc, target, e, luts);
        if residual(t, enc, target, candidate, luts) <= REACHED {
            lo = mid;
            e = candidate;
        } else {
            hi = mid;
        }
    }
    (e, residual(t, enc, g, e, luts))
}

impl InverseTable {
    /// Builds `t`'s table against Bevy's tonemapper as [`tonemap`] models it (LUTs from
    /// `luts`); `None` when `t` is not a table tonemapper or its LUT is missing. Each grid
    /// point is solved from two starts — the neighbour solved before it, and each channel's
    /// grey level — and keeps the nearer result.
    pub fn build(t: Tonemapping, luts: &ToneLuts) -> Option<Self> {
        table_slab(t)?;
        tonemap(t, DVec3::ZERO, luts)?;
        let enc = Encoding::of(t);
        let n = TABLE_SIZE;
        let grey = grey_levels(t, enc, luts);
        let mut e = vec![DVec3::ZERO; n * n * n];
        let grid = |i: usize| i as f64 / (n - 1) as f64;
        let mut max_residual: f64 = 0.0;
        let mut worst = DVec3::ZERO;
        for z in 0..n {
            for y in 0..n {
                for x in 0..n {
                    let g = DVec3::new(grid(x), grid(y), grid(z));
                    let neighbour = if x > 0 {
                        e[(z * n + y) * n + x - 1]
                    } else if y > 0 {
                        e[(z * n + y - 1) * n]
                    } else if z > 0 {
                        e[((z - 1) * n) * n]
                    } else {
                        DVec3::ZERO
                    };
                    let per_channel = DVec3::new(grey[x], grey[y], grey[z]);
                    let (mut best, mut r) = [per_channel, neighbour]
                        .iter()
                        .map(|&s| {
                            let e = solve(t, enc, g, s, luts);
                            (e, residual(t, enc, g, e, luts))
                        })
                        .min_by(|a, b| a.1.total_cmp(&b.1))
                        .expect("two starts");
                    if r > REACHED {
                        (best, r) = clip_chroma(t, enc, g, &grey, luts);
                    }
                    if r > max_residual {
                        max_residual = r;
                        worst = g;
                    }
                    e[(z * n + y) * n + x] = best;
                }
            }
        }
        Some(Self {
            tonemapping: t,
            e: e.iter().map(|v| v.as_vec3().to_array()).collect(),
            max_residual,
            worst,
            forward: luts.for_tonemapper(t).cloned().filter(|lut| {
                let slab = table_slab(t).expect("a table tonemapper");
                FORWARD_LUT_SIZES.get(slab).is_some_and(|&n| lut.size <= n)
            }),
        })
    }

    /// The stored e at display g (sRGB-encoded, clamped to `[0, 1]³`), trilinear between the
    /// grid points as the shader interpolates (in f32 storage).
    pub fn sample(&self, g: DVec3) -> DVec3 {
        trilinear(TABLE_SIZE, &self.e, g)
    }

    /// The encoded stimulus that shows g (sRGB-encoded, clamped to `[0, 1]³`): the table's
    /// value, refined against the forward tonemapper ([`refine`]).
    pub fn encoded_inverse(&self, g: DVec3) -> DVec3 {
        let g = g.clamp(DVec3::ZERO, DVec3::ONE);
        let e = self.sample(g);
        if !self.refines() {
            return e;
        }
        refine(self.tonemapping, g, e, self.forward.as_ref())
    }

    /// Whether the table is refined: SomewhatBoringDisplayTransform always (its forward is in
    /// closed form), a LUT tonemapper when its LUT is stored ([`FORWARD_LUT_SIZES`]).
    pub fn refines(&self) -> bool {
        self.forward.is_some() || self.tonemapping == Tonemapping::SomewhatBoringDisplayTransform
    }

    /// How well the table inverts inside the tonemapper's range: over `samples` colours of the
    /// sRGB cube (a fixed pseudo-random sequence) that the tonemapper can show — an exact
    /// solve reaches them within 0.05/255 — the largest error (1/255, sRGB-encoded, largest
    /// channel) of what the refined stimulus ([`InverseTable::encoded_inverse`]) shows, and of
    /// what the table's value alone shows.
    pub(crate) fn interpolation_error(&self, luts: &ToneLuts, samples: usize) -> InsideError {
        let t = self.tonemapping;
        let enc = Encoding::of(t);
        let mut out = InsideError::default();
        for g in cube_samples(samples) {
            let e = self.sample(g);
            if residual(t, enc, g, solve(t, enc, g, e, luts), luts) > REACHED {
                continue;
            }
            out.table = out.table.max(residual(t, enc, g, e, luts));
            out.refined = out
                .refined
                .max(residual(t, enc, g, self.encoded_inverse(g), luts));
        }
        out
    }

    /// The stimulus for display value `y` (linear): [`InverseTable::encoded_inverse`] at
    /// sRGB(y), decoded.
    pub(crate) fn invert(&self, y: DVec3) -> DVec3 {
        let g = DVec3::from(
            y.clamp(DVec3::ZERO, DVec3::ONE)
                .to_array()
                .map(linear_to_srgb),
        );
        Encoding::of(self.tonemapping).decode(self.encoded_inverse(g))
    }
}

/// [`InverseTable::interpolation_error`]: the largest errors inside the tonemapper's range
/// (1/255, sRGB-encoded, largest channel).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct InsideError {
    /// What the authored output shows: the table's value refined.
    pub refined: f64,
    /// The table's value alone (trilinear between its grid points).
    pub table: f64,
}

fn residual(t: Tonemapping, enc: Encoding, g: DVec3, e: DVec3, luts: &ToneLuts) -> f64 {
    let d = displayed_srgb(t, enc.decode(e), luts).unwrap_or(DVec3::ZERO) - g;
    d.abs().max_element() * 255.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_boring_transform_table_reaches_its_range_and_says_where_not() {
        let luts = ToneLuts::default();
        let t = InverseTable::build(Tonemapping::SomewhatBoringDisplayTransform, &luts).unwrap();
        // Its white is 0.97 (grey stimuli are scaled by 0.97 after the curve): sRGB white is
        // that far out of reach, and the table's shortfall is at least that.
        let white = (1.0 - linear_to_srgb(0.97)) * 255.0;
        let x = t.invert(DVec3::ONE);
        let back = tonemap(Tonemapping::SomewhatBoringDisplayTransform, x, &luts).unwrap();
        let err = (encode_srgb(back) - DVec3::ONE).abs().max_element() * 255.0;
        assert!(
            (err - white).abs() < 0.1,
            "white is {err}/255 off, not {white}"
        );
        assert!(t.max_residual >= white, "{}", t.max_residual);
        let grey = DVec3::splat(srgb_to_linear(0.5));
        let x = t.invert(grey);
        let back = tonemap(Tonemapping::SomewhatBoringDisplayTransform, x, &luts).unwrap();
        let err = (encode_srgb(back) - DVec3::splat(0.5)).abs().max_element() * 255.0;
        assert!(err < 0.5, "mid grey comes back {err}/255 off");
    }
}
