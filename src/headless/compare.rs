//! Comparing a rendered swatch sheet with the f64 reference, per pixel: how the tests, the
//! error report and users' own preset checks tell that the GPU draws the model.

use bevy::image::Image;
use bevy::math::{DVec3, DVec4};

use super::look::{Look, range, value};
use super::{SheetLights, SwatchSheet};
use crate::material::SurfaceSample;
use crate::model::{Badf, EvalContext, LitPoint};

/// At most this many failing pixels are described in [`Comparison::failures`] (all are
/// counted in [`Comparison::outside`]).
pub const MAX_DESCRIBED: usize = 20;

/// The result of comparing an image with the reference.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Comparison {
    /// Pixels compared.
    pub pixels: usize,
    /// Of those, where the reference is smooth (varies < 1/255 within the normal tolerance).
    pub smooth: usize,
    /// Largest |GPU − reference| over smooth pixels, in 1/255 units (sRGB-encoded).
    pub max_err: f64,
    /// Pixels (smooth or not) with a channel outside the tolerance.
    pub outside: usize,
    /// Pixels compared per swatch (sheet order; 0 for a swatch without a reference).
    pub per_swatch: Vec<usize>,
    /// Pixels outside the tolerance per swatch (sheet order).
    pub outside_per_swatch: Vec<usize>,
    /// The first [`MAX_DESCRIBED`] pixels outside the tolerance, in scan order, described.
    pub failures: Vec<String>,
}

impl Comparison {
    /// Panics unless at least `min_pixels` pixels were compared and none lay outside the
    /// tolerance (with the first failures and the per-swatch counts in the message): what a
    /// test asserts.
    ///
    /// # Panics
    /// As described.
    pub fn assert_clean(&self, min_pixels: usize) {
        assert!(
            self.pixels >= min_pixels,
            "compared {} pixels, fewer than the {min_pixels} expected (per swatch: {:?})",
            self.pixels,
            self.per_swatch
        );
        assert!(
            self.outside == 0,
            "{} of {} pixels outside the tolerance (per swatch: {:?}); the first:\n{}",
            self.outside,
            self.pixels,
            self.outside_per_swatch,
            self.failures.join("\n")
        );
    }
}

/// Why a comparison could not be made.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CompareError {
    /// The image is not the sheet's size in RGBA8.
    #[error("the image has {found} bytes, not the {expected} of a {width}×{height} RGBA8 sheet")]
    Layout {
        /// Bytes found.
        found: usize,
        /// Bytes of the sheet.
        expected: usize,
        /// Sheet width, pixels.
        width: u32,
        /// Sheet height, pixels.
        height: u32,
    },
    /// No pixel was compared: every swatch lacked a reference, or `max_r` left no pixel.
    #[error("no pixel was compared (no swatch had a reference inside radius {max_r})")]
    NothingCompared {
        /// The radius asked for.
        max_r: f64,
    },
}

/// How a sheet is compared: the swatch radius, the normal tolerance and the colour tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// Pixels whose centre lies within this radius of their swatch's centre (a fraction of
    /// the swatch's radius, `(0, 1]`) are compared.
    pub max_r: f64,
    /// Normal tolerance (rad): where the reference jumps within this angle of the pixel's
    /// normal (a hard step, the rasterised normal being off by that much), the GPU value may
    /// lie anywhere in the reference's range there.
    pub delta: f64,
    /// Colour tolerance per channel (sRGB-encoded, `[0, 1]`, e.g. `2.0 / 255.0`).
    pub color: f64,
}

/// Compares every interior pixel (centre within `max_r` of its swatch's centre) of `image`
/// with `reference(swatch)` at the pixel's analytic normal, seen from +Z of view space (which
/// the reference's `EvalContext::world_from_view` turns into world space). Where the reference
/// jumps within `delta` rad of that normal (a hard step, the rasterised normal being off by
/// that much), the GPU value must lie within the reference's range there, ± `tol`.
///
/// An error when no pixel was compared: a comparison of nothing proves nothing.
pub fn compare_sheet(
    image: &Image,
    sheet: &SwatchSheet,
    max_r: f64,
    delta: f64,
    tol: f64,
    reference: impl Fn(u32) -> Option<(Badf, EvalContext)>,
) -> Result<Comparison, CompareError> {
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
) -> Result<Comparison, CompareError> {
    let tolerance = Tolerance {
        max_r,
        delta,
        color: tol,
    };
    compare(image, sheet, tolerance, kappa, |_, _| true, reference)
}

