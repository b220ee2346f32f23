// The crate's vertex output: Bevy's bevy_pbr::forward_io::VertexOutput, location for
// location, plus what is constant over a draw (flat): its keyed entry (keys.wgsl) and
// its frame (scene_table entity_frame.wgsl) and its layer overrides (overrides.wgsl), found
// once per draw instead of per fragment.
#define_import_path bevy_badf::vertex_io

struct BadfVertexOutput {
    @builtin(position) position: vec4<f32>,
    @location(0) world_position: vec4<f32>,
    @location(1) world_normal: vec3<f32>,
#ifdef VERTEX_UVS_A
    @location(2) uv: vec2<f32>,
#endif
#ifdef VERTEX_UVS_B
    @location(3) uv_b: vec2<f32>,
#endif
#ifdef VERTEX_TANGENTS
    @location(4) world_tangent: vec4<f32>,
#endif
#ifdef VERTEX_COLORS
    @location(5) color: vec4<f32>,
#endif
#ifdef VERTEX_OUTPUT_INSTANCE_INDEX
    @location(6) @interpolate(flat) instance_index: u32,
#endif
#ifdef VISIBILITY_RANGE_DITHER
    @location(7) @interpolate(flat) visibility_range_dither: i32,
#endif
    // This draw's keyed layers for this view (keys.wgsl, keyed_entry: where, and what they
    // change; 0: none).
    @location(8) @interpolate(flat) keyed_at: u32,
    @location(9) @interpolate(flat) keyed_fields: vec4<u32>,
#ifdef BADF_ENTITY_FRAMES
    // This draw's frame, packed (entity_frame.wgsl, draw_frame). (No field name here may end
    // in a digit: naga's namer appends `_` to such names when naga_oil writes an imported
    // module back, and the field is then not found.)
    @location(10) @interpolate(flat) draw_frame: vec4<f32>,
#endif
    // This draw's layer overrides (overrides.wgsl, draw_overrides; 0: none).
    @location(11) @interpolate(flat) draw_overrides: u32,
#ifdef BADF_FACE_SHADOW
    // The mesh's face axes (+Y up, +Z forward) for the face shadows, octahedral-encoded (up.xy,
    // forward.xy; layer_textures.wgsl): in world space, and in the draw frame's space.
    @location(12) @interpolate(flat) face_world: vec4<f32>,
    @location(13) @interpolate(flat) face_frame: vec4<f32>,
#endif
}
