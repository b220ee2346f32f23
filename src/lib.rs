#![doc = include_str!("../README.md")]
//!
//! Modules: [`model`] is the paper's math with no render types (and the f64 reference
//! evaluator); [`material`] the Bevy material and its WGSL; [`frame`] the illumination frame's
//! ECS face; [`headless`] rendering to images without a window; [`meshes`] the generated test
//! meshes.

pub mod frame;
pub mod headless;
pub mod keys;
pub mod material;
pub mod meshes;
pub mod model;

use bevy::asset::AssetEventSystems;
use bevy::prelude::*;
use bevy::transform::TransformSystems;

/// Everything an app needs to use BADFs.
pub mod prelude {
    pub use crate::BadfPlugin;
    pub use crate::frame::IlluminationFrameSource;
    pub use crate::material::BadfMaterial;
    pub use crate::model::{
        Badf, BadfError, Blend, FrameSpace, IlluminationFrame, Layer, Profile, Rgba, ShadingType,
    };
    pub use bevy::math::{DQuat, DVec3};
}

/// Adds [`material::BadfMaterial`] (its pipeline and WGSL libraries), the validation that keeps
/// each material's last good BADF, and the [`frame::IlluminationFrameSource`] systems.
pub struct BadfPlugin;

impl Plugin for BadfPlugin {
    fn build(&self, app: &mut App) {
        material::register_shaders(app);
        app.add_plugins(MaterialPlugin::<material::BadfMaterial>::default())
            .init_resource::<material::LastGoodBadfs>()
            .register_asset_reflect::<material::BadfMaterial>()
            .register_type::<frame::IlluminationFrameSource>()
            .add_systems(
                PostUpdate,
                (
                    frame::apply_frame_sources
                        .after(TransformSystems::Propagate)
                        .before(AssetEventSystems),
                    // After this frame's asset events: an invalid edit is undone before the
                    // render world extracts the material.
                    material::keep_last_good_badf.after(AssetEventSystems),
                ),
            );
    }
}
