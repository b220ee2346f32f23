// Mirrors src/material/surface.rs: the textured model's base colour (factor × texture × vertex
// colour, linear), its alpha cut-off, its emissive colour (factor × texture, linear), its
// normal map, and whether fog applies.
#define_import_path bevy_badf::surface

#import bevy_badf::bindings::surface
#ifdef BADF_BASE_COLOR_TEXTURE
#import bevy_badf::bindings::{base_color_sampler, base_color_texture}
#endif
#ifdef BADF_EMISSIVE_TEXTURE
#import bevy_badf::bindings::{emissive_sampler, emissive_texture}
#endif
#ifdef BADF_NORMAL_MAP
#import bevy_badf::codes::SURFACE_FLIP_NORMAL_MAP_Y
#import bevy_badf::bindings::{normal_map_sampler, normal_map_texture}

// The normal map's texel at `uv` (sampled in uniform control flow).
fn normal_map_texel(uv: vec2<f32>) -> vec3<f32> {
    return textureSample(normal_map_texture, normal_map_sampler, surface_uv(uv)).rgb;
}

// The mapped normal (mikktspace, as Bevy's apply_normal_mapping): Nt = 2 texel − 1 (green
// flipped with SURFACE_FLIP_NORMAL_MAP_Y), then normalize(Nt.x T + Nt.y B + Nt.z N) with the
// interpolated world normal and tangent, not renormalized, and B = t.w (N × T).
fn mapped_normal(world_normal: vec3<f32>, world_tangent: vec4<f32>, texel: vec3<f32>) -> vec3<f32> {
    let n = world_normal;
    let t = world_tangent.xyz;
    let b = world_tangent.w * cross(n, t);
    var nt = texel * 2.0 - 1.0;
    if (surface.flags & SURFACE_FLIP_NORMAL_MAP_Y) != 0u {
        nt.y = -nt.y;
    }
    return nt.x * t + nt.y * b + nt.z * n;
}
#endif

// The texture coordinate of the mesh's first UV set under the UV transform.
fn surface_uv(uv: vec2<f32>) -> vec2<f32> {
    return (surface.uv_transform * vec3<f32>(uv, 1.0)).xy;
}

// Base colour, linear RGBA: the factor × the texture at `uv` (with BADF_BASE_COLOR_TEXTURE and
// `has_uv`) × `vertex_color` (white without vertex colours). Sampled in uniform control flow
// (before any discard), as textureSample requires.
fn base_color(uv: vec2<f32>, has_uv: bool, vertex_color: vec4<f32>) -> vec4<f32> {
    var base = surface.base_color * vertex_color;
#ifdef BADF_BASE_COLOR_TEXTURE
    let texel = textureSample(base_color_texture, base_color_sampler, surface_uv(uv));
    if has_uv {
        base = base * texel;
    }
#endif
    return base;
}

// Whether a fragment of base alpha `alpha` is cut out (AlphaMode::Mask).
fn masked(alpha: f32) -> bool {
    return alpha < surface.alpha_cutoff;
}

// Emissive radiance, linear RGB: the factor × the texture at `uv` (with BADF_EMISSIVE_TEXTURE
// and `has_uv`).
fn emissive(uv: vec2<f32>, has_uv: bool) -> vec3<f32> {
    var e = surface.emissive.rgb;
#ifdef BADF_EMISSIVE_TEXTURE
    let texel = textureSample(emissive_texture, emissive_sampler, surface_uv(uv));
    if has_uv {
        e = e * texel.rgb;
    }
#endif
    return e;
}
