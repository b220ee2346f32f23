// Mirrors src/scene_table: the scene table every BADF material binds (the scene lights in
// row 0, the per-entity illumination frames from row 1 on), one vec4 per texel, rows of
// textureDimensions().x texels.
#define_import_path bevy_badf::scene_table

#import bevy_badf::bindings::badf_scene_table

// Texel `i` of the table, counted row after row.
fn table_texel(i: u32) -> vec4<f32> {
    let width = textureDimensions(badf_scene_table).x;
    return textureLoad(badf_scene_table, vec2<i32>(i32(i % width), i32(i / width)), 0);
}
