// Mirrors src/scene_table: the scene table every BADF material binds (the scene lights in
// row 0, the per-entity illumination frames from row 1 on, then the layer overrides, the draw
// rows and the keyed layers), one vec4 per texel, rows of SCENE_TABLE_WIDTH texels (the table
// is made that wide).
#define_import_path bevy_badf::scene_table

#import bevy_badf::bindings::badf_scene_table
#import bevy_badf::codes::{DRAW_ROW_BASE, DRAW_ROW_MASK, DRAW_TAG, SCENE_TABLE_WIDTH}
#import bevy_pbr::mesh_functions::get_tag

// Texel `i` of the table, counted row after row. The width is a constant (a power of two), so
// the row and column are a shift and a mask, not an integer division per read.
fn table_texel(i: u32) -> vec4<f32> {
    return textureLoad(badf_scene_table, vec2<i32>(i32(i % SCENE_TABLE_WIDTH), i32(i / SCENE_TABLE_WIDTH)), 0);
}

// The slots the draw `instance_index` reads (tags.rs, EntitySlots::texel): (frame slot + 1,
// override slot + 1, keyed slot + 1); 0 for none, and all 0 for a draw without the plugin's
// tag (DRAW_TAG clear: the app's own). The same for every vertex and fragment of a draw.
fn draw_row(instance_index: u32) -> vec3<u32> {
    let tag = get_tag(instance_index);
    let field = tag & DRAW_ROW_MASK;
    if (tag & DRAW_TAG) == 0u || field == 0u {
        return vec3<u32>(0u);
    }
    let row = table_texel(DRAW_ROW_BASE + field - 1u);
    if row.w != 1.0 {
        return vec3<u32>(0u);
    }
    return vec3<u32>(row.xyz);
}
