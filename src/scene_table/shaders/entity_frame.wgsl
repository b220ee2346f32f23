// Mirrors src/frame (row.rs, slots.rs) and src/scene_table: a draw's own illumination frame,
// read from the scene table by the draw's MeshTag (bit 31 set: the rest is the entity's slot).
#define_import_path bevy_badf::entity_frame

#import bevy_badf::codes::{ENTITY_FRAME_BASE, ENTITY_FRAME_CAPACITY, ENTITY_FRAME_TAG, ENTITY_FRAME_TEXELS, SPACE_VIEW}
#import bevy_badf::scene_table::table_texel
#import bevy_pbr::mesh_functions::get_tag
#import bevy_pbr::mesh_view_bindings::view

// frame::entity_frame_row: M carries the material frame's space into the entity frame's
// (a layer light l there is M l); `follows_view`: the entity frame is attached to the camera.
struct EntityFrame {
    found: bool,
    follows_view: bool,
    m: mat3x3<f32>,
}

// The frame of the draw `instance_index` belongs to; `found` is false for a draw without one
// (it is drawn with its material's frame).
fn entity_frame(instance_index: u32) -> EntityFrame {
    var f: EntityFrame;
    f.found = false;
    let tag = get_tag(instance_index);
    let slot = tag & ~ENTITY_FRAME_TAG;
    if (tag & ENTITY_FRAME_TAG) == 0u || slot >= ENTITY_FRAME_CAPACITY {
        return f;
    }
    let i = ENTITY_FRAME_BASE + slot * ENTITY_FRAME_TEXELS;
    let a = table_texel(i);
    let b = table_texel(i + 1u);
    let c = table_texel(i + 2u);
    if b.w != 1.0 {
        return f;
    }
    f.found = true;
    f.follows_view = u32(a.w) == SPACE_VIEW;
    f.m = mat3x3<f32>(a.xyz, b.xyz, c.xyz);
    return f;
}

// The rotation F that carries a world-space vector into the space the material's prepared
// lights are in, for the draw `instance_index` (once per draw, in the vertex stage): with a
// frame of its own, Mᵀ (after view_from_world when that frame follows the camera); without,
// the material frame's: view_from_world in view space, else the identity.
fn frame_from_world(instance_index: u32, material_space: u32) -> mat3x3<f32> {
    let view_from_world = mat3x3<f32>(
        view.view_from_world[0].xyz,
        view.view_from_world[1].xyz,
        view.view_from_world[2].xyz,
    );
    let f = entity_frame(instance_index);
    if f.found {
        let back = transpose(f.m);
        if f.follows_view {
            return back * view_from_world;
        }
        return back;
    }
    if material_space == SPACE_VIEW {
        return view_from_world;
    }
    return mat3x3<f32>(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(0.0, 0.0, 1.0));
}
