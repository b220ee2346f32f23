// The types of a BadfMaterial's bindings (badf_bindings.wgsl), each mirroring its Rust
// uniform: BadfLayer ↔ material::BadfLayerUniform, BadfUniform ↔ material::BadfUniform,
// KeyLayer and BadfKeyTable ↔ material::KeyLayerUniform and material::BadfKeyTable,
// BadfSurface ↔ material::BadfSurfaceUniform. (As bevy_pbr's pbr_types.wgsl.)
#define_import_path bevy_badf::types

#import bevy_badf::codes::{MAX_KEY_ENTRIES, MAX_LAYERS}

// A draw's keyed layers at one view (keys.wgsl, keyed_entry): where they are and what they
// change.
struct KeyedEntry {
    // The first texel + 1 of the entry's layers in the scene table; 0: none (the base values
    // are drawn).
    at: u32,
    // Per layer i, 5 bits at bit 5·(i % 4) of fields[i / 4]: which of its values the keys
    // change (KEY_FIELD_*).
    fields: vec4<u32>,
}

// One layer; see material::BadfLayerUniform.
struct BadfLayer {
    // xyz: unit direction towards the light, in the layer's evaluation space.
    light: vec4<f32>,
    // (offset τ, cut-off width C, 1/sin²(C/2), exponent γ).
    profile: vec4<f32>,
    // Convex colour (the colour without shape features), display-referred sRGB, straight alpha.
    color: vec4<f32>,
    // (shading code SHADING_*, blend code BLEND_*, space code SPACE_*, hard step flag).
    mode: vec4<u32>,
    // Concave colour (the colour without shape features).
    concave: vec4<f32>,
    // (shape slope s, shape offset t (rad), 0, 0).
    shape: vec4<f32>,
    // (light source code LIGHT_SOURCE_*, channel, SCENE_* response flags, colour source code
    // COLOR_SOURCE_*).
    scene: vec4<u32>,
    // The warp (warp.wgsl): (translation along t, b, cos, sin of the rotation).
    warp_move: vec4<f32>,
    // (split along t, b, scale along t, b).
    warp_shape: vec4<f32>,
    // (squareness, 1 for a warped layer, 0, 0).
    warp_square: vec4<f32>,
    // The layer's textures (layer_textures.wgsl): (ramp slot + 1 | target << RAMP_TARGET_SHIFT
    // | axis << RAMP_AXIS_SHIFT, MatCap slot + 1, shift map slot + 1, mask map slot + 1).
    textures: vec4<u32>,
    // (depth axis near, 1 / ln(far / near), orientation exponent, shift amount (rad)).
    texture_params: vec4<f32>,
}

// The material's uniform; see material::BadfUniform.
struct BadfUniform {
    background: vec4<f32>,
    // The material frame's rotation, a unit quaternion (xyzw).
    frame_rotation: vec4<f32>,
    layer_count: u32,
    // The space of the frame's prepared lights (SPACE_*).
    frame_space: u32,
    layers: array<BadfLayer, MAX_LAYERS>,
}

struct KeyLayer {
    light: vec4<f32>,
    profile: vec4<f32>,
    color: vec4<f32>,
    concave: vec4<f32>,
    shape: vec4<f32>,
}

// A keyed material's key table (a uniform); see material::BadfKeyTable. Layer i at entry e is
// layers[e * MAX_LAYERS + i]: key direction e, or with a Depth axis key direction e % K at axis
// key e / K.
struct BadfKeyTable {
    main_light: vec4<f32>,
    count: u32,
    source: u32,
    keyed_layers: u32,
    // Per layer, which values some key changes (KEY_FIELD_*): layer i at fields[i / 4][i % 4].
    fields: array<vec4<u32>, 4>,
    layers: array<KeyLayer, MAX_KEY_ENTRIES>,
    // A Depth axis: (1, its keys M, the key directions K (0: none), 0); zero without one.
    axis: vec4<u32>,
    // (near, far, 1 / ln(far / near), 0), world units.
    axis_range: vec4<f32>,
    // The axis keys' positions s_m: key m at axis_at[m / 4][m % 4].
    axis_at: array<vec4<f32>, 2>,
}

// The surface inputs; see material::BadfSurfaceUniform.
struct BadfSurface {
    // Base colour factor, linear RGBA.
    base_color: vec4<f32>,
    // Emissive factor, linear RGB (w unused).
    emissive: vec4<f32>,
    // uv' = (uv_transform · (uv, 1)).xy for both textures.
    uv_transform: mat3x3<f32>,
    // AlphaMode::Mask's cut-off.
    alpha_cutoff: f32,
    // SURFACE_FOG: the camera's distance fog applies.
    flags: u32,
}
