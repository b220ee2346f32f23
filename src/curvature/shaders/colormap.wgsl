// Mirrors src/curvature/colormap.rs: the curvature debug view's diverging colour map.
#define_import_path bevy_badf::curvature::colormap

const CONVEX: vec3<f32> = vec3<f32>(0.85, 0.2, 0.1);
const CONCAVE: vec3<f32> = vec3<f32>(0.1, 0.3, 0.85);

// Display-referred sRGB: white at κ = 0, t = κ / (1 + |κ|) towards CONVEX or CONCAVE.
fn debug_color(kappa: f32) -> vec3<f32> {
    let t = kappa / (1.0 + abs(kappa));
    let end = select(CONCAVE, CONVEX, t >= 0.0);
    return 1.0 + (end - 1.0) * abs(t);
}
