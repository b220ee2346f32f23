#![doc = include_str!("../README.md")]
//!
//! Modules: [`model`] is the paper's math with no render types (and the f64 reference
//! evaluator); [`material`] the Bevy material and its WGSL; [`curvature`] the pass that measures
//! κ for shape features; [`frame`] the illumination frame's
//! ECS face; [`scene`] BADF materials for glTF scenes and other hierarchies; [`editor`] the
//! UI-free editing state the `editor` example drives; [`headless`] rendering to images without
//! a window; [`meshes`] the generated test meshes.

pub mod curvature;
pub mod editor;
pub mod frame;
pub mod headless;
pub mod keys;
pub mod material;
pub mod meshes;
pub mod model;
pub mod preset;
pub mod scene;

use bevy::asset::{AssetEventSystems, RenderAssetUsages};
use bevy::prelude::*;
use bevy::render::storage::ShaderBuffer;
use bevy::transform::TransformSystems;

/// Everything an app needs to use BADFs.
pub mod prelude {
    pub use crate::BadfPlugin;
    pub use crate::curvature::{CurvatureAov, CurvatureSettings};
    pub use crate::frame::IlluminationFrameSource;
    pub use crate::material::{BadfDebugView, BadfKeys, BadfMaterial};
    pub use crate::model::{
        Badf, BadfError, Blend, FrameSpace, IlluminationFrame, Key, KeySource, Keys, Layer,
        LayerKey, Profile, Rgba, ShadingType, Shape,
    };
    pub use crate::preset::BadfPreset;
    pub use crate::scene::{BadfScene, BaseColorLayers};
    pub use bevy::math::{DQuat, DVec3};
}

/// Adds [`material::BadfMaterial`] (its pipeline and WGSL libraries), the validation that keeps
/// each material's last good BADF, the [`frame::IlluminationFrameSource`] and
/// [`material::BadfKeys`] systems, the off-frame solve of key weights, the `*.badf.ron`
/// preset loader ([`preset::BadfPreset`]) and the [`scene::BadfScene`] conversion.
pub struct BadfPlugin;

impl Plugin for BadfPlugin {
    fn build(&self, app: &mut App) {
        material::register_shaders(app);
        app.add_plugins((
            MaterialPlugin::<material::BadfMaterial>::default(),
            curvature::CurvaturePlugin,
        ));
        app.world_mut()
            .resource_mut::<Assets<ShaderBuffer>>()
            .insert(
                &material::NO_KEY_WEIGHTS,
                ShaderBuffer::new(&[0; 16], RenderAssetUsages::RENDER_WORLD),
            )
            .expect("a uuid handle can always be inserted");
        scene::build(app);
        app.init_asset::<preset::BadfPreset>()
            .init_asset_loader::<preset::BadfPresetLoader>();
        app.init_resource::<material::LastGoodBadfs>()
            .init_resource::<material::KeyWeightCache>()
            .register_asset_reflect::<material::BadfMaterial>()
            .register_type::<frame::IlluminationFrameSource>()
            .register_type::<material::BadfKeys>()
            .add_systems(
                PostUpdate,
                (
                    (frame::apply_frame_sources, material::apply_key_components)
                        .after(TransformSystems::Propagate)
                        .before(AssetEventSystems),
                    // After this frame's asset events: an invalid edit is undone before the
                    // render world extracts the material, and only valid keys are solved.
                    (material::keep_last_good_badf, material::update_key_weights)
                        .chain()
                        .after(AssetEventSystems),
                ),
            );
    }
}
