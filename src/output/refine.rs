//! Newton refinement of a table inverse (the f64 mirror of `shaders/refine.wgsl`).
//!
//! An [`InverseTable`](super::InverseTable) interpolates the inverse of a tonemapper between
//! grid points, and the inverse bends sharply near white and where one bright channel bleeds
//! into the others: there its trilinear value misses by up to 19/255 (BlenderFilmic 133/255).
//! The table's value is a good start, though, and the forward tonemapper is cheap and smooth
//! almost everywhere: [`refine`] takes a few damped Gauss–Newton steps in the table's encoded
//! space e (where the tonemapper's LUT is indexed), on the sRGB-encoded colour the stimulus
//! shows, until it shows the target within [`REFINED`]. A step is taken only where it brings
//! the shown colour nearer. Colours the tonemapper cannot show do not converge and keep the
//! table's clip towards grey: past [`UNCONVERGED`] the table's value is blended back in, so
//! that the choice is continuous.
//!
//! The forward LUTs the shader evaluates are stored after the tables' header in
//! [`INVERSE_TONEMAPPING`](super::INVERSE_TONEMAPPING), at the offsets of
//! [`FORWARD_LUT_SIZES`] (their layout is here, with the code that reads it).

use bevy::core_pipeline::tonemapping::Tonemapping;
use bevy::math::{DMat3, DVec3};

use super::inverse_table::{Encoding, FORWARD_LUT_SIZES, TABLE_TONEMAPPERS};
use super::tonemap::{Lut3d, tonemap_with};
use crate::model::linear_to_srgb;

/// The header texel of the first slab's forward LUT (its edge, its first texel).
pub(crate) const FORWARD_HEADER: usize = 1 + TABLE_TONEMAPPERS.len();

/// The first texel (in the forward section) reserved for each slab's forward LUT.
pub(crate) fn forward_offset(slab: usize) -> usize {
    FORWARD_LUT_SIZES[..slab].iter().map(|n| n * n * n).sum()
}

/// Texels after the texture's header reserved for the forward LUTs.
pub(crate) const FORWARD_TEXELS: usize = {
    let mut texels = 0;
    let mut i = 0;
    while i < FORWARD_LUT_SIZES.len() {
        texels += FORWARD_LUT_SIZES[i] * FORWARD_LUT_SIZES[i] * FORWARD_LUT_SIZES[i];
        i += 1;
    }
    texels
};

/// The most Gauss–Newton steps [`refine`] takes (each: the Jacobian, 3 forward evaluations,
/// and 1 to [`STEP_HALVINGS`] for the step).
pub const REFINE_STEPS: u32 = 4;

/// The finite difference of the Jacobian, in e (per channel): about two cells of Bevy's 64³
/// LUT, so that the Jacobian is a secant over the LUT's trilinear cells rather than one
/// cell's slope (a one-cell slope sends the step far off where the LUT bends).
pub const JACOBIAN_STEP: f64 = 1.0 / 128.0;

/// How often a step that does not bring the shown colour nearer is halved before
/// [`refine`] stops.
pub const STEP_HALVINGS: u32 = 4;

/// A stimulus whose shown colour is within this of its target (1/255, sRGB-encoded, largest
/// channel) is not refined further.
pub const REFINED: f64 = 0.1;

/// The Levenberg–Marquardt damping of a step: (JᵀJ + μI) d = Jᵀr, for a Jacobian that is
/// singular where the tonemapper is flat.
pub const STEP_DAMPING: f64 = 1e-4;

/// What encoded stimulus `e` shows under `t`, whose LUT (if it has one) is `lut`: sRGB-encoded,
/// above 1 on the sRGB curve's own continuation, so that a channel past white still has a
/// slope.
pub fn shown(t: Tonemapping, e: DVec3, lut: Option<&Lut3d>) -> DVec3 {
    let y = tonemap_with(t, Encoding::of(t).decode(e), lut).unwrap_or(DVec3::ZERO);
    DVec3::from(y.max(DVec3::ZERO).to_array().map(linear_to_srgb))
}

/// The Jacobian of [`shown`] at `e` (whose shown colour is `f`): forward differences of
/// [`JACOBIAN_STEP`], backward at the top of the box.
fn jacobian(t: Tonemapping, e: DVec3, f: DVec3, lut: Option<&Lut3d>) -> DMat3 {
    let cols: [DVec3; 3] = core::array::from_fn(|k| {
        let mut d = DVec3::ZERO;
        d[k] = if e[k] + JACOBIAN_STEP <= 1.0 {
            JACOBIAN_STEP
        } else {
            -JACOBIAN_STEP
        };
        (shown(t, e + d, lut) - f) / d[k]
    });
    DMat3::from_cols(cols[0], cols[1], cols[2])
}

/// The damped Gauss–Newton step for residual `r` ([`STEP_DAMPING`]).
fn step(j: DMat3, r: DVec3) -> DVec3 {
    let jt = j.transpose();
    let a = jt * j + DMat3::from_diagonal(DVec3::splat(STEP_DAMPING));
    a.inverse() * (jt * r)
}

