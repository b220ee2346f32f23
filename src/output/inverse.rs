//! The inverse of Bevy's display transform, as the authored output applies it (the f64 mirror
//! of `shaders/output.wgsl`): for a colour C the artist picked (display-referred, linear), the
//! stimulus x a material must write so that the camera shows C. In closed form where the
//! tonemapper has one (None, Reinhard, ReinhardLuminance, AcesFitted, KhronosPbrNeutral); by a
//! precomputed table ([`InverseTable`]), refined against the forward tonemapper
//! ([`super::refine`]), for the LUT-based ones and SomewhatBoringDisplayTransform. Colours a tonemapper cannot show (brighter or more
//! saturated than its output range) are clipped towards the grey of their luminance first.

use std::sync::LazyLock;

use bevy::core_pipeline::tonemapping::Tonemapping;
use bevy::math::DVec3;

use super::inverse_table::InverseTable;
use super::tonemap::{
    ACES_IN, ACES_OUT, DisplayTransform, PBR_NEUTRAL_DESATURATION, PBR_NEUTRAL_START, ToneLuts,
    aces_fit, encode_srgb, luminance, rows, tonemap,
};
use crate::model::srgb_to_linear;

/// The brightest display value (linear) an analytic inverse is asked for: Reinhard-like
/// curves reach 1 only at infinity; 0.999 (sRGB 254.9/255) needs a stimulus of ~10³, which
/// an `Rgba16Float` target holds.
pub const MAX_DISPLAY: f64 = 0.999;

/// The inverse of a 3×3 matrix given as rows (as rows).
pub(crate) fn inverse_rows(m: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let inv = bevy::math::DMat3::from_cols_array_2d(&m)
        .transpose()
        .inverse();
    inv.transpose().to_cols_array_2d()
}

/// A 3×3 matrix as its rows.
type Rows = [[f64; 3]; 3];

/// The ACES fit's matrices inverted (rows), once.
static ACES_INVERSES: LazyLock<(Rows, Rows)> =
    LazyLock::new(|| (inverse_rows(ACES_IN), inverse_rows(ACES_OUT)));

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
            let (input, output) = &*ACES_INVERSES;
            let f = rows(*output, y);
            let v = DVec3::from(f.to_array().map(aces_fit_inverse));
            rows(*input, v).max(DVec3::ZERO)
        }
        Tonemapping::KhronosPbrNeutral => pbr_neutral_inverse(y),
        _ => return None,
    })
}

/// A fixed pseudo-random sequence of colours of the sRGB cube (sRGB-encoded), for the
/// measurements inside a tonemapper's range.
pub(super) fn cube_samples(n: usize) -> impl Iterator<Item = DVec3> {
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
    let (mut worst, mut inside) = (0.0f64, 0usize);
    for g in cube_samples(samples) {
        let y = DVec3::from(g.to_array().map(srgb_to_linear));
        if !reaches(t, raw_inverse(t, y)?, y) {
            continue;
        }
        inside += 1;
        let shown = tonemap(t, analytic_inverse(t, y)?, &luts)?;
        worst = worst.max((encode_srgb(shown) - g).abs().max_element() * 255.0);
    }
    Some((worst, inside))
}

/// Whether stimulus x shows as y under `t` (within [`CLIP_TOLERANCE`]).
fn reaches(t: Tonemapping, x: DVec3, y: DVec3) -> bool {
    let luts = ToneLuts::default();
    let shown = tonemap(t, x, &luts).unwrap_or(DVec3::ZERO);
    (encode_srgb(shown) - encode_srgb(y)).abs().max_element() * 255.0 <= CLIP_TOLERANCE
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
                        let err =
                            (encode_srgb(back) - encode_srgb(shown)).abs().max_element() * 255.0;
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
        let err = (encode_srgb(back) - encode_srgb(c)).abs().max_element() * 255.0;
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
