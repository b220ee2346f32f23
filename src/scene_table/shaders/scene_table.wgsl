// Mirrors src/scene_table: the scene table every BADF material binds (the scene lights in
// row 0, the per-entity illumination frames from row 1 on, then the layer overrides), one
// vec4 per texel, rows of SCENE_TABLE_WIDTH texels (the table is made that wide).
#define_import_path bevy_badf::scene_table

#import bevy_badf::bindings::badf_scene_table
#import bevy_badf::codes::SCENE_TABLE_WIDTH

// Texel `i` of the table, counted row after row. The width is a constant (a power of two), so
// the row and column are a shift and a mask, not an integer division per read.
fn table_texel(i: u32) -> vec4<f32> {
    return textureLoad(badf_scene_table, vec2<i32>(i32(i % SCENE_TABLE_WIDTH), i32(i / SCENE_TABLE_WIDTH)), 0);
}
