//! The curvature debug view's diverging colour map (mirrored by `shaders/colormap.wgsl`):
//! white at κ = 0, red towards convex, blue towards concave.

/// Colour at full convexity (display-referred sRGB).
pub const CONVEX: [f64; 3] = [0.85, 0.2, 0.1];
/// Colour at full concavity (display-referred sRGB).
pub const CONCAVE: [f64; 3] = [0.1, 0.3, 0.85];

/// The debug colour of κ (display-referred sRGB in `[0, 1]`): `t = κ / (1 + |κ|)` mixes white
/// towards [`CONVEX`] (t > 0) or [`CONCAVE`] (t < 0); κ = 1 is half-way. NaN is white.
pub fn debug_color(kappa: f64) -> [f64; 3] {
    if kappa.is_nan() {
        return [1.0; 3];
    }
    let t = if kappa.is_infinite() {
        kappa.signum()
    } else {
        kappa / (1.0 + kappa.abs())
    };
    let end = if t >= 0.0 { CONVEX } else { CONCAVE };
    end.map(|e| 1.0 + (e - 1.0) * t.abs())
}
