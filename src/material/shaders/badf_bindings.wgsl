// Every binding of a BadfMaterial's bind group, in one place (as bevy_pbr's
// pbr_bindings.wgsl); the layout is material/bind_group.rs's, whose table says what each holds
// and which stages see it. A library declares none of its own: it imports what it reads here.
#define_import_path bevy_badf::bindings

#import bevy_badf::types::{BadfKeyTable, BadfSurface, BadfUniform}

// The prepared BADF (material::BadfUniform).
@group(#{MATERIAL_BIND_GROUP}) @binding(0) var<uniform> badf: BadfUniform;
@group(#{MATERIAL_BIND_GROUP}) @binding(1) var<uniform> badf_keys: BadfKeyTable;
// keys::pack_weights, four values a texel, rows of textureDimensions().x texels:
// [n, K, points per face, V], the grid table (20 × points per face), the V × K weights.
@group(#{MATERIAL_BIND_GROUP}) @binding(2) var badf_key_weights: texture_2d<f32>;
#ifdef BADF_READS_CURVATURE
// κ per pixel from this camera's curvature pass (crate::curvature); BADF_READS_CURVATURE:
// BADF_SHAPE or BADF_DEBUG_CURVATURE (material::BadfPipelineKey).
@group(#{MATERIAL_BIND_GROUP}) @binding(3) var curvature_texture: texture_2d<f32>;
#endif
// The scene table (crate::scene_table): the scene lights in row 0, the frame sources' slots
// from row 1 on; read through bevy_badf::scene_table::table_texel.
@group(#{MATERIAL_BIND_GROUP}) @binding(4) var badf_scene_table: texture_2d<f32>;
// The textured surface (material::BadfSurfaceUniform) and its textures.
@group(#{MATERIAL_BIND_GROUP}) @binding(5) var<uniform> surface: BadfSurface;
#ifdef BADF_BASE_COLOR_TEXTURE
@group(#{MATERIAL_BIND_GROUP}) @binding(6) var base_color_texture: texture_2d<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(7) var base_color_sampler: sampler;
#endif
#ifdef BADF_EMISSIVE_TEXTURE
@group(#{MATERIAL_BIND_GROUP}) @binding(8) var emissive_texture: texture_2d<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(9) var emissive_sampler: sampler;
#endif
#ifdef BADF_NORMAL_MAP
@group(#{MATERIAL_BIND_GROUP}) @binding(10) var normal_map_texture: texture_2d<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(11) var normal_map_sampler: sampler;
#endif
// output::INVERSE_TONEMAPPING: the inverse tables, then the HDR cameras' tonemapper.
@group(#{MATERIAL_BIND_GROUP}) @binding(12) var badf_inverse_tonemapping: texture_3d<f32>;
#ifdef BADF_LAYER_TEXTURES
// The layer texture slots (material::layer_textures): ramps, MatCaps, parameter maps, each
// with a sampler of its key's filter and addressing; BADF_LAYER_TEXTURE_SLOTS of them (4, or
// fewer on a device with few fragment textures).
#if BADF_LAYER_TEXTURE_SLOTS > 0
@group(#{MATERIAL_BIND_GROUP}) @binding(13) var layer_texture_0: texture_2d<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(14) var layer_sampler_0: sampler;
#endif
#if BADF_LAYER_TEXTURE_SLOTS > 1
@group(#{MATERIAL_BIND_GROUP}) @binding(15) var layer_texture_1: texture_2d<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(16) var layer_sampler_1: sampler;
#endif
#if BADF_LAYER_TEXTURE_SLOTS > 2
@group(#{MATERIAL_BIND_GROUP}) @binding(17) var layer_texture_2: texture_2d<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(18) var layer_sampler_2: sampler;
#endif
#if BADF_LAYER_TEXTURE_SLOTS > 3
@group(#{MATERIAL_BIND_GROUP}) @binding(19) var layer_texture_3: texture_2d<f32>;
@group(#{MATERIAL_BIND_GROUP}) @binding(20) var layer_sampler_3: sampler;
#endif
#endif
