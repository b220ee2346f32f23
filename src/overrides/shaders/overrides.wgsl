// Mirrors src/overrides and src/model/overrides.rs: a draw's layer overrides, read from the
// scene table at the override slot of the draw's row (scene_table::draw_row: the slot of the
// entity's override set), applied to a layer after its keys.
#define_import_path bevy_badf::overrides

#import bevy_badf::codes::{MAX_LAYERS, OVERRIDE_BASE, OVERRIDE_TEXELS}
#import bevy_badf::overrides_compiled::OVERRIDES_COMPILED
#import bevy_badf::scene_table::{draw_row, table_texel}
#import bevy_badf::types::BadfLayer

// The first texel of the override set the draw `instance_index` draws with, + 1; 0 without
// one (the same for every fragment of a draw).
fn draw_overrides(instance_index: u32) -> u32 {
    // Until some entity has overrides, none of this is compiled in (overrides::
    // BadfOverridesCompiled).
    if !OVERRIDES_COMPILED {
        return 0u;
    }
    return row_overrides(draw_row(instance_index));
}

// draw_overrides from the draw's row (scene_table::draw_row), for a stage that has read it.
fn row_overrides(row: vec3<u32>) -> u32 {
    if !OVERRIDES_COMPILED || row.y == 0u {
        return 0u;
    }
    return OVERRIDE_BASE + (row.y - 1u) * OVERRIDE_TEXELS + 1u;
}

// c as a LayerOverride's (colour multiplier, alpha scale) `m` makes it: rgb × m clamped to 1.
fn overridden_color(c: vec4<f32>, m: vec4<f32>) -> vec4<f32> {
    return vec4<f32>(min(c.rgb * m.rgb, vec3<f32>(1.0)), c.a * m.a);
}

// Layer i's (colour multiplier, alpha scale) in the set at texel `at` − 1 (draw_overrides).
fn override_multiplier(at: u32, i: u32) -> vec4<f32> {
    return table_texel(at - 1u + i);
}

// The offset shifts of layers 4⌊i/4⌋ … 4⌊i/4⌋ + 3 in the set at texel `at` − 1 (one texel for
// four layers: read it when i % 4 = 0).
fn override_shifts(at: u32, i: u32) -> vec4<f32> {
    return table_texel(at - 1u + MAX_LAYERS + i / 4u);
}

// `layer` with its override (model::LayerOverride::apply): its convex and concave colours by
// the multiplier `m`, its profile moved along u by `shift`.
fn overridden(layer: BadfLayer, m: vec4<f32>, shift: f32) -> BadfLayer {
    var out = layer;
    out.color = overridden_color(layer.color, m);
    out.concave = overridden_color(layer.concave, m);
    out.profile.x = layer.profile.x + shift;
    return out;
}
