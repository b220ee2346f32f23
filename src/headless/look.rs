//! What a compared pixel is compared with: the reference's value at the pixel (its BADF, scene
//! lights, surface, tangent and the camera's display transform) and its range over the normals
//! within the comparison's tolerance.

use bevy::math::{DVec3, DVec4};

use crate::material::SurfaceSample;
use crate::model::{
    Badf, EvalContext, LitPoint, Rgba, SurfacePoint, linear_to_srgb, srgb_to_linear,
};

/// What a pixel is compared with: the BADF, where it is evaluated, its scene lights, its
/// surface, the mesh's tangent at a world normal (`None`: no tangents) and the camera's
/// display transform (linear to linear; `None`: the identity).
#[derive(Clone, Copy)]
pub(super) struct Look<'a> {
    pub badf: &'a Badf,
    pub ctx: &'a EvalContext,
    pub lit: &'a LitPoint,
    pub surface: &'a SurfaceSample,
    pub tangent: Option<fn(DVec3) -> DVec4>,
    pub display: Option<&'a dyn Fn(DVec3) -> DVec3>,
}

/// The sRGB value the target stores for `look` at normal `n`, view `v`, curvature `kappa`: the
/// composite itself on a plain surface.
pub(super) fn value(look: Look, n: DVec3, v: DVec3, kappa: f64) -> [f64; 4] {
    let stored = stored_value(look, n, v, kappa);
    let Some(display) = look.display else {
        return stored;
    };
    let linear = DVec3::new(stored[0], stored[1], stored[2])
        .to_array()
        .map(srgb_to_linear);
    let shown = display(DVec3::from(linear)).clamp(DVec3::ZERO, DVec3::ONE);
    let [r, g, b] = shown.to_array().map(linear_to_srgb);
    [r, g, b, stored[3]]
}

/// [`value`] before the display transform.
fn stored_value(look: Look, n: DVec3, v: DVec3, kappa: f64) -> [f64; 4] {
    let Look {
        badf,
        ctx,
        lit,
        surface,
        ..
    } = look;
    let plain = *surface == SurfaceSample::PLAIN;
    let point = SurfacePoint {
        tangent: look.tangent.map(|t| t(n)),
        kappa,
        base: if plain {
            Rgba::WHITE
        } else {
            surface.base_srgb()
        },
        ..SurfacePoint::new(n, v)
    };
    let c = badf.eval_point(&point, ctx, lit);
    if plain {
        return c;
    }
    let out = surface.output_linear(c);
    [0, 1, 2]
        .map(|k| linear_to_srgb(out[k].clamp(0.0, 1.0)))
        .into_iter()
        .chain([out[3]])
        .collect::<Vec<_>>()
        .try_into()
        .expect("four channels")
}

/// The reference's range over normals within `delta` rad of `n`, at curvature `kappa`.
pub(super) fn range(
    look: Look,
    n: DVec3,
    v: DVec3,
    kappa: f64,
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
        let c = value(look, m, v, kappa);
        for j in 0..3 {
            lo[j] = lo[j].min(c[j]);
            hi[j] = hi[j].max(c[j]);
        }
    }
    (lo, hi)
}
