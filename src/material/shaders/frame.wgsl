// Mirrors src/model/frame.rs: directions without NaN, and the view direction.
#define_import_path bevy_badf::frame

// Normalizes `v`, or returns `fallback` when its length is zero or not finite (glam's
// `normalize_or`, which the model and the f32 mirror use); never a NaN.
fn safe_normalize(v: vec3<f32>, fallback: vec3<f32>) -> vec3<f32> {
    let len2 = dot(v, v);
    // `len2 <= 3.4e38` is false for +inf and NaN.
    if len2 > 0.0 && len2 <= 3.4e38 {
        return v * (1.0 / sqrt(len2));
    }
    return fallback;
}
