// Mirrors src/frame (row.rs, slots.rs) and src/scene_table: a draw's own illumination frame,
// read from the scene table at the frame slot of the draw's row (scene_table::draw_row: the
// slot of the entity's frame source, shared by every entity with that source).
#define_import_path bevy_badf::entity_frame

#import bevy_badf::codes::{ENTITY_FRAME_BASE, ENTITY_FRAME_CAPACITY, ENTITY_FRAME_TEXELS, SPACE_VIEW}
#import bevy_badf::scene_table::table_texel
#import bevy_pbr::mesh_view_bindings::view

// A draw's own frame (frame::entity_frame_row) composed with its material's: q, the rotation
// Mᵀ = R_material · R_entity⁻¹ that carries the entity frame's space into the material frame's
// (a layer light l there is M l); `follows_view`: the entity frame is attached to the camera.
struct EntityFrame {
    found: bool,
    follows_view: bool,
    q: vec4<f32>,
}

// a ⊗ b, quaternions (xyzw).
fn quat_mul(a: vec4<f32>, b: vec4<f32>) -> vec4<f32> {
    return vec4<f32>(a.w * b.xyz + b.w * a.xyz + cross(a.xyz, b.xyz), a.w * b.w - dot(a.xyz, b.xyz));
}

// The frame of the draw whose row (scene_table::draw_row) is `row`, on a material whose
// frame's rotation is `material_q` (BadfUniform::frame_rotation); `found` is false for a draw
// without one (it is drawn with its material's frame). Mirrors frame::compose_to_material.
fn entity_frame(row: vec3<u32>, material_q: vec4<f32>) -> EntityFrame {
    var f: EntityFrame;
    f.found = false;
    let field = row.x;
    if field == 0u || field > ENTITY_FRAME_CAPACITY {
        return f;
    }
    let slot = field - 1u;
    let i = ENTITY_FRAME_BASE + slot * ENTITY_FRAME_TEXELS;
    let b = table_texel(i + 1u);
    if b.y != 1.0 {
        return f;
    }
    f.found = true;
    f.follows_view = u32(b.x) == SPACE_VIEW;
    let e = table_texel(i);
    let q = quat_mul(material_q, vec4<f32>(-e.xyz, e.w));
    f.q = select(q, -q, q.w < 0.0);
    return f;
}

// v rotated by the unit quaternion q.
fn quat_rotate(q: vec4<f32>, v: vec3<f32>) -> vec3<f32> {
    let t = 2.0 * cross(q.xyz, v);
    return v + q.w * t + cross(q.xyz, t);
}

// The draw's frame, once per draw (the vertex stage), packed in one vec4: the rotation (a unit
// quaternion, w ≥ 0) that carries a vector into the space the material's prepared lights are
// in, with 2 added to w when the vector is first taken from world to view space. With a frame
// of its own: Mᵀ (after view space when that frame follows the camera); without, the
// material frame's: view space in view space, else the identity.
fn draw_frame(row: vec3<u32>, material_space: u32, material_q: vec4<f32>) -> vec4<f32> {
    let f = entity_frame(row, material_q);
    if f.found {
        return vec4<f32>(f.q.xyz, f.q.w + select(0.0, 2.0, f.follows_view));
    }
    return vec4<f32>(0.0, 0.0, 0.0, select(1.0, 3.0, material_space == SPACE_VIEW));
}

// `n` and `v` (world space) carried by the packed `frame` (draw_frame) into the space of the
// material's prepared lights.
fn in_draw_frame(frame: vec4<f32>, n: vec3<f32>, v: vec3<f32>) -> array<vec3<f32>, 2> {
    return array<vec3<f32>, 2>(in_draw_frame_dir(frame, n), in_draw_frame_dir(frame, v));
}

// One world-space direction `x` in the draw frame's space, as `in_draw_frame` carries n and v
// (a warp's tangent).
fn in_draw_frame_dir(frame: vec4<f32>, x: vec3<f32>) -> vec3<f32> {
    let to_view = frame.w > 1.5;
    let q = vec4<f32>(frame.xyz, frame.w - select(0.0, 2.0, to_view));
    var xf = x;
    if to_view {
        let view_from_world = mat3x3<f32>(
            view.view_from_world[0].xyz,
            view.view_from_world[1].xyz,
            view.view_from_world[2].xyz,
        );
        xf = view_from_world * x;
    }
    return quat_rotate(q, xf);
}
