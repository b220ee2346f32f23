// The fragment shader of BadfMaterial, in three stages as pbr.wgsl's: inputs (the textured
// surface, material::BadfSurface, and the shading geometry, mirroring material::eval_prepared),
// the composite (bevy_badf::badf), and the output (the BADF composite in linear light — for the
// authored output, as the stimulus the camera shows as it: crate::output — plus the surface's
// emission and the camera's fog; on LDR views, through the camera's display transform).

#import bevy_pbr::forward_io::VertexOutput
#import bevy_pbr::mesh_view_bindings::view
#import bevy_badf::badf::composite
#import bevy_badf::color::{linear_to_srgb, srgb_to_linear}
#ifdef BADF_SURFACE
#import bevy_badf::surface::{base_color, emissive, masked}
#endif
#ifdef BADF_NORMAL_MAP
#import bevy_badf::surface::{mapped_normal, normal_map_texel}
#endif
#ifdef DISTANCE_FOG
#import bevy_badf::codes::SURFACE_FOG
#import bevy_badf::fog::apply_fog
#import bevy_badf::bindings::surface
#endif
#ifdef BADF_OUTPUT_INVERSE
#import bevy_badf::output::authored_stimulus
#endif
#ifdef TONEMAP_IN_SHADER
#import bevy_core_pipeline::tonemapping::{tone_mapping, screen_space_dither}
#import bevy_render::maths::powsafe
#endif
#import bevy_badf::frame::safe_normalize
#import bevy_badf::layer::Geometry
#import bevy_badf::overrides::draw_overrides
#import bevy_badf::types::KeyedEntry
#ifndef BADF_VERTEX
#import bevy_badf::keys::draw_keyed_entry
#endif
#ifdef BADF_VERTEX
#import bevy_badf::vertex_io::BadfVertexOutput
#endif
#ifdef BADF_ENTITY_FRAMES
#import bevy_badf::entity_frame::{in_draw_frame, in_draw_frame_dir}
#endif
#ifdef BADF_WARP
#ifdef VERTEX_TANGENTS
#import bevy_badf::warp::{TangentFrame, tangent_frame}
#endif
#endif
#ifdef BADF_KEYS
#ifndef BADF_KEYS_PER_DRAW
#import bevy_badf::keys::{key_weights_at, pixel_key_direction, weights_as_vec4s}
#ifdef BADF_KEYS_DEPTH
#import bevy_badf::keys::depth_key_weights
#endif
#endif
#endif
#ifdef BADF_DEBUG_CURVATURE
#import bevy_badf::curvature::colormap::debug_color
#endif
#ifdef BADF_LIT
#import bevy_pbr::clustered_forward::{unpack_clusterable_object_index_ranges, view_fragment_cluster_index}
#import bevy_pbr::mesh_bindings::mesh
#import bevy_pbr::mesh_types::MESH_FLAGS_SHADOW_RECEIVER_BIT
#import bevy_badf::scene_lights::{reference_illuminance, sun_sample}
#endif

#ifdef BADF_READS_CURVATURE
#import bevy_badf::bindings::curvature_texture
#endif
#ifdef BADF_LAYER_TEXTURES
#import bevy_badf::surface::surface_uv
#ifdef BADF_MATCAP
#import bevy_badf::layer_textures::matcap_uv
#endif
#ifdef BADF_FACE_SHADOW
#import bevy_badf::layer_textures::oct_decode
#endif
#endif

#ifdef BADF_VERTEX
alias FragmentIn = BadfVertexOutput;
#else
alias FragmentIn = VertexOutput;
#endif

// What the textured surface gives the fragment, sampled before anything else (textureSample
// needs uniform control flow).
struct SurfaceSamples {
    // Linear base colour and alpha (material::BadfSurface::base_color × texture × vertex colour).
    base: vec4<f32>,
    // Linear emission.
    emitted: vec3<f32>,
    // The normal map's texel, tangent space.
    normal_texel: vec3<f32>,
}

// Stage 1a: the surface's textures at this fragment (base colour, emission, normal map).
fn sample_surface(in: FragmentIn) -> SurfaceSamples {
    var s: SurfaceSamples;
    s.base = vec4<f32>(1.0);
#ifdef BADF_SURFACE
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
#ifdef BADF_BASE_COLOR
    s.base = base_color(uv, has_uv, vertex_color);
#endif
#ifdef BADF_EMISSIVE
    s.emitted = emissive(uv, has_uv);
#endif
#ifdef BADF_NORMAL_MAP
    s.normal_texel = normal_map_texel(uv);
#endif
#endif
    return s;
}

