//! The test suite in one binary (Cargo's one-binary pattern): each module is what was a test
//! file of its own, named as before (`gpu_swatch::every_permutation_…`). Every integration-test
//! binary links all of Bevy, so folding them keeps the suite's build and link time down. Tests
//! that need a process of their own stay outside: `tests/gpu_webgl2.rs` (Bevy decides once per
//! process whether storage buffers exist).
//!
//! The modules that need the headless renderer, the editor or glTF are compiled with those
//! features (`cargo test --all-features` runs everything), as `required-features` did.

mod common;

mod bevy_copies;

mod ecs;
mod ecs_lights;
#[cfg(all(feature = "headless", feature = "editor"))]
mod editor_app;
#[cfg(all(feature = "headless", feature = "editor"))]
mod editor_document;
mod entity_keys;
#[cfg(feature = "headless")]
mod examples_smoke;
#[cfg(feature = "headless")]
mod gpu_camera;
#[cfg(feature = "headless")]
mod gpu_combine;
#[cfg(feature = "headless")]
mod gpu_curvature;
#[cfg(feature = "headless")]
mod gpu_curvature_scenes;
#[cfg(feature = "headless")]
mod gpu_degenerate;
#[cfg(feature = "headless")]
mod gpu_entity_keys;
#[cfg(feature = "headless")]
mod gpu_key_axes;
#[cfg(feature = "headless")]
mod gpu_key_proximity;
#[cfg(feature = "headless")]
mod gpu_keys;
#[cfg(feature = "headless")]
mod gpu_layer_textures;
#[cfg(feature = "headless")]
mod gpu_lights;
#[cfg(feature = "headless")]
mod gpu_overrides;
#[cfg(feature = "headless")]
mod gpu_presets;
#[cfg(feature = "headless")]
mod gpu_scene;
#[cfg(feature = "headless")]
mod gpu_shadows;
#[cfg(feature = "headless")]
mod gpu_shape;
#[cfg(feature = "headless")]
mod gpu_swatch;
#[cfg(feature = "headless")]
mod gpu_sweep;
#[cfg(all(feature = "headless", feature = "gltf"))]
mod gpu_textured;
#[cfg(feature = "headless")]
mod gpu_warp;
#[cfg(feature = "headless")]
mod headless_wait;
mod keyed_draws;
mod keys_model;
mod keys_weights;
mod meshes;
#[cfg(feature = "headless")]
mod model_axis;
mod model_badf;
mod model_combine;
mod model_profile;
mod model_shape;
mod model_textures;
mod model_validation;
mod model_warp;
mod overrides;
mod preset_format;
mod preset_fuzz;
#[cfg(feature = "headless")]
mod preset_hot_reload;
mod preset_roundtrip;
#[cfg(feature = "headless")]
mod scene_gltf;
#[cfg(feature = "headless")]
mod soak;
mod structure;
