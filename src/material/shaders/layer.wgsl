// Mirrors src/model/layer.rs: the parametrization u = angle(d, l) of Eq. 4 and the blends of
// Eq. 2.
#define_import_path bevy_badf::layer

// One layer; see model::PreparedLayer.
struct BadfLayer {
    // xyz: unit direction towards the light, in the layer's evaluation space.
    light: vec4<f32>,
    // (offset τ, cut-off width C, 1/sin²(C/2), exponent γ).
    profile: vec4<f32>,
    // Colour, display-referred sRGB, straight alpha.
    color: vec4<f32>,
    // (shading: 0 diffuse / 1 specular / 2 screen, blend: 0 add / 1 multiply / 2 subtract /
    //  3 alpha, space: 0 world / 1 view, hard step flag).
    mode: vec4<u32>,
}

// Normal, view and reflected view of a shading point, in world and (if needed) view space.
struct Geometry {
    n: vec3<f32>,
    v: vec3<f32>,
    n_view: vec3<f32>,
    view_from_world: mat3x3<f32>,
    // The key direction ω (only with BADF_KEYS).
    omega: vec3<f32>,
}

// u ∈ [0, π]: the angle between the layer's d and its light, atan2(|d × l|, d · l).
fn layer_angle(layer: BadfLayer, g: Geometry) -> f32 {
    var d = g.n;
#ifdef BADF_VIEW_SPACE
    if layer.mode.z == 1u {
        d = g.n_view;
    }
#endif
#ifdef BADF_SPECULAR
    if layer.mode.x == 1u {
        let r = 2.0 * dot(g.n, g.v) * g.n - g.v;
        d = r;
#ifdef BADF_VIEW_SPACE
        if layer.mode.z == 1u {
            d = g.view_from_world * r;
        }
#endif
    }
#endif
#ifdef BADF_SCREEN
    if layer.mode.x == 2u {
        d = g.n_view;
    }
#endif
    let l = layer.light.xyz;
    return atan2(length(cross(d, l)), dot(d, l));
}

// C_i = (ρ c) ⊙ C_{i−1}, clamped to [0, 1]; see model::Blend.
fn blend(below: vec4<f32>, layer: BadfLayer, rho: f32) -> vec4<f32> {
    let c = layer.color;
    let w = rho * c.a;
    var out = below;
    switch layer.mode.y {
#ifdef BADF_BLEND_ADD
        case 0u: {
            out = vec4<f32>(below.rgb + w * c.rgb, below.a);
        }
#endif
#ifdef BADF_BLEND_MULTIPLY
        case 1u: {
            out = vec4<f32>(below.rgb * (1.0 + (rho * c.rgb - 1.0) * c.a), below.a);
        }
#endif
#ifdef BADF_BLEND_SUBTRACT
        case 2u: {
            out = vec4<f32>(below.rgb - w * c.rgb, below.a);
        }
#endif
#ifdef BADF_BLEND_ALPHA
        case 3u: {
            out = vec4<f32>(below.rgb + (c.rgb - below.rgb) * w, w + below.a * (1.0 - w));
        }
#endif
        default: {}
    }
    return clamp(out, vec4<f32>(0.0), vec4<f32>(1.0));
}