/// The general comparison: as [`compare_sheet_with_curvature`], over the pixels `(px, py)` for
/// which `include` holds (to leave out, by geometry, a region something else is drawn over).
pub fn compare(
    image: &Image,
    sheet: &SwatchSheet,
    tolerance: Tolerance,
    kappa: &[f32],
    include: impl Fn(u32, u32) -> bool,
    reference: impl Fn(u32) -> Option<(Badf, EvalContext)>,
) -> Result<Comparison, CompareError> {
    compare_lit(image, sheet, tolerance, kappa, include, None, reference)
}

/// [`compare`] with scene lights: the reference at each pixel is [`Badf::eval_lit`] with what
/// `lights` give the pixel's world point (its swatch's centre plus its world normal: the unit
/// spheres of the sheet).
pub fn compare_lit(
    image: &Image,
    sheet: &SwatchSheet,
    tolerance: Tolerance,
    kappa: &[f32],
    include: impl Fn(u32, u32) -> bool,
    lights: Option<&SheetLights>,
    reference: impl Fn(u32) -> Option<(Badf, EvalContext)>,
) -> Result<Comparison, CompareError> {
    let plain = |_| SurfaceSample::PLAIN;
    compare_surfaces(
        image, sheet, tolerance, kappa, include, lights, reference, plain,
    )
}

/// [`compare_lit`] on swatches with a constant surface each (`surface(swatch)`, asked only for
/// the swatches with a reference: a base colour factor, 1×1 textures, emission): the reference is [`Badf::eval_surface`] on its base colour,
/// plus its emission in linear light, clamped and sRGB-encoded as the target stores it.
#[allow(clippy::too_many_arguments)]
pub fn compare_surfaces(
    image: &Image,
    sheet: &SwatchSheet,
    tolerance: Tolerance,
    kappa: &[f32],
    include: impl Fn(u32, u32) -> bool,
    lights: Option<&SheetLights>,
    reference: impl Fn(u32) -> Option<(Badf, EvalContext)>,
    surface: impl Fn(u32) -> SurfaceSample,
) -> Result<Comparison, CompareError> {
    let scene = SheetScene {
        lights,
        tangent: None,
        display: None,
    };
    compare_all(
        image, sheet, tolerance, kappa, include, scene, reference, surface,
    )
}

/// [`compare_surfaces`] on swatches whose sphere has tangents: the reference at each pixel is
/// [`Badf::eval_point`] with `tangent(world normal)` (the sphere's analytic tangent, e.g.
/// [`crate::meshes::sphere_y_tangent`]), so warped layers are compared warped.
#[allow(clippy::too_many_arguments)]
pub fn compare_surfaces_with_tangents(
    image: &Image,
    sheet: &SwatchSheet,
    tolerance: Tolerance,
    kappa: &[f32],
    include: impl Fn(u32, u32) -> bool,
    lights: Option<&SheetLights>,
    tangent: fn(DVec3) -> DVec4,
    reference: impl Fn(u32) -> Option<(Badf, EvalContext)>,
    surface: impl Fn(u32) -> SurfaceSample,
) -> Result<Comparison, CompareError> {
    let scene = SheetScene {
        lights,
        tangent: Some(tangent),
        display: None,
    };
    compare_all(
        image, sheet, tolerance, kappa, include, scene, reference, surface,
    )
}

/// What a sheet's pixels see besides their BADF: the scene lights, the sphere's tangent (as a
/// function of the world normal) and the camera's display transform (linear to linear).
#[derive(Clone, Copy)]
struct SheetScene<'a> {
    lights: Option<&'a SheetLights>,
    tangent: Option<fn(DVec3) -> DVec4>,
    display: Option<&'a dyn Fn(DVec3) -> DVec3>,
}

/// [`compare_sheet_with_curvature`] through a camera's display transform: the reference at
/// each pixel is `display(linear composite)` (linear in, linear out; then clamped and
/// sRGB-encoded as the target stores it) — a tonemapped camera's view of the sheet.
pub fn compare_displayed(
    image: &Image,
    sheet: &SwatchSheet,
    tolerance: Tolerance,
    kappa: &[f32],
    display: &dyn Fn(DVec3) -> DVec3,
    reference: impl Fn(u32) -> Option<(Badf, EvalContext)>,
) -> Result<Comparison, CompareError> {
    let plain = |_| SurfaceSample::PLAIN;
    let scene = SheetScene {
        lights: None,
        tangent: None,
        display: Some(display),
    };
    compare_all(
        image,
        sheet,
        tolerance,
        kappa,
        |_, _| true,
        scene,
        reference,
        plain,
    )
}

