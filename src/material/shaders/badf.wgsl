// Mirrors src/model/badf.rs: the layered composite of Eq. 2 over the background.
#define_import_path bevy_badf::badf

#import bevy_badf::codes::MAX_LAYERS
#import bevy_badf::layer::{BadfLayer, Geometry, layer_angle, blend, shape_at}
#import bevy_badf::profile::profile
#ifdef BADF_KEYS
#import bevy_badf::keys::{key_weights_at, keyed_layer}
#endif

// The material's uniform; see material::BadfUniform.
struct BadfUniform {
    background: vec4<f32>,
    layer_count: u32,
    layers: array<BadfLayer, MAX_LAYERS>,
}

@group(#{MATERIAL_BIND_GROUP}) @binding(0) var<uniform> badf: BadfUniform;

// ρ_A(n, v, κ) = C_L: display-referred sRGB, straight alpha.
fn composite(g: Geometry) -> vec4<f32> {
    var c = badf.background;
#ifdef BADF_HAS_LAYERS
    let count = min(badf.layer_count, MAX_LAYERS);
#ifdef BADF_KEYS
    let w = key_weights_at(g.omega);
#endif
    for (var i = 0u; i < count; i += 1u) {
#ifdef BADF_KEYS
        let layer = keyed_layer(badf.layers[i], i, w);
#else
        let layer = badf.layers[i];
#endif
#ifdef BADF_SHAPE
        let shape = shape_at(layer, g.kappa);
        let rho = profile(layer_angle(layer, g) - shape.warp, layer.profile, layer.mode.w);
        c = blend(c, shape.color, layer.mode.y, rho);
#else
        let rho = profile(layer_angle(layer, g), layer.profile, layer.mode.w);
        c = blend(c, layer.color, layer.mode.y, rho);
#endif
    }
#endif
    return c;
}
