// Mirrors src/model/color.rs: the sRGB transfer function.
#define_import_path bevy_badf::color

// sRGB-encoded values in [0, 1] → linear light.
fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    let lo = c / 12.92;
    let hi = pow((c + vec3<f32>(0.055)) / 1.055, vec3<f32>(2.4));
    return select(hi, lo, c <= vec3<f32>(0.04045));
}