/// What every comparison runs: [`compare_surfaces`] with an optional display transform.
#[allow(clippy::too_many_arguments)]
fn compare_all(
    image: &Image,
    sheet: &SwatchSheet,
    tolerance: Tolerance,
    kappa: &[f32],
    include: impl Fn(u32, u32) -> bool,
    scene: SheetScene,
    reference: impl Fn(u32) -> Option<(Badf, EvalContext)>,
    surface: impl Fn(u32) -> SurfaceSample,
) -> Result<Comparison, CompareError> {
    let (w, h) = sheet.size();
    let data = image.data.as_deref().unwrap_or_default();
    let expected = (w * h * 4) as usize;
    if data.len() != expected {
        return Err(CompareError::Layout {
            found: data.len(),
            expected,
            width: w,
            height: h,
        });
    }
    let swatches = (sheet.cols * sheet.rows) as usize;
    let mut cmp = Comparison {
        per_swatch: vec![0; swatches],
        outside_per_swatch: vec![0; swatches],
        ..Default::default()
    };
    let cache: Vec<Option<(Badf, EvalContext)>> = (0..swatches as u32).map(&reference).collect();
    let surfaces: Vec<SurfaceSample> = (0..swatches as u32)
        .map(|i| {
            if cache[i as usize].is_some() {
                surface(i)
            } else {
                SurfaceSample::PLAIN
            }
        })
        .collect();
    for py in 0..h {
        for px in 0..w {
            let Some((i, n)) = sheet.normal_at(px, py, tolerance.max_r) else {
                continue;
            };
            let Some((badf, ctx)) = &cache[i as usize] else {
                continue;
            };
            if !include(px, py) {
                continue;
            }
            let o = ((py * w + px) * 4) as usize;
            let got = [data[o], data[o + 1], data[o + 2]].map(|b| f64::from(b) / 255.0);
            let k = kappa
                .get((py * w + px) as usize)
                .map_or(0.0, |&k| f64::from(k));
            let centre = sheet.center(i).as_dvec2().extend(0.0);
            let lit = scene.lights.map_or_else(LitPoint::default, |l| {
                l.at(centre + ctx.world_from_view * n)
            });
            let pixel = Pixel { px, py, i, n, k };
            let look = Look {
                badf,
                ctx,
                lit: &lit,
                surface: &surfaces[i as usize],
                tangent: scene.tangent,
                display: scene.display,
            };
            cmp.add(&pixel, got, look, tolerance);
        }
    }
    if cmp.pixels == 0 {
        return Err(CompareError::NothingCompared {
            max_r: tolerance.max_r,
        });
    }
    Ok(cmp)
}

/// One compared pixel: its position, swatch, view-space normal and κ.
struct Pixel {
    px: u32,
    py: u32,
    i: u32,
    n: DVec3,
    k: f64,
}

impl Comparison {
    fn add(&mut self, p: &Pixel, got: [f64; 3], look: Look, t: Tolerance) {
        let ctx = look.ctx;
        // The sheet's normal is in view space: into world space by the camera's rotation.
        let (n, v) = (ctx.world_from_view * p.n, ctx.world_from_view * DVec3::Z);
        let want = value(look, n, v, p.k);
        let (lo, hi) = range(look, n, v, p.k, t.delta);
        self.pixels += 1;
        self.per_swatch[p.i as usize] += 1;
        let smooth = (0..3).all(|c| hi[c] - lo[c] < 1.0 / 255.0);
        self.smooth += usize::from(smooth);
        let mut bad = false;
        for c in 0..3 {
            let err = (got[c] - want[c]).abs();
            if smooth {
                self.max_err = self.max_err.max(err * 255.0);
            }
            let ok = err <= t.color || (got[c] >= lo[c] - t.color && got[c] <= hi[c] + t.color);
            if !ok && !bad && self.failures.len() < MAX_DESCRIBED {
                self.failures.push(format!(
                    "swatch {} pixel ({},{}) n={n:.4} ch{c}: got {:.4} want {:.4} range [{:.4}, {:.4}]",
                    p.i, p.px, p.py, got[c], want[c], lo[c], hi[c]
                ));
            }
            bad |= !ok;
        }
        self.outside += usize::from(bad);
        self.outside_per_swatch[p.i as usize] += usize::from(bad);
    }
}
