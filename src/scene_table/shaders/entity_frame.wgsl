// Mirrors src/frame (row.rs, slots.rs) and src/scene_table: a draw's own illumination frame,
// read from the scene table by the draw's MeshTag (bit 31 set: the rest is the entity's slot).
#define_import_path bevy_badf::entity_frame

#import bevy_badf::codes::{ENTITY_FRAME_BASE, ENTITY_FRAME_CAPACITY, ENTITY_FRAME_TAG, ENTITY_FRAME_TEXELS, SPACE_VIEW}
#import bevy_badf::scene_table::table_texel
#import bevy_pbr::mesh_functions::get_tag

// frame::entity_frame_row: M carries the material frame's space into the entity frame's
// (a layer light l there is M l); `view`: the entity frame is attached to the camera.
struct EntityFrame {
    found: bool,
    view: bool,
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
    f.view = u32(a.w) == SPACE_VIEW;
    f.m = mat3x3<f32>(a.xyz, b.xyz, c.xyz);
    return f;
}
