// Mirrors src/model/layer.rs and src/model/shape.rs: the parametrization u = angle(d, l) of
// Eq. 4, the shape features of Eqs. 7–8 and the blends of Eq. 2.
#define_import_path bevy_badf::layer

#import bevy_badf::types::{BadfLayer, KeyedEntry}
#import bevy_badf::codes::{
    BLEND_ADD, BLEND_ALPHA, BLEND_MULTIPLY, BLEND_SUBTRACT, MAX_TRANSITION_ARGUMENT,
    SHADING_SCREEN, SHADING_SPECULAR,
}
#ifdef BADF_WARP
#ifdef VERTEX_TANGENTS
#import bevy_badf::warp::{TangentFrame, warped_angle}
#endif
#endif
#ifdef BADF_LAYER_TEXTURES
#import bevy_badf::layer_textures::TexturePoint
#endif
#ifdef BADF_FACE_SHADOW
#import bevy_badf::layer_textures::face_u
#import bevy_badf::codes::FACE_SLOT_SHIFT
#endif
#ifdef BADF_LIT
#import bevy_badf::scene_lights::{LightSample, Surface}
#import bevy_pbr::clustered_forward::ClusterableObjectIndexRanges
#endif

// A layer's colour c(κ) and warp T(κ) at curvature κ (Eqs. 7–8).
struct ShapeAt {
    color: vec4<f32>,
    warp: f32,
}

// λ = 1/(1 + e^(−2x)) = ½ + ½ tanh(x) for x = κ s clamped: never NaN (κ is finite).
fn shape_at(layer: BadfLayer, kappa: f32) -> ShapeAt {
    let s = layer.shape.x;
    let x = select(clamp(kappa * s, -MAX_TRANSITION_ARGUMENT, MAX_TRANSITION_ARGUMENT), 0.0, s == 0.0);
    let lambda = 1.0 / (1.0 + exp(-2.0 * x));
    var out: ShapeAt;
    out.color = layer.concave + (layer.color - layer.concave) * lambda;
    out.warp = (2.0 * lambda - 1.0) * layer.shape.y;
    return out;
}

// Normal, view and reflected view of a shading point, in world and (if needed) view space.
struct Geometry {
    n: vec3<f32>,
    v: vec3<f32>,
    n_view: vec3<f32>,
    view_from_world: mat3x3<f32>,
    // The draw's keyed layers for this view, blended on the CPU (keys.wgsl, keyed_entry;
    // at 0: none, the base values are drawn).
    keyed: KeyedEntry,
#ifdef BADF_KEYS
#ifndef BADF_KEYS_PER_DRAW
    // The key weights w_k(ω), w_0 … w_3 and w_4 … w_7, looked up per pixel.
    key_weights_a: vec4<f32>,
    key_weights_b: vec4<f32>,
#endif
#endif
#ifdef BADF_ENTITY_FRAMES
    // The normal and view vector in the space the frame-lit layers' lights are in (by the
    // draw's frame: its entity's IlluminationFrameSource, else its material's).
    frame_n: vec3<f32>,
    frame_v: vec3<f32>,
#endif
#ifdef BADF_WARP
#ifdef VERTEX_TANGENTS
    // The warps' tangent frame in world space, and in the draw frame's space (carried as n
    // and v are).
    tangents: TangentFrame,
#ifdef BADF_ENTITY_FRAMES
    frame_tangents: TangentFrame,
#endif
#ifdef BADF_VIEW_SPACE
    // In view space, for warped screen layers (whose light is in view space).
    view_tangents: TangentFrame,
#endif
#endif
#endif
    // The view-centred mean curvature κ from the curvature pass (only with BADF_SHAPE).
    kappa: f32,
#ifdef BADF_LAYER_TEXTURES
    // Where the layers' textures are read.
    textures: TexturePoint,
#endif
    // The draw's layer overrides (overrides::draw_overrides; 0: none).
    overrides: u32,
#ifdef BADF_BASE_COLOR
    // The surface's base colour, display-referred sRGB, straight alpha (material::BadfSurface).
    base: vec4<f32>,
#endif
#ifdef BADF_LIT
    // The shading point for scene lights, the lights of its cluster, and the sun there
    // (looked up once per fragment, with its shadow, for every layer bound to it).
    surface: Surface,
    ranges: ClusterableObjectIndexRanges,
    sun: LightSample,
#endif
}

