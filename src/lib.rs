#![doc = include_str!("../README.md")]
//!
//! # Crate layout
//! [`model`] is the paper's math with no render types (and the f64 reference evaluator);
//! [`keys`] the key directions' weights; [`material`] the Bevy material, its WGSL and its f32
//! preparation; [`curvature`] the pass that measures κ for shape features; [`frame`] the
//! illumination frame's ECS face; [`preset`] the `*.badf.ron` format and [`loader`] its Bevy
//! asset; [`scene`] BADF materials for glTF scenes and other hierarchies; [`meshes`] the
//! generated test meshes. Behind features: `headless` (rendering to images without a window,
//! the per-pixel comparison with the reference) and `editor` (the UI-free editing state the
//! `editor` example drives).

pub mod curvature;
pub mod data_texture;
#[cfg(feature = "editor")]
pub mod editor;
pub mod frame;
#[cfg(feature = "headless")]
pub mod headless;
pub mod keys;
pub mod lights;
pub mod loader;
pub mod material;
pub mod meshes;
pub mod model;
pub mod output;
pub mod overrides;
pub mod preset;
pub mod scene;
pub mod scene_table;

use bevy::prelude::*;

/// The Rust examples of the docs compile as doc tests (the README's are the crate's docs).
#[cfg(doctest)]
mod doc_examples {
    #[doc = include_str!("../docs/curvature.md")]
    struct Curvature;
    #[doc = include_str!("../docs/presets.md")]
    struct Presets;
    #[doc = include_str!("../docs/output.md")]
    struct Output;
    #[doc = include_str!("../docs/overrides.md")]
    struct Overrides;
}

/// Everything an app needs to use BADFs.
pub mod prelude {
    pub use crate::curvature::{CurvatureAov, CurvatureSettings};
    pub use crate::frame::IlluminationFrameSource;
    pub use crate::lights::{BadfLightChannel, BadfLighting, BadfSun};
    pub use crate::loader::BadfPreset;
    pub use crate::material::{BadfDebugView, BadfKeys, BadfMaterial};
    pub use crate::model::{
        Badf, BadfError, Blend, FrameSpace, IlluminationFrame, Key, KeySource, Keys, Layer,
        LayerKey, LayerOverride, LightSource, Profile, Rgba, SceneLight, ShadingType, Shape,
    };
    pub use crate::output::BadfOutput;
    pub use crate::overrides::BadfLayerOverrides;
    pub use crate::scene::{BadfScene, BaseColorLayers};
    pub use crate::{BadfPlugin, BadfPlugins};
    pub use bevy::math::{DQuat, DVec3};
}

/// Every BADF subsystem's plugin, as a group (like Bevy's `DefaultPlugins`), in this order:
/// [`curvature::CurvaturePlugin`], [`lights::BadfLightsPlugin`], [`output::BadfOutputPlugin`]
/// (the camera's display transform), [`frame::IlluminationFramePlugin`] (per-entity frames),
/// [`overrides::LayerOverridesPlugin`] (per-entity layer overrides; these three add
/// [`scene_table::SceneTablePlugin`]), [`material::BadfMaterialPlugin`] (the material, its
/// validation, keys and κ readers; it needs the curvature, lights, output and overrides
/// plugins and adds them if absent; without the frame plugin every entity draws with its
/// material's frame), [`loader::BadfPresetPlugin`] (`*.badf.ron` assets) and
/// [`scene::BadfScenePlugin`] (glTF scenes). An app that wants fewer disables members
/// (`BadfPlugins.build().disable::<scene::BadfScenePlugin>()`) or adds the subsystem plugins
/// it wants instead.
pub struct BadfPlugins;

impl PluginGroup for BadfPlugins {
    fn build(self) -> bevy::app::PluginGroupBuilder {
        bevy::app::PluginGroupBuilder::start::<Self>()
            .add(curvature::CurvaturePlugin)
            .add(lights::BadfLightsPlugin)
            .add(output::BadfOutputPlugin)
            .add(frame::IlluminationFramePlugin)
            .add(overrides::LayerOverridesPlugin)
            .add(material::BadfMaterialPlugin)
            .add(loader::BadfPresetPlugin)
            .add(scene::BadfScenePlugin)
    }
}

/// Everything, as one plugin: adds [`BadfPlugins`].
pub struct BadfPlugin;

impl Plugin for BadfPlugin {
    fn build(&self, app: &mut App) {
        app.add_plugins(BadfPlugins);
    }
}
