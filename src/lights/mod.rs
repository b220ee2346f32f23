//! The scene's lights as BADF layers see them: which directional light is the sun, which
//! lights carry a channel, and the reference illuminance. A layer bound to a scene light
//! ([`LightSource`](crate::model::LightSource)) reads the light itself — direction, colour,
//! intensity, range, cone and shadows — from Bevy's own view bindings in the shader; this
//! module only publishes, in one small table every BADF material binds, how to recognise the
//! sun and each channel's light there. Moving lights change that table's row (160 bytes,
//! written by the render world: [`crate::scene_table`]), never an asset.
//!
//! ```no_run
//! use bevy::prelude::*;
//! use bevy_badf::lights::{BadfLightChannel, BadfSun};
//!
//! fn setup(mut commands: Commands) {
//!     // Layers with `source: Sun` follow this light (without a marker: the brightest one).
//!     commands.spawn((DirectionalLight { shadow_maps_enabled: true, ..default() }, BadfSun));
//!     // Layers with `source: Channel(1)` are lit by this torch.
//!     commands.spawn((PointLight::default(), BadfLightChannel(1), Transform::from_xyz(2.0, 1.0, 0.0)));
//! }
//! ```

mod indices;
mod scene;

use bevy::asset::AssetEventSystems;
use bevy::prelude::*;
use bevy::transform::TransformSystems;

pub(crate) use scene::{
    BY_DIRECTION, CHANNEL_INDEX_TEXEL, NO_LIGHT_INDEX, SUN_INDEX_TEXEL, SceneLightEntities,
    update_scene_lights,
};
pub use scene::{LightKindCode, SceneLightsPresent, SceneLightsUniform};

use crate::model::DEFAULT_REFERENCE_ILLUMINANCE;

/// Marks the directional light that layers bound to the sun follow. Without one, the
/// brightest directional light (the lowest entity on a tie) is the sun.
#[derive(Component, Reflect, Clone, Copy, Debug, Default, PartialEq, Eq)]
#[reflect(Component, Default, Debug, Clone)]
pub struct BadfSun;

/// Tags a light (directional, point or spot) with a channel, `0 ..= 7`: layers bound to
/// `Channel(n)` are lit by it. One light per channel; if several carry the same channel, the
/// lowest entity is used and a warning names the others.
#[derive(Component, Reflect, Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[reflect(Component, Default, Debug, Clone)]
pub struct BadfLightChannel(pub u8);

/// How bright a scene light must be to give a layer its full shading (a resource; optional).
#[derive(Resource, Reflect, Clone, Copy, Debug, PartialEq)]
#[reflect(Resource, Default, Debug, Clone)]
pub struct BadfLighting {
    /// E_ref, lux (finite, `> 0`; default 10 000, `DirectionalLight::default()`'s
    /// illuminance): a layer with `intensity` scales α by `clamp(E / E_ref, 0, 1)`, E the
    /// illuminance the light gives the point. A default point light (1 000 000 lm) reaches
    /// E_ref at 2.8 m.
    pub reference_illuminance: f32,
}

impl Default for BadfLighting {
    fn default() -> Self {
        Self {
            reference_illuminance: DEFAULT_REFERENCE_ILLUMINANCE as f32,
        }
    }
}

/// Every warning the scene-light systems have given, in order, each cause once (a resource):
/// the log has them too; an app or a test can read them here.
#[derive(Resource, Clone, Debug, Default, PartialEq, Eq)]
pub struct BadfLightWarnings(pub Vec<String>);

impl BadfLightWarnings {
    /// Logs `message` as a warning and keeps it.
    pub fn warn(&mut self, message: String) {
        warn!("{message}");
        self.0.push(message);
    }
}

/// The scene lights' main-world systems (in `PostUpdate`).
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BadfLightSystems {
    /// Publishes the scene lights' row of the scene table, after transform propagation.
    Update,
}

/// Adds the scene lights' table and its system; part of [`BadfPlugin`](crate::BadfPlugin).
pub struct BadfLightsPlugin;

impl Plugin for BadfLightsPlugin {
    fn build(&self, app: &mut App) {
        if !app.is_plugin_added::<crate::scene_table::SceneTablePlugin>() {
            app.add_plugins(crate::scene_table::SceneTablePlugin);
        }
        // The shader side: how a layer's scene light is found among Bevy's and sampled.
        bevy::shader::load_shader_library!(app, "shaders/scene_lights.wgsl");
        app.register_type::<BadfSun>()
            .register_type::<BadfLightChannel>()
            .register_type::<BadfLighting>()
            .init_resource::<BadfLighting>()
            .init_resource::<SceneLightsPresent>()
            .init_resource::<BadfLightWarnings>()
            .configure_sets(
                PostUpdate,
                BadfLightSystems::Update
                    .after(TransformSystems::Propagate)
                    .before(AssetEventSystems),
            )
            .add_systems(
                PostUpdate,
                update_scene_lights.in_set(BadfLightSystems::Update),
            );
        app.init_resource::<SceneLightEntities>().add_plugins(
            bevy::render::extract_resource::ExtractResourcePlugin::<SceneLightEntities>::default(),
        );
        if let Some(render_app) = app.get_sub_app_mut(bevy::render::RenderApp) {
            render_app.add_systems(
                bevy::render::Render,
                indices::resolve_light_indices
                    .in_set(bevy::render::RenderSystems::PrepareResources)
                    .before(crate::scene_table::SceneTableSystems),
            );
        }
    }
}
