//! The inverse of Bevy's display transform, as the authored output applies it (the f64 mirror
//! of `shaders/output.wgsl`): for a colour C the artist picked (display-referred, linear), the
//! stimulus x a material must write so that the camera shows C. Analytic where the
//! tonemapper has an inverse in closed form (None, Reinhard, ReinhardLuminance, AcesFitted,
//! KhronosPbrNeutral); a precomputed table ([`InverseTable`]) for the LUT-based ones and
//! SomewhatBoringDisplayTransform. Colours a tonemapper cannot show (brighter or more
//! saturated than its output range) are clipped towards the grey of their luminance first.

use bevy::core_pipeline::tonemapping::Tonemapping;
use bevy::math::DVec3;

use super::tonemap::{
    ACES_IN, ACES_OUT, DisplayTransform, PBR_NEUTRAL_DESATURATION, PBR_NEUTRAL_START, ToneLuts,
    aces_fit, luminance, tonemap,
};
use crate::model::{linear_to_srgb, srgb_to_linear};

/// The brightest display value (linear) an analytic inverse is asked for: Reinhard-like
/// curves reach 1 only at infinity; 0.999 (sRGB 254.9/255) needs a stimulus of ~10³, which
/// an `Rgba16Float` target holds.
pub const MAX_DISPLAY: f64 = 0.999;

/// Grid points per axis of an [`InverseTable`] (over the sRGB-encoded display cube).
pub const TABLE_SIZE: usize = 33;

/// The tonemappers an [`InverseTable`] serves, in slab order.
pub const TABLE_TONEMAPPERS: [Tonemapping; 4] = [
    Tonemapping::TonyMcMapface,
    Tonemapping::AgX,
    Tonemapping::BlenderFilmic,
    Tonemapping::SomewhatBoringDisplayTransform,
];