// Stage 1b: the shading geometry — n (mapped, facing the viewer), v, the base colour as the
// layers take it, the view-space normal, the draw's frame, the key weights, κ and the scene
// lights' shading point.
fn shading_geometry(in: FragmentIn, is_front: bool, s: SurfaceSamples) -> Geometry {
    // The camera's backward axis (+Z of view space) in world space.
    let back = safe_normalize(view.world_from_view[2].xyz, vec3<f32>(0.0, 0.0, 1.0));
    var to_eye = back;
    if view.clip_from_view[3][3] != 1.0 {
        // Perspective: towards the camera's position.
        to_eye = view.world_position - in.world_position.xyz;
    }
    let v = safe_normalize(to_eye, back);
    var n = safe_normalize(in.world_normal, v);
#ifdef BADF_NORMAL_MAP
#ifdef VERTEX_TANGENTS
#ifdef VERTEX_UVS_A
    // The mapped normal (without UVs or tangents: the geometric one).
    n = safe_normalize(mapped_normal(in.world_normal, in.world_tangent, s.normal_texel), n);
#endif
#endif
#endif
    if !is_front {
        n = -n;
    }
    var g: Geometry;
    g.n = n;
    g.v = v;
#ifdef BADF_VERTEX
    // The draw's overrides, found once per draw in the vertex stage.
    g.overrides = in.draw_overrides;
#else
    g.overrides = draw_overrides(in.instance_index);
#endif
#ifdef BADF_BASE_COLOR
    // The base colour as the layers take it: display-referred sRGB.
    g.base = vec4<f32>(linear_to_srgb(saturate(s.base.rgb)), saturate(s.base.a));
#endif
#ifdef BADF_VIEW_SPACE
    let view_from_world = mat3x3<f32>(
        view.view_from_world[0].xyz,
        view.view_from_world[1].xyz,
        view.view_from_world[2].xyz,
    );
    g.view_from_world = view_from_world;
    g.n_view = view_from_world * n;
#endif
#ifdef BADF_ENTITY_FRAMES
    // n and v in the space of the material's prepared lights, by the draw's frame (its own
    // or its material's; found once per draw in the vertex stage).
    let framed = in_draw_frame(in.draw_frame, n, v);
    g.frame_n = framed[0];
    g.frame_v = framed[1];
#endif
    set_tangents(&g, in);
    set_texture_point(&g, in);
#ifdef BADF_VERTEX
    // The draw's keyed layers at this view, found in the vertex stage.
    g.keyed = KeyedEntry(in.keyed_at, in.keyed_fields);
#else
    g.keyed = draw_keyed_entry(in.instance_index);
#endif
#ifdef BADF_KEYS
#ifndef BADF_KEYS_PER_DRAW
#ifdef BADF_KEYS_DEPTH
    // ω from this pixel's view vector (if the keys have directions), s from its distance.
    let w = weights_as_vec4s(depth_key_weights(v, in.world_position.xyz, in.instance_index, g.keyed));
#else
    // ω from this pixel's view vector.
    let w = weights_as_vec4s(key_weights_at(pixel_key_direction(v, in.instance_index)));
#endif
    g.key_weights_a = w[0];
    g.key_weights_b = w[1];
#endif
#endif
#ifdef BADF_READS_CURVATURE
    g.kappa = textureLoad(curvature_texture, vec2<i32>(floor(in.position.xy)), 0).r;
#endif
#ifdef BADF_LIT
    set_scene_point(&g, in);
#endif
    return g;
}

// Stage 1b′: with warped layers on a mesh with tangents, the warps' tangent frame at the
// shaded normal, and carried into the draw frame's space and view space (else nothing).
fn set_tangents(g: ptr<function, Geometry>, in: FragmentIn) {
#ifdef BADF_WARP
#ifdef VERTEX_TANGENTS
    (*g).tangents = tangent_frame((*g).n, in.world_tangent);
#ifdef BADF_ENTITY_FRAMES
    let framed_tangent = in_draw_frame_dir(in.draw_frame, (*g).tangents.t);
    (*g).frame_tangents = TangentFrame(framed_tangent, (*g).tangents.w, (*g).tangents.valid);
#endif
#ifdef BADF_VIEW_SPACE
    let view_tangent = (*g).view_from_world * (*g).tangents.t;
    (*g).view_tangents = TangentFrame(view_tangent, (*g).tangents.w, (*g).tangents.valid);
#endif
#endif
#endif
}