/// The encoded stimulus, from the table's `e0`, that shows `g` (sRGB-encoded) under `t` (whose
/// LUT, if it has one, is `lut`): at most [`REFINE_STEPS`] damped Gauss–Newton steps, each
/// halved (at most [`STEP_HALVINGS`] times) until it brings the shown colour nearer `g`; it
/// stops once within [`REFINED`], or when no step helps. Where it ends more than
/// [`UNCONVERGED`] from `g` (a colour `t` cannot show), `e0` is blended back in.
pub fn refine(t: Tonemapping, g: DVec3, e0: DVec3, lut: Option<&Lut3d>) -> DVec3 {
    let mut e = e0;
    let mut f = shown(t, e, lut);
    for _ in 0..REFINE_STEPS {
        let r = g - f;
        if r.abs().max_element() * 255.0 < REFINED {
            break;
        }
        let d = step(jacobian(t, e, f, lut), r);
        let mut scale = 1.0;
        let mut moved = false;
        for _ in 0..STEP_HALVINGS {
            let next = (e + d * scale).clamp(DVec3::ZERO, DVec3::ONE);
            let f_next = shown(t, next, lut);
            if (g - f_next).length_squared() < r.length_squared() {
                e = next;
                f = f_next;
                moved = true;
                break;
            }
            scale *= 0.5;
        }
        if !moved {
            break;
        }
    }
    let rho = (g - f).abs().max_element() * 255.0;
    let w = 1.0 - smoothstep(UNCONVERGED.0, UNCONVERGED.1, rho);
    e0 + (e - e0) * w
}

/// Hermite smooth step of x between a and b.
fn smoothstep(a: f64, b: f64, x: f64) -> f64 {
    let s = ((x - a) / (b - a)).clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

/// A refinement that ends further from its target than this (1/255) has not converged: the
/// colour is out of the tonemapper's reach, and the table's value (its clip towards grey) is
/// kept; between the two bounds the two are blended, so that the choice is continuous.
pub const UNCONVERGED: (f64, f64) = (1.5, 3.0);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_boring_transform_is_refined_to_its_target_from_a_poor_start() {
        // SomewhatBoringDisplayTransform needs no LUT: from a start 0.05 off in e per channel,
        // the refinement shows the target within REFINED.
        let t = Tonemapping::SomewhatBoringDisplayTransform;
        let mut checked = 0;
        for exact in [
            DVec3::new(0.3, 0.2, 0.1),
            DVec3::new(0.5, 0.5, 0.5),
            DVec3::new(0.2, 0.6, 0.4),
            DVec3::new(0.6, 0.3, 0.5),
        ] {
            let g = shown(t, exact, None);
            let start = exact + DVec3::new(0.05, -0.05, 0.04);
            let before = (shown(t, start, None) - g).abs().max_element() * 255.0;
            let e = refine(t, g, start, None);
            let after = (shown(t, e, None) - g).abs().max_element() * 255.0;
            assert!(
                before > 5.0,
                "the start is already near at {exact}: {before}"
            );
            assert!(after < REFINED, "{exact}: {after}/255 after refining");
            checked += 1;
        }
        assert_eq!(checked, 4);
    }

    #[test]
    fn a_colour_out_of_reach_is_left_no_further_than_the_table_left_it() {
        // Past the boring transform's white (0.97): no step helps, the start is kept.
        let t = Tonemapping::SomewhatBoringDisplayTransform;
        let g = DVec3::ONE;
        let start = DVec3::splat(0.95);
        let before = (shown(t, start, None) - g).length();
        let e = refine(t, g, start, None);
        let after = (shown(t, e, None) - g).length();
        assert!(after <= before, "{after} > {before}");
        assert!(e.is_finite() && e.cmpge(DVec3::ZERO).all() && e.cmple(DVec3::ONE).all());
    }

    #[test]
    fn the_forward_lut_is_stored_where_the_header_says() {
        use crate::output::inverse_table::{InverseTable, TABLE_SIZE};
        use crate::output::table::{HEADER_TEXEL, inverse_tonemapping_image};
        use crate::output::tonemap::Lut3d;
        // A 3³ LUT of distinct texels, as AgX's (slab 1) would be stored.
        let lut = Lut3d {
            size: 3,
            texels: (0..27).map(|i| [i as f32, 0.5, -(i as f32)]).collect(),
        };
        let table = InverseTable {
            tonemapping: Tonemapping::AgX,
            e: vec![[0.0; 3]; TABLE_SIZE.pow(3)],
            max_residual: 0.0,
            worst: DVec3::ZERO,
            forward: Some(lut.clone()),
        };
        let image = inverse_tonemapping_image(&[table], 0);
        let data: &[f32] = bytemuck::cast_slice(image.data.as_deref().unwrap());
        let texel = |i: usize| &data[i * 4..i * 4 + 3];
        let header = HEADER_TEXEL + FORWARD_HEADER + 1;
        let (size, first) = (texel(header)[0], texel(header)[1]);
        assert_eq!(size, 3.0);
        // AgX's LUT follows TonyMcMapface's reserved 48³.
        assert_eq!(first, (48 * 48 * 48) as f32);
        let forward = HEADER_TEXEL + TABLE_SIZE * TABLE_SIZE + first as usize;
        for (i, t) in lut.texels.iter().enumerate() {
            assert_eq!(texel(forward + i), t, "texel {i}");
        }
        // The other slabs store none.
        for slab in [0, 2, 3] {
            assert_eq!(texel(HEADER_TEXEL + FORWARD_HEADER + slab)[0], 0.0);
        }
        // Within WebGL2's 3D texture size.
        assert!(image.texture_descriptor.size.depth_or_array_layers <= 256);
        assert!(image.texture_descriptor.size.width <= 256);
    }
}