/// `t`'s slab in the inverse table texture, if `t` is inverted by table.
pub fn table_slab(t: Tonemapping) -> Option<usize> {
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
pub const MAX_RATIONAL: f64 = 0.999;

impl Encoding {
    /// The encoding `t`'s table uses.
    pub fn of(t: Tonemapping) -> Self {
        match t {
            Tonemapping::AgX => Self::Log2 {
                min_ev: -10.0,
                max_ev: 6.5,
            },
            Tonemapping::BlenderFilmic => Self::Log2 {
                min_ev: -11.0,
                max_ev: 12.0,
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

fn rows(m: [[f64; 3]; 3], c: DVec3) -> DVec3 {
    DVec3::new(
        DVec3::from(m[0]).dot(c),
        DVec3::from(m[1]).dot(c),
        DVec3::from(m[2]).dot(c),
    )
}

/// The inverse of a 3×3 matrix given as rows (as rows).
pub(crate) fn inverse_rows(m: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let inv = bevy::math::DMat3::from_cols_array_2d(&m)
        .transpose()
        .inverse();
    inv.transpose().to_cols_array_2d()
}

/// The positive root v of `aces_fit(v) = f` (f below the fit's asymptote 1/0.983729).
fn aces_fit_inverse(f: f64) -> f64 {
    let f = f.clamp(aces_fit(0.0), 0.9999 / 0.983_729);
    let a = 1.0 - 0.983_729 * f;
    let b = 0.024_578_6 - 0.432_951 * f;
    let c = -(0.000_090_537 + 0.238_081 * f);
    (-b + (b * b - 4.0 * a * c).sqrt()) / (2.0 * a)
}

fn pbr_neutral_inverse(y: DVec3) -> DVec3 {
    let y = y.clamp(DVec3::ZERO, DVec3::splat(MAX_DISPLAY));
    let m = y.max_element();
    let p = if m < PBR_NEUTRAL_START {
        y
    } else {
        let d = 1.0 - PBR_NEUTRAL_START;
        let max = d * d / (1.0 - m) - d + PBR_NEUTRAL_START;
        let g = 1.0 - 1.0 / (PBR_NEUTRAL_DESATURATION * (max - m) + 1.0);
        (y - m * g) / (1.0 - g) * (max / m)
    };
    // The toe: min(c) = x, min(p) = x − f(x) = 6.25 x² below 0.04.
    let q = p.min_element().max(0.0);
    let offset = if q < 0.04 {
        let x = (q / 6.25).sqrt();
        x - 6.25 * x * x
    } else {
        0.04
    };
    (p + offset).max(DVec3::ZERO)
}

/// How close (1/255, sRGB-encoded, largest channel) a closed-form inverse must come back to
/// count as reaching its colour; beyond, the colour is clipped towards grey.
pub const CLIP_TOLERANCE: f64 = 0.5;

/// Bisection steps of the clip towards grey (the saturation kept to 2⁻⁸).
pub const CLIP_STEPS: u32 = 8;

/// The closed-form inverse, unclipped.
fn raw_inverse(t: Tonemapping, y: DVec3) -> Option<DVec3> {
    Some(match t {
        Tonemapping::None => y,
        Tonemapping::Reinhard => {
            let y = y.min(DVec3::splat(MAX_DISPLAY));
            y / (1.0 - y)
        }
        Tonemapping::ReinhardLuminance => y / (1.0 - luminance(y).min(MAX_DISPLAY)),
        Tonemapping::AcesFitted => {
            let f = rows(inverse_rows(ACES_OUT), y);
            let v = DVec3::from(f.to_array().map(aces_fit_inverse));
            rows(inverse_rows(ACES_IN), v).max(DVec3::ZERO)
        }
        Tonemapping::KhronosPbrNeutral => pbr_neutral_inverse(y),
        _ => return None,
    })
}

/// A fixed pseudo-random sequence of colours of the sRGB cube (sRGB-encoded), for the
/// measurements inside a tonemapper's range.
fn cube_samples(n: usize) -> impl Iterator<Item = DVec3> {
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n).map(move |_| DVec3::new(next(), next(), next()))
}

/// How well a closed-form inverse does inside its tonemapper's range: over `samples` colours
/// of the sRGB cube (the sequence [`InverseTable::interpolation_error`] uses) that the
/// unclipped inverse reaches (within [`CLIP_TOLERANCE`]), the largest error (1/255,
/// sRGB-encoded, largest channel) of what [`analytic_inverse`]'s stimulus shows, and how many
/// such colours there were; `None` for a table tonemapper.
pub fn analytic_inside_error(t: Tonemapping, samples: usize) -> Option<(f64, usize)> {
    let luts = ToneLuts::default();
    let enc = |c: DVec3| {
        DVec3::from(
            c.clamp(DVec3::ZERO, DVec3::ONE)
                .to_array()
                .map(linear_to_srgb),
        )
    };
    let (mut worst, mut inside) = (0.0f64, 0usize);
    for g in cube_samples(samples) {
        let y = DVec3::from(g.to_array().map(srgb_to_linear));
        if !reaches(t, raw_inverse(t, y)?, y) {
            continue;
        }
        inside += 1;
        let shown = tonemap(t, analytic_inverse(t, y)?, &luts)?;
        worst = worst.max((enc(shown) - g).abs().max_element() * 255.0);
    }
    Some((worst, inside))
}

/// Whether stimulus x shows as y under `t` (within [`CLIP_TOLERANCE`]).
fn reaches(t: Tonemapping, x: DVec3, y: DVec3) -> bool {
    let luts = ToneLuts::default();
    let shown = tonemap(t, x, &luts).unwrap_or(DVec3::ZERO);
    let enc = |c: DVec3| {
        DVec3::from(
            c.clamp(DVec3::ZERO, DVec3::ONE)
                .to_array()
                .map(linear_to_srgb),
        )
    };
    (enc(shown) - enc(y)).abs().max_element() * 255.0 <= CLIP_TOLERANCE
}

/// The closed-form inverse of tonemapper `t` at display value `y` (linear); `None` for the
/// tonemappers inverted by table. AcesFitted and KhronosPbrNeutral cannot show bright
/// saturated colours: there the colour is first clipped towards the grey of its luminance
/// (bisection on the saturation, [`CLIP_STEPS`] steps) to the most saturated one they show,
/// which keeps its hue and brightness.
pub fn analytic_inverse(t: Tonemapping, y: DVec3) -> Option<DVec3> {
    let y = y.max(DVec3::ZERO);
    let x = raw_inverse(t, y)?;
    if !matches!(t, Tonemapping::AcesFitted | Tonemapping::KhronosPbrNeutral) || reaches(t, x, y) {
        return Some(x);
    }
    let grey = DVec3::splat(luminance(y));
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..CLIP_STEPS {
        let mid = 0.5 * (lo + hi);
        let target = grey + (y - grey) * mid;
        let x = raw_inverse(t, target)?;
        if reaches(t, x, target) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    raw_inverse(t, grey + (y - grey) * lo)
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
}

fn displayed_srgb(t: Tonemapping, x: DVec3, luts: &ToneLuts) -> Option<DVec3> {
    let y = tonemap(t, x, luts)?.clamp(DVec3::ZERO, DVec3::ONE);
    Some(DVec3::from(y.to_array().map(linear_to_srgb)))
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
    let shown = |e: f64| {
        let y = tonemap(t, enc.decode(DVec3::splat(e)), luts).unwrap_or(DVec3::ZERO);
        linear_to_srgb(luminance(y.clamp(DVec3::ZERO, DVec3::ONE)))
    };
    (0..n)
        .map(|i| {
            let g = i as f64 / (n - 1) as f64;
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..50 {
                let mid = 0.5 * (lo + hi);
                if shown(mid) < g {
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
    let shown_grey = |e: f64| {
        let y = tonemap(t, enc.decode(DVec3::splat(e)), luts).unwrap_or(DVec3::ZERO);
        linear_to_srgb(luminance(y.clamp(DVec3::ZERO, DVec3::ONE)))
    };
    let brightest = shown_grey(*grey.last().expect("grid levels"));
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
        })
    }

    /// The stored e at display g (sRGB-encoded, clamped to `[0, 1]³`), trilinear between the
    /// grid points as the shader interpolates (in f32 storage).
    pub fn sample(&self, g: DVec3) -> DVec3 {
        let n = TABLE_SIZE;
        let last = (n - 1) as f64;
        let p = g.clamp(DVec3::ZERO, DVec3::ONE) * last;
        let i = p.floor().min(DVec3::splat(last - 1.0));
        let f = p - i;
        let at = |x: usize, y: usize, z: usize| {
            let v = self.e[(z * n + y) * n + x];
            DVec3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2]))
        };
        let (x, y, z) = (i.x as usize, i.y as usize, i.z as usize);
        let lerp = |a: DVec3, b: DVec3, t: f64| a + (b - a) * t;
        let c00 = lerp(at(x, y, z), at(x + 1, y, z), f.x);
        let c10 = lerp(at(x, y + 1, z), at(x + 1, y + 1, z), f.x);
        let c01 = lerp(at(x, y, z + 1), at(x + 1, y, z + 1), f.x);
        let c11 = lerp(at(x, y + 1, z + 1), at(x + 1, y + 1, z + 1), f.x);
        lerp(lerp(c00, c10, f.y), lerp(c01, c11, f.y), f.z)
    }

    /// How well the table inverts inside the tonemapper's range: over `samples` colours of the
    /// sRGB cube (a fixed pseudo-random sequence) that the tonemapper can show — an exact
    /// solve reaches them within 0.05/255 — the largest error (1/255, sRGB-encoded, largest
    /// channel) of what the table's stimulus shows, and how many such colours there were.
    pub fn interpolation_error(&self, luts: &ToneLuts, samples: usize) -> (f64, usize) {
        let t = self.tonemapping;
        let enc = Encoding::of(t);
        let (mut worst, mut inside) = (0.0f64, 0usize);
        for g in cube_samples(samples) {
            let e = self.sample(g);
            if residual(t, enc, g, solve(t, enc, g, e, luts), luts) > REACHED {
                continue;
            }
            inside += 1;
            worst = worst.max(residual(t, enc, g, e, luts));
        }
        (worst, inside)
    }

    /// The stimulus for display value `y` (linear): the table's e at sRGB(y), decoded.
    pub fn invert(&self, y: DVec3) -> DVec3 {
        let g = DVec3::from(
            y.clamp(DVec3::ZERO, DVec3::ONE)
                .to_array()
                .map(linear_to_srgb),
        );
        Encoding::of(self.tonemapping).decode(self.sample(g))
    }
}

fn residual(t: Tonemapping, enc: Encoding, g: DVec3, e: DVec3, luts: &ToneLuts) -> f64 {
    let d = displayed_srgb(t, enc.decode(e), luts).unwrap_or(DVec3::ZERO) - g;
    d.abs().max_element() * 255.0
}

/// The stimulus the authored output writes for the artist's colour `c` (display-referred,
/// linear) under `display`: post saturation undone, the tonemapper inverted (`table` for the
/// table tonemappers; `None` there without one) and the exposure divided out.
pub fn authored_stimulus(
    display: &DisplayTransform,
    c: DVec3,
    table: Option<&InverseTable>,
) -> Option<DVec3> {
    let mut y = c.max(DVec3::ZERO);
    let s = display.post_saturation;
    if s > 0.0 && s != 1.0 {
        let l = luminance(y);
        y = (DVec3::splat(l) + (y - l) / s).max(DVec3::ZERO);
    }
    let x = match analytic_inverse(display.tonemapping, y) {
        Some(x) => x,
        None => table
            .filter(|t| t.tonemapping == display.tonemapping)?
            .invert(y),
    };
    Some(x * (-display.exposure).exp2())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn srgb(c: DVec3) -> DVec3 {
        DVec3::from(
            c.clamp(DVec3::ZERO, DVec3::ONE)
                .to_array()
                .map(linear_to_srgb),
        )
    }

    #[test]
    fn analytic_inverses_round_trip_inside_the_range() {
        let luts = ToneLuts::default();
        // What each tonemapper shows for stimuli over a grid (up to 64): the inverse gives a
        // stimulus it shows the same.
        for t in [
            Tonemapping::None,
            Tonemapping::Reinhard,
            Tonemapping::ReinhardLuminance,
            Tonemapping::KhronosPbrNeutral,
            Tonemapping::AcesFitted,
        ] {
            let mut checked = 0;
            let levels = [0.0, 0.003, 0.02, 0.1, 0.3, 0.7, 1.5, 4.0, 16.0, 64.0];
            for &r in &levels {
                for &g in &levels {
                    for &b in &levels {
                        let shown = tonemap(t, DVec3::new(r, g, b), &luts).unwrap();
                        // Beyond the inverses' range, or where ACES clamps (a lost channel).
                        let clamped = t == Tonemapping::AcesFitted && shown.min_element() <= 0.0;
                        if shown.max_element() > MAX_DISPLAY || clamped {
                            continue;
                        }
                        let x = analytic_inverse(t, shown).unwrap();
                        let back = tonemap(t, x, &luts).unwrap();
                        let err = (srgb(back) - srgb(shown)).abs().max_element() * 255.0;
                        assert!(err < 0.01, "{t:?} at {r}, {g}, {b}: {err}/255");
                        checked += 1;
                    }
                }
            }
            assert!(checked >= 100, "{t:?}: only {checked} stimuli checked");
        }
    }

    #[test]
    fn pbr_neutral_cannot_show_bright_pure_blue_and_its_shortfall_says_so() {
        let luts = ToneLuts::default();
        let c = DVec3::new(0.0, 0.0, srgb_to_linear(0.95));
        let x = analytic_inverse(Tonemapping::KhronosPbrNeutral, c).unwrap();
        let back = tonemap(Tonemapping::KhronosPbrNeutral, x, &luts).unwrap();
        let err = (srgb(back) - srgb(c)).abs().max_element() * 255.0;
        assert!(err > 10.0, "{err}");
        let s = crate::output::shortfall(Tonemapping::KhronosPbrNeutral, &luts, None).unwrap();
        assert!(s.max >= err - 1e-9, "{} < {err}", s.max);
    }

    #[test]
    fn aces_inverts_its_own_outputs() {
        let luts = ToneLuts::default();
        let mut checked = 0;
        for x in [0.0, 0.02, 0.1, 0.4, 1.0, 3.0] {
            for y in [0.0, 0.05, 0.5, 2.0] {
                let stimulus = DVec3::new(x, y, 0.3);
                let shown = tonemap(Tonemapping::AcesFitted, stimulus, &luts).unwrap();
                if shown.max_element() >= 0.999 || shown.min_element() <= 0.0 {
                    continue;
                }
                let back = analytic_inverse(Tonemapping::AcesFitted, shown).unwrap();
                let again = tonemap(Tonemapping::AcesFitted, back, &luts).unwrap();
                assert!((again - shown).abs().max_element() < 1e-6, "{stimulus}");
                checked += 1;
            }
        }
        assert!(checked >= 10, "only {checked} ACES outputs checked");
    }

    #[test]
    fn the_boring_transform_table_reaches_its_range_and_says_where_not() {
        let luts = ToneLuts::default();
        let t = InverseTable::build(Tonemapping::SomewhatBoringDisplayTransform, &luts).unwrap();
        // Its white is 0.97 (grey stimuli are scaled by 0.97 after the curve): sRGB white is
        // that far out of reach, and the table's shortfall is at least that.
        let white = (1.0 - linear_to_srgb(0.97)) * 255.0;
        let x = t.invert(DVec3::ONE);
        let back = tonemap(Tonemapping::SomewhatBoringDisplayTransform, x, &luts).unwrap();
        let err = (srgb(back) - DVec3::ONE).abs().max_element() * 255.0;
        assert!(
            (err - white).abs() < 0.1,
            "white is {err}/255 off, not {white}"
        );
        assert!(t.max_residual >= white, "{}", t.max_residual);
        let grey = DVec3::splat(srgb_to_linear(0.5));
        let x = t.invert(grey);
        let back = tonemap(Tonemapping::SomewhatBoringDisplayTransform, x, &luts).unwrap();
        let err = (srgb(back) - DVec3::splat(0.5)).abs().max_element() * 255.0;
        assert!(err < 0.5, "mid grey comes back {err}/255 off");
    }

    #[test]
    fn exposure_and_post_saturation_are_undone() {
        let luts = ToneLuts::default();
        let display = DisplayTransform {
            tonemapping: Tonemapping::Reinhard,
            exposure: 1.5,
            post_saturation: 0.7,
        };
        let c = DVec3::new(0.5, 0.35, 0.25);
        let x = authored_stimulus(&display, c, None).unwrap();
        let shown = display.apply(x, &luts).unwrap();
        assert!((shown - c).abs().max_element() < 1e-9, "{shown}");
    }
}