// Stage 1b″: with layer textures, where they are read — the UVs, the distance to the camera,
// n · v and the MatCap's view-space coordinates (else nothing).
fn set_texture_point(g: ptr<function, Geometry>, in: FragmentIn) {
#ifdef BADF_LAYER_TEXTURES
#ifdef VERTEX_UVS_A
    (*g).textures.uv = surface_uv(in.uv);
    (*g).textures.has_uv = true;
#endif
    (*g).textures.distance = distance(in.world_position.xyz, view.world_position);
    (*g).textures.n_dot_v = dot((*g).n, (*g).v);
#ifdef BADF_MATCAP
    let view_from_world = mat3x3<f32>(
        view.view_from_world[0].xyz,
        view.view_from_world[1].xyz,
        view.view_from_world[2].xyz,
    );
    (*g).textures.matcap_uv = matcap_uv(view_from_world * (*g).n, view_from_world * (*g).v);
#endif
#ifdef BADF_FACE_SHADOW
    (*g).textures.face_up = oct_decode(in.face_world.xy);
    (*g).textures.face_forward = oct_decode(in.face_world.zw);
    (*g).textures.face_up_frame = oct_decode(in.face_frame.xy);
    (*g).textures.face_forward_frame = oct_decode(in.face_frame.zw);
#endif
#endif
}

#ifdef BADF_LIT
// Stage 1c: where the scene lights are evaluated — the fragment, its view depth and its
// cluster — and the sun there (looked up once per fragment, with its shadow).
fn set_scene_point(g: ptr<function, Geometry>, in: FragmentIn) {
    (*g).surface.position = in.world_position;
    (*g).surface.normal = (*g).n;
    (*g).surface.view_z = dot(vec4<f32>(view.view_from_world[0].z, view.view_from_world[1].z,
        view.view_from_world[2].z, view.view_from_world[3].z), in.world_position);
    (*g).surface.frag = in.position.xy;
    (*g).surface.receives = (mesh[in.instance_index].flags & MESH_FLAGS_SHADOW_RECEIVER_BIT) != 0u;
    (*g).surface.reference_illuminance = reference_illuminance();
#ifdef BADF_CLUSTERED
    let is_orthographic = view.clip_from_view[3].w == 1.0;
    (*g).ranges = unpack_clusterable_object_index_ranges(
        view_fragment_cluster_index(in.position.xy, (*g).surface.view_z, is_orthographic));
#endif
#ifdef BADF_SUN
    (*g).sun = sun_sample((*g).surface, true);
#endif
}
#endif

// Stage 3: the composite `c` (display-referred sRGB, straight alpha) as the view's colour —
// linear light, the authored output's inverse, emission, fog, and on LDR views the camera's
// display transform and dither.
fn main_pass_output(in: FragmentIn, c: vec4<f32>, s: SurfaceSamples) -> vec4<f32> {
    var out = vec4<f32>(srgb_to_linear(c.rgb), c.a);
#ifdef BADF_OUTPUT_INVERSE
    // The authored colour, as the stimulus the camera's display transform shows as it.
    out = vec4<f32>(authored_stimulus(out.rgb), out.a);
#endif
#ifdef BADF_EMISSIVE
    // Emission in linear light, after the composite and unclamped (HDR: bloom sees it).
    out = vec4<f32>(out.rgb + s.emitted, out.a);
#endif
#ifdef DISTANCE_FOG
    // The camera's distance fog, as on a StandardMaterial.
    if (surface.flags & SURFACE_FOG) != 0u {
        out = apply_fog(out, in.world_position.xyz, in.position.xy);
    }
#endif
#ifdef TONEMAP_IN_SHADER
    // An LDR view: its display transform runs here, as in a StandardMaterial's fragment
    // (BADF_OUTPUT_AS_AUTHORED: the authored colour is what it would give back).
#ifndef BADF_OUTPUT_AS_AUTHORED
    out = tone_mapping(out, view.color_grading);
#endif
#ifdef DEBAND_DITHER
    var dithered = powsafe(out.rgb, 1.0 / 2.2);
    dithered += screen_space_dither(in.position.xy);
    out = vec4<f32>(powsafe(dithered, 2.2), out.a);
#endif
#endif
    return out;
}

@fragment
fn fragment(in: FragmentIn, @builtin(front_facing) is_front: bool) -> @location(0) vec4<f32> {
    // Stage 1: inputs.
    let s = sample_surface(in);
#ifdef BADF_SURFACE
#ifdef BADF_ALPHA_MASK
    if masked(s.base.a) {
        discard;
    }
#endif
#endif
    let g = shading_geometry(in, is_front, s);
#ifdef BADF_DEBUG_CURVATURE
    return vec4<f32>(srgb_to_linear(debug_color(g.kappa)), 1.0);
#else
    // Stage 2: the composite of the layers (Eq. 2–4), then stage 3: the output.
    return main_pass_output(in, composite(g), s);
#endif
}