#ifdef BADF_WARP
#ifdef VERTEX_TANGENTS
// u' of a warped frame-lit layer (Warp::warped_angle): in the draw frame's space for a
// diffuse or specular layer, in view space for a screen one (with the view-space normal and
// tangent; any screen layer turns BADF_VIEW_SPACE on).
fn warped_layer_angle(layer: BadfLayer, g: Geometry) -> f32 {
#ifdef BADF_ENTITY_FRAMES
    if layer.mode.x != SHADING_SCREEN {
        var d = g.frame_n;
        if layer.mode.x == SHADING_SPECULAR {
            d = 2.0 * dot(g.frame_n, g.frame_v) * g.frame_n - g.frame_v;
        }
        return warped_angle(layer, d, layer.light.xyz, g.frame_n, g.frame_tangents);
    }
#endif
#ifdef BADF_VIEW_SPACE
    return warped_angle(layer, g.n_view, layer.light.xyz, g.n_view, g.view_tangents);
#else
    return 0.0;
#endif
}
#endif
#endif

#ifdef BADF_FACE_SHADOW
// Whether `layer` has a bound face shadow map and the fragment UVs (else its u is Eq. 4's).
fn face_shadowed(layer: BadfLayer, g: Geometry) -> bool {
    return ((layer.textures.x >> FACE_SLOT_SHIFT) & 15u) != 0u && g.textures.has_uv
        && layer.mode.x != SHADING_SCREEN;
}
#endif

// u ∈ [0, π]: the angle between the layer's d and its light, atan2(|d × l|, d · l); a warped
// layer's u' where the mesh has tangents.
fn layer_angle(layer: BadfLayer, g: Geometry) -> f32 {
#ifdef BADF_FACE_SHADOW
    if face_shadowed(layer, g) {
        let t = g.textures;
        return face_u(layer, layer.light.xyz, t.face_up_frame, t.face_forward_frame, t);
    }
#endif
#ifdef BADF_WARP
#ifdef VERTEX_TANGENTS
    if layer.warp_square.y != 0.0 && g.tangents.valid {
        return warped_layer_angle(layer, g);
    }
#endif
#endif
    // A screen layer (the only kind without BADF_ENTITY_FRAMES, which any diffuse or
    // specular layer turns on): d is the view-space normal, l in view space.
    var d = g.n_view;
#ifdef BADF_ENTITY_FRAMES
    if layer.mode.x != SHADING_SCREEN {
        // A frame-lit layer: d in the space of the prepared light (the draw's frame).
        d = g.frame_n;
        if layer.mode.x == SHADING_SPECULAR {
            d = 2.0 * dot(g.frame_n, g.frame_v) * g.frame_n - g.frame_v;
        }
    }
#endif
    let l = layer.light.xyz;
    return atan2(length(cross(d, l)), dot(d, l));
}

// u ∈ [0, π] for a scene light's world-space direction `l`: d is the world normal (diffuse)
// or reflected view (specular), or the view-space normal against `l` in view space (screen).
fn layer_angle_to(layer: BadfLayer, g: Geometry, l: vec3<f32>) -> f32 {
#ifdef BADF_FACE_SHADOW
    if face_shadowed(layer, g) {
        return face_u(layer, l, g.textures.face_up, g.textures.face_forward, g.textures);
    }
#endif
    var d = g.n;
    var light = l;
#ifdef BADF_SPECULAR
    if layer.mode.x == SHADING_SPECULAR {
        d = 2.0 * dot(g.n, g.v) * g.n - g.v;
    }
#endif
#ifdef BADF_WARP
#ifdef VERTEX_TANGENTS
    if layer.warp_square.y != 0.0 && g.tangents.valid {
        // Every kind in world space (a screen layer's d is the normal).
        return warped_angle(layer, d, l, g.n, g.tangents);
    }
#endif
#endif
#ifdef BADF_SCREEN
    if layer.mode.x == SHADING_SCREEN {
        d = g.n_view;
        light = g.view_from_world * l;
    }
#endif
    return atan2(length(cross(d, light)), dot(d, light));
}

// C_i = (ρ c) ⊙ C_{i−1}, clamped to [0, 1], for blend code `mode`; see model::Blend.
fn blend(below: vec4<f32>, c: vec4<f32>, mode: u32, rho: f32) -> vec4<f32> {
    let w = rho * c.a;
    var out = below;
    switch mode {
#ifdef BADF_BLEND_ADD
        case BLEND_ADD: {
            out = vec4<f32>(below.rgb + w * c.rgb, below.a);
        }
#endif
#ifdef BADF_BLEND_MULTIPLY
        case BLEND_MULTIPLY: {
            out = vec4<f32>(below.rgb * (1.0 + (rho * c.rgb - 1.0) * c.a), below.a);
        }
#endif
#ifdef BADF_BLEND_SUBTRACT
        case BLEND_SUBTRACT: {
            out = vec4<f32>(below.rgb - w * c.rgb, below.a);
        }
#endif
#ifdef BADF_BLEND_ALPHA
        case BLEND_ALPHA: {
            out = vec4<f32>(below.rgb + (c.rgb - below.rgb) * w, w + below.a * (1.0 - w));
        }
#endif
        default: {}
    }
    return clamp(out, vec4<f32>(0.0), vec4<f32>(1.0));
}
