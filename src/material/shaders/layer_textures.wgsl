// Mirrors src/model/texture.rs and src/model/point.rs (Geometry::look, Geometry::shade): the
// layer textures — a ramp T(u/π, y), a MatCap in MToon 1.0's view frame, the shift and mask
// maps at the mesh's UVs — read from the material's four slots (material::layer_textures) at
// level 0.
#define_import_path bevy_badf::layer_textures

#if BADF_LAYER_TEXTURE_SLOTS > 0
#import bevy_badf::bindings::{layer_texture_0, layer_sampler_0}
#endif
#if BADF_LAYER_TEXTURE_SLOTS > 1
#import bevy_badf::bindings::{layer_texture_1, layer_sampler_1}
#endif
#if BADF_LAYER_TEXTURE_SLOTS > 2
#import bevy_badf::bindings::{layer_texture_2, layer_sampler_2}
#endif
#if BADF_LAYER_TEXTURE_SLOTS > 3
#import bevy_badf::bindings::{layer_texture_3, layer_sampler_3}
#endif
#import bevy_badf::codes::{PI, RAMP_AXIS_DEPTH, RAMP_AXIS_ORIENTATION, RAMP_AXIS_SHIFT}
#ifdef BADF_FACE_SHADOW
#import bevy_badf::codes::FACE_SLOT_SHIFT
#endif
#import bevy_badf::types::BadfLayer

// Where a fragment's layer textures are read: the textures' UVs (the mesh's first set under
// the surface's UV transform), the distance to the camera, n · v and the MatCap's coordinates.
struct TexturePoint {
    uv: vec2<f32>,
    has_uv: bool,
    distance: f32,
    n_dot_v: f32,
    matcap_uv: vec2<f32>,
#ifdef BADF_FACE_SHADOW
    // The mesh's face axes (up, forward) in world space and in the draw frame's space.
    face_up: vec3<f32>,
    face_forward: vec3<f32>,
    face_up_frame: vec3<f32>,
    face_forward_frame: vec3<f32>,
#endif
}

// The texel of slot `code` − 1 at `uv` (level 0, the slot's sampler), clamped to [0, 1]; white
// for code 0 (no texture).
fn layer_texel(code: u32, uv: vec2<f32>) -> vec4<f32> {
    var t = vec4<f32>(1.0);
    switch code {
#if BADF_LAYER_TEXTURE_SLOTS > 0
        case 1u: {
            t = textureSampleLevel(layer_texture_0, layer_sampler_0, uv, 0.0);
        }
#endif
#if BADF_LAYER_TEXTURE_SLOTS > 1
        case 2u: {
            t = textureSampleLevel(layer_texture_1, layer_sampler_1, uv, 0.0);
        }
#endif
#if BADF_LAYER_TEXTURE_SLOTS > 2
        case 3u: {
            t = textureSampleLevel(layer_texture_2, layer_sampler_2, uv, 0.0);
        }
#endif
#if BADF_LAYER_TEXTURE_SLOTS > 3
        case 4u: {
            t = textureSampleLevel(layer_texture_3, layer_sampler_3, uv, 0.0);
        }
#endif
        default: {}
    }
    return saturate(t);
}

// model::matcap_uv: with v towards the eye in view space, x = normalize(v.z, 0, −v.x) (the
// view's right where v has no horizontal part), y = v × x, m = (½ + ½ x·n, ½ − ½ y·n).
fn matcap_uv(n: vec3<f32>, v: vec3<f32>) -> vec2<f32> {
    let h = vec3<f32>(v.z, 0.0, -v.x);
    let len = length(h);
    let x = select(vec3<f32>(1.0, 0.0, 0.0), h / len, len > 0.0);
    let y = cross(v, x);
    return vec2<f32>(0.5 + 0.5 * dot(x, n), 0.5 - 0.5 * dot(y, n));
}

// model::RampAxis::coordinate: 0 (flat), log(d / near) · (1 / ln(far / near)) clamped (depth),
// |n · v|^r (orientation).
fn ramp_y(layer: BadfLayer, p: TexturePoint) -> f32 {
    let axis = (layer.textures.x >> RAMP_AXIS_SHIFT) & 3u;
    if axis == RAMP_AXIS_DEPTH {
        return saturate(log(max(p.distance, 1e-30) / layer.texture_params.x) * layer.texture_params.y);
    }
    if axis == RAMP_AXIS_ORIENTATION {
        return pow(min(abs(p.n_dot_v), 1.0), layer.texture_params.z);
    }
    return 0.0;
}

// The ramp's coordinates at u − warp (clamped to [0, π]).
fn ramp_uv(x: f32, layer: BadfLayer, p: TexturePoint) -> vec2<f32> {
    return vec2<f32>(clamp(x, 0.0, PI) / PI, ramp_y(layer, p));
}

// A unit vector in two numbers (octahedral: the vertex stage hands the face axes to the
// fragment stage in one flat vec4 each; exact to f32 rounding after oct_decode's normalize).
fn oct_encode(n: vec3<f32>) -> vec2<f32> {
    let p = n.xy / (abs(n.x) + abs(n.y) + abs(n.z));
    if n.z >= 0.0 {
        return p;
    }
    return (1.0 - abs(p.yx)) * select(vec2<f32>(-1.0), vec2<f32>(1.0), p >= vec2<f32>(0.0));
}

fn oct_decode(p: vec2<f32>) -> vec3<f32> {
    var n = vec3<f32>(p, 1.0 - abs(p.x) - abs(p.y));
    if n.z < 0.0 {
        n = vec3<f32>((1.0 - abs(n.yx)) * select(vec2<f32>(-1.0), vec2<f32>(1.0), n.xy >= vec2<f32>(0.0)), n.z);
    }
    return normalize(n);
}

#ifdef BADF_FACE_SHADOW
// A face shadow's u' = θ − π m + τ (model::FaceShadow, model::face_angle) for light `l` and the
// face axes `up`, `forward` (one space); `p.has_uv` is the caller's to check.
fn face_u(layer: BadfLayer, l: vec3<f32>, up: vec3<f32>, forward: vec3<f32>, p: TexturePoint) -> f32 {
    let f = normalize(forward - dot(forward, up) * up);
    let h = l - dot(l, up) * up;
    var theta = PI * 0.5;
    var uv = p.uv;
    if dot(h, h) >= 1e-24 {
        theta = atan2(length(cross(f, h)), dot(f, h));
        if dot(h, cross(f, up)) < 0.0 {
            uv = vec2<f32>(1.0 - uv.x, uv.y);
        }
    }
    let m = layer_texel((layer.textures.x >> FACE_SLOT_SHIFT) & 15u, uv).r;
    return theta - PI * m + layer.profile.x;
}
#endif
