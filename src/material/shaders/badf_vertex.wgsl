// The vertex shader of BadfMaterials with per-draw values (BADF_VERTEX: keys whose direction ω
// is constant per draw, BADF_KEYS_PER_DRAW; frame-lit layers, BADF_ENTITY_FRAMES): Bevy's mesh
// vertex stage (bevy_pbr's mesh.wgsl, through Bevy's own mesh functions: skinning, morph
// targets, the same outputs), plus the draw's keyed layers, frame and overrides, and the face
// shadows' axes — found here, once per vertex, identical for every vertex of the draw, instead
// of once per fragment.

#import bevy_pbr::{
    mesh_bindings::mesh,
    mesh_functions,
    skinning,
    morph::{morph_position, morph_normal, morph_tangent},
    forward_io::Vertex,
    view_transformations::position_world_to_clip,
}
#import bevy_badf::keys::keyed_entry
#ifdef BADF_ENTITY_FRAMES
#import bevy_badf::bindings::badf
#import bevy_badf::entity_frame::draw_frame
#endif
#ifdef BADF_FACE_SHADOW
#import bevy_badf::entity_frame::in_draw_frame_dir
#import bevy_badf::layer_textures::oct_encode
#endif
#import bevy_badf::vertex_io::BadfVertexOutput
#import bevy_badf::overrides::row_overrides
#import bevy_badf::scene_table::draw_row

#ifdef MORPH_TARGETS
fn morph_vertex(vertex_in: Vertex, instance_index: u32) -> Vertex {
    var vertex = vertex_in;
    let first_vertex = mesh[instance_index].first_vertex_index;
    let vertex_index = vertex.index - first_vertex;
    let weight_count = bevy_pbr::morph::layer_count(instance_index);
    for (var i: u32 = 0u; i < weight_count; i ++) {
        let weight = bevy_pbr::morph::weight_at(i, instance_index);
        if weight == 0.0 {
            continue;
        }
        vertex.position += weight * morph_position(vertex_index, i, instance_index);
#ifdef VERTEX_NORMALS
        vertex.normal += weight * morph_normal(vertex_index, i, instance_index);
#endif
#ifdef VERTEX_TANGENTS
        vertex.tangent += vec4(weight * morph_tangent(vertex_index, i, instance_index), 0.0);
#endif
    }
    return vertex;
}
#endif

@vertex
fn vertex(vertex_no_morph: Vertex) -> BadfVertexOutput {
    var out: BadfVertexOutput;
#ifdef MORPH_TARGETS
    var vertex = morph_vertex(vertex_no_morph, vertex_no_morph.instance_index);
#else
    var vertex = vertex_no_morph;
#endif
    let mesh_world_from_local = mesh_functions::get_world_from_local(vertex_no_morph.instance_index);
#ifdef SKINNED
    var world_from_local = skinning::skin_model(
        vertex.joint_indices,
        vertex.joint_weights,
        vertex_no_morph.instance_index
    );
#else
    var world_from_local = mesh_world_from_local;
#endif
#ifdef VERTEX_NORMALS
#ifdef SKINNED
    out.world_normal = skinning::skin_normals(world_from_local, vertex.normal);
#else
    out.world_normal = mesh_functions::mesh_normal_local_to_world(vertex.normal, vertex_no_morph.instance_index);
#endif
#endif
#ifdef VERTEX_POSITIONS
    out.world_position = mesh_functions::mesh_position_local_to_world(world_from_local, vec4<f32>(vertex.position, 1.0));
    out.position = position_world_to_clip(out.world_position.xyz);
#endif
#ifdef VERTEX_UVS_A
    out.uv = vertex.uv;
#endif
#ifdef VERTEX_UVS_B
    out.uv_b = vertex.uv_b;
#endif
#ifdef VERTEX_TANGENTS
    out.world_tangent = mesh_functions::mesh_tangent_local_to_world(
        world_from_local,
        vertex.tangent,
        vertex_no_morph.instance_index
    );
#endif
#ifdef VERTEX_COLORS
    out.color = vertex.color;
#endif
#ifdef VERTEX_OUTPUT_INSTANCE_INDEX
    out.instance_index = vertex_no_morph.instance_index;
#endif
#ifdef VISIBILITY_RANGE_DITHER
    out.visibility_range_dither = mesh_functions::get_visibility_range_dither_level(
        vertex_no_morph.instance_index, mesh_world_from_local[3]);
#endif
    // The draw's row of per-entity slots, read once for all of them.
    let row = draw_row(vertex_no_morph.instance_index);
    let keyed = keyed_entry(row);
    out.keyed_at = keyed.at;
    out.keyed_fields = keyed.fields;
#ifdef BADF_ENTITY_FRAMES
    out.draw_frame = draw_frame(row, badf.frame_space, badf.frame_rotation);
#endif
    out.draw_overrides = row_overrides(row);
#ifdef BADF_FACE_SHADOW
    set_face_axes(&out, mesh_world_from_local);
#endif
    return out;
}

#ifdef BADF_FACE_SHADOW
// The mesh's face axes (its +Y and +Z in world space, by the entity's transform), and carried
// into the draw frame's space as n is (a face shadow layer lit by the frame).
fn set_face_axes(out: ptr<function, BadfVertexOutput>, world_from_local: mat4x4<f32>) {
    let up = normalize(world_from_local[1].xyz);
    let forward = normalize(world_from_local[2].xyz);
    (*out).face_world = vec4<f32>(oct_encode(up), oct_encode(forward));
    let frame = (*out).draw_frame;
    (*out).face_frame = vec4<f32>(
        oct_encode(in_draw_frame_dir(frame, up)),
        oct_encode(in_draw_frame_dir(frame, forward)),
    );
}
#endif
