//! A layer's warp ([`Warp`]) for the GPU: its three uniform rows, with the rotation's cosine
//! and sine found once on the CPU, and every field clamped to its range so an unvalidated
//! warp stays defined (`bevy_badf::warp` in `shaders/warp.wgsl` reads them).

use core::f64::consts::PI;

use bevy::math::{DVec2, Vec4};

use super::uniform::BadfLayerUniform;
use crate::model::{MAX_WARP_SCALE, Warp};

/// A layer uniform whose warp rows hold `warp` (the identity rows, marked unwarped, for
/// `None`); its other rows are zero, for `..` in a struct update.
pub(crate) fn warp_rows(warp: Option<&Warp>) -> BadfLayerUniform {
    let on = warp.is_some();
    let w = sanitize(warp.copied().unwrap_or(Warp::IDENTITY));
    let (sin, cos) = w.rotation.sin_cos();
    BadfLayerUniform {
        warp_move: Vec4::new(
            w.translation.x as f32,
            w.translation.y as f32,
            cos as f32,
            sin as f32,
        ),
        warp_shape: Vec4::new(
            w.split.x as f32,
            w.split.y as f32,
            w.scale.x as f32,
            w.scale.y as f32,
        ),
        warp_square: Vec4::new(w.squareness as f32, f32::from(u8::from(on)), 0.0, 0.0),
        ..Default::default()
    }
}

/// `w` with every field finite and in its range (NaN as the identity's value).
fn sanitize(w: Warp) -> Warp {
    let fin = |x: f64, or: f64| if x.is_finite() { x } else { or };
    let each = |v: DVec2, or: f64, lo: f64, hi: f64| {
        DVec2::new(fin(v.x, or).clamp(lo, hi), fin(v.y, or).clamp(lo, hi))
    };
    Warp {
        translation: each(w.translation, 0.0, -PI, PI),
        rotation: fin(w.rotation, 0.0).clamp(-PI, PI),
        split: each(w.split, 0.0, 0.0, PI),
        scale: each(w.scale, 1.0, 0.0, MAX_WARP_SCALE),
        squareness: fin(w.squareness, 0.0).clamp(0.0, 1.0),
    }
}
