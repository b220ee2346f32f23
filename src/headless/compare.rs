//! Comparing a rendered swatch sheet with the f64 reference, per pixel: how the tests, the
//! error report and users' own preset checks tell that the GPU draws the model.

use bevy::image::Image;
use bevy::math::DVec3;

use super::SwatchSheet;
use crate::model::{Badf, EvalContext};

/// The result of comparing an image with the reference.
#[derive(Debug, Default)]
pub struct Comparison {
    /// Pixels compared.
    pub pixels: usize,
    /// Of those, where the reference is smooth (varies < 1/255 within the normal tolerance).
    pub smooth: usize,
    /// Largest |GPU − reference| over smooth pixels, in 1/255 units (sRGB-encoded).
    pub max_err: f64,
    /// Pixels (smooth or not) with a channel outside the tolerance.
    pub outside: usize,
    /// The first 20 of those, with a description.
    pub failures: Vec<String>,
}

/// Compares every interior pixel (centre within `max_r` of its swatch's centre) of `image`
/// with `reference(swatch)` at the pixel's analytic normal, seen from +Z of view space (which
/// the reference's `EvalContext::world_from_view` turns into world space). Where the reference
/// jumps within `delta` rad of that normal (a hard step, the rasterised normal being off by
/// that much), the GPU value must lie within the reference's range there, ± `tol`.
pub fn compare_sheet(
    image: &Image,
    sheet: &SwatchSheet,
    max_r: f64,
    delta: f64,
    tol: f64,
    reference: impl Fn(u32) -> Option<(Badf, EvalContext)>,
) -> Comparison {
    compare_sheet_with_curvature(image, sheet, max_r, delta, tol, &[], reference)
}

/// As [`compare_sheet`], with the reference evaluated at each pixel's κ from `kappa` (the
/// curvature pass's output, row-major like the image; empty: κ = 0 everywhere).
pub fn compare_sheet_with_curvature(
    image: &Image,
    sheet: &SwatchSheet,
    max_r: f64,
    delta: f64,
    tol: f64,
    kappa: &[f32],
    reference: impl Fn(u32) -> Option<(Badf, EvalContext)>,
) -> Comparison {
    let (w, h) = sheet.size();
    let data = image.data.as_ref().expect("image data");
    assert_eq!(data.len(), (w * h * 4) as usize, "unexpected image layout");
    let mut cmp = Comparison::default();
    let cache: Vec<Option<(Badf, EvalContext)>> =
        (0..sheet.cols * sheet.rows).map(&reference).collect();
    for py in 0..h {
        for px in 0..w {
            let Some((i, n)) = sheet.normal_at(px, py, max_r) else {
                continue;
            };
            let Some((badf, ctx)) = &cache[i as usize] else {
                continue;
            };
            let o = ((py * w + px) * 4) as usize;
            let got = [data[o], data[o + 1], data[o + 2]].map(|b| b as f64 / 255.0);
            let k = kappa.get((py * w + px) as usize).map_or(0.0, |&k| k as f64);
            // The sheet's normal is in view space: into world space by the camera's rotation.
            let (n, v) = (ctx.world_from_view * n, ctx.world_from_view * DVec3::Z);
            let want = badf.eval_with_curvature(n, v, k, ctx);
            let (lo, hi) = range(badf, n, v, k, ctx, delta);
            cmp.pixels += 1;
            let smooth = (0..3).all(|k| hi[k] - lo[k] < 1.0 / 255.0);
            if smooth {
                cmp.smooth += 1;
            }
            let mut bad = false;
            for k in 0..3 {
                let err = (got[k] - want[k]).abs();
                if smooth {
                    cmp.max_err = cmp.max_err.max(err * 255.0);
                }
                let ok = err <= tol || (got[k] >= lo[k] - tol && got[k] <= hi[k] + tol);
                bad |= !ok;
                if !ok && cmp.failures.len() < 20 {
                    cmp.failures.push(format!(
                        "swatch {i} pixel ({px},{py}) n={n:.4} ch{k}: got {:.4} want {:.4} range [{:.4}, {:.4}]",
                        got[k], want[k], lo[k], hi[k]
                    ));
                }
                if !ok && cmp.failures.len() >= 20 {
                    cmp.failures.truncate(20);
                }
            }
            cmp.outside += usize::from(bad);
        }
    }
    cmp
}

/// The reference's range over normals within `delta` rad of `n`, at curvature `k`.
fn range(
    badf: &Badf,
    n: DVec3,
    v: DVec3,
    kappa: f64,
    ctx: &EvalContext,
    delta: f64,
) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::MAX; 3];
    let mut hi = [f64::MIN; 3];
    let t1 = n.any_orthonormal_vector();
    let t2 = n.cross(t1);
    for k in 0..9 {
        let m = if k == 0 {
            n
        } else {
            let a = core::f64::consts::TAU * (k - 1) as f64 / 8.0;
            n + delta * (a.cos() * t1 + a.sin() * t2)
        };
        let c = badf.eval_with_curvature(m, v, kappa, ctx);
        for j in 0..3 {
            lo[j] = lo[j].min(c[j]);
            hi[j] = hi[j].max(c[j]);
        }
    }
    (lo, hi)
}
