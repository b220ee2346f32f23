// The prepass and shadow-pass fragment shader of BadfMaterial: Bevy's default prepass fragment
// (bevy_pbr/src/prepass/prepass.wgsl: normals, motion vectors, unclipped depth), plus the alpha
// mask of material::BadfSurface, so masked fragments leave no depth, normal or shadow, and its
// normal map's normal (with SURFACE_CURVATURE_FROM_NORMAL_MAP), so κ sees surface detail. Bevy runs
// it where its own would run, and for a masked material's depth-only and shadow passes.

#import bevy_pbr::prepass_io::{VertexOutput, FragmentOutput}
#ifdef MOTION_VECTOR_PREPASS
#import bevy_pbr::prepass_bindings
#import bevy_pbr::mesh_view_bindings::view
#endif
#ifdef BADF_ALPHA_MASK
#import bevy_badf::surface::{base_color, masked}
#endif
#ifdef BADF_NORMAL_MAP
#import bevy_badf::codes::SURFACE_CURVATURE_FROM_NORMAL_MAP
#import bevy_badf::surface::{mapped_normal, normal_map_texel}
#import bevy_badf::bindings::surface
#endif

// Discards a fragment the mask cuts out (base alpha below the cut-off).
fn alpha_discard(in: VertexOutput) {
#ifdef BADF_ALPHA_MASK
#ifdef VERTEX_UVS_A
    let uv = in.uv;
    let has_uv = true;
#else
    let uv = vec2<f32>(0.0);
    let has_uv = false;
#endif
#ifdef VERTEX_COLORS
    let vertex_color = in.color;
#else
    let vertex_color = vec4<f32>(1.0);
#endif
    if masked(base_color(uv, has_uv, vertex_color).a) {
        discard;
    }
#endif
}

#ifdef PREPASS_FRAGMENT
@fragment
fn fragment(in: VertexOutput, @builtin(front_facing) is_front: bool) -> FragmentOutput {
#ifdef NORMAL_PREPASS
    var normal = in.world_normal;
#ifdef BADF_NORMAL_MAP
#ifdef VERTEX_TANGENTS
#ifdef VERTEX_UVS_A
    // The mapped normal, so the curvature pass sees the surface's detail (sampled before any
    // discard: textureSample needs uniform control flow).
    let texel = normal_map_texel(in.uv);
    if (surface.flags & SURFACE_CURVATURE_FROM_NORMAL_MAP) != 0u {
        normal = normalize(mapped_normal(in.world_normal, in.world_tangent, texel));
    }
#endif
#endif
#endif
#endif
    alpha_discard(in);
    var out: FragmentOutput;

#ifdef NORMAL_PREPASS
    // A back face (drawn only when double-sided) turned towards the viewer, as the main pass
    // shades it (Bevy's prepass.wgsl does not flip; StandardMaterial's pbr_prepass.wgsl does,
    // through prepare_world_normal), so κ is that of the surface seen.
    if !is_front {
        normal = -normal;
    }
    out.normal = vec4(normal * 0.5 + vec3(0.5), 1.0);
#endif

#ifdef UNCLIPPED_DEPTH_ORTHO_EMULATION
    out.frag_depth = in.unclipped_depth;
#endif

#ifdef MOTION_VECTOR_PREPASS
    let clip_position_t = view.unjittered_clip_from_world * in.world_position;
    let clip_position = clip_position_t.xy / clip_position_t.w;
    let previous_clip_position_t = prepass_bindings::previous_view_uniforms.clip_from_world * in.previous_world_position;
    let previous_clip_position = previous_clip_position_t.xy / previous_clip_position_t.w;
    out.motion_vector = (clip_position - previous_clip_position) * vec2(0.5, -0.5);
#endif

#ifdef DEFERRED_PREPASS
    // BADF materials draw forward (Material::opaque_render_method); never reached.
    out.deferred = vec4(0u);
    out.deferred_lighting_pass_id = 0u;
#endif
    return out;
}
#else
@fragment
fn fragment(in: VertexOutput) {
    alpha_discard(in);
}
#endif
