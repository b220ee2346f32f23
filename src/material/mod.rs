//! [`BadfMaterial`]: a BADF as a Bevy [`Material`], with WGSL libraries that mirror the model
//! module for module (`frame.wgsl` ↔ `model/frame.rs`, `profile.wgsl` ↔ `model/profile.rs`,
//! `layer.wgsl` ↔ `model/layer.rs`, `color.wgsl` ↔ `model/color.rs`, `badf.wgsl` ↔
//! `model/badf.rs`, `surface.wgsl` ↔ `material/surface.rs`, `fog.wgsl` ↔ `material/fog.rs`;
//! the keys' and scene lights' libraries live with their modules, `keys/shaders/keys.wgsl`
//! and `lights/shaders/scene_lights.wgsl`), the
//! numbers they share generated from Rust ([`codes`]), and the f32 preparation
//! ([`prepare`]) and its CPU mirror ([`eval_prepared`]).
//!
//! [`BadfMaterialPlugin`] adds the material, its validation (an invalid edit keeps the last
//! good look), the off-frame solve of keyed materials' weights, and the marking of the entities
//! whose material reads the curvature pass's κ. What a material binds beyond its own fields
//! (key table and weights, κ, the scene table) is found in the render world when it is
//! prepared; none of these systems writes the asset ([`PrepareAgain`]).

mod absent_lights;
mod asset;
mod bind_group;
pub mod codes;
mod curvature;
mod entity_keys;
mod fog;
mod key_table;
mod keyed;
mod keyed_draws;
mod keyed_slots;
mod keyed_texels;
mod layer_textures;
mod mirror;
mod output_use;
mod permutations;
mod pipeline_key;
mod reprepare;
mod surface;
mod textures;
mod uniform;
mod validate;
mod warp;
mod warp_tangents;

use bevy::asset::{AssetEventSystems, embedded_asset};
use bevy::prelude::*;
use bevy::render::storage::ShaderBuffer;
use bevy::shader::load_shader_library;

pub use absent_lights::{ABSENCE_GRACE_SECONDS, AbsentLights, warn_absent_lights};
pub(crate) use asset::BADF_VERTEX_SHADER;
pub use asset::{BadfDebugView, BadfMaterial};
pub use curvature::mark_curvature_readers;
pub(crate) use curvature::rebind_curvature_texture;
pub use entity_keys::{BadfEntityKeysCompiled, BadfKeys, EntityKeySets, check_entity_keys};
pub use fog::fog_reference;
pub(crate) use key_table::{BadfKeyTable, NO_KEY_TABLE};
pub use keyed::{KeySetId, KeyWeightCache, KeyWeightImages, update_key_weights};
pub use keyed_draws::{PerDrawKeyedMaterials, SolvedKeyWeights, publish_keyed_draws};
pub use keyed_slots::KeyedSlots;
pub use mirror::{eval_prepared, eval_prepared_with_curvature, warped_angle};
pub use output_use::track_authored_output;
pub use pipeline_key::BadfPipelineKey;
pub use reprepare::{PrepareAgain, send_prepare_again};
pub use surface::{BadfSurface, MAX_EMISSIVE, SurfaceSample, mapped_normal};
pub use textures::{FailedSurfaceTextures, check_surface_textures};
pub use uniform::{
    BadfLayerUniform, BadfUniform, MAX_EXPONENT, MAX_TRANSITION_ARGUMENT, STEP_WIDTH, prepare,
};
pub use validate::{LastGoodBadfs, ValidatedState, keep_last_good_badf};
pub use warp_tangents::{UnwarpedMeshes, check_warp_tangents};

/// Ordering of the material's main-world systems (all in `PostUpdate`).
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BadfMaterialSystems {
    /// After this frame's asset events: validation (an invalid edit is undone before the render
    /// world extracts the material), the entities' own keys ([`check_entity_keys`]), the key
    /// weights' solves, the κ readers, and last the requests to prepare materials again
    /// ([`PrepareAgain`]).
    Maintain,
}

/// Adds [`BadfMaterial`]; part of [`BadfPlugin`](crate::BadfPlugin).
pub struct BadfMaterialPlugin;

impl Plugin for BadfMaterialPlugin {
    fn build(&self, app: &mut App) {
        if !app.is_plugin_added::<crate::curvature::CurvaturePlugin>() {
            app.add_plugins(crate::curvature::CurvaturePlugin);
        }
        if !app.is_plugin_added::<crate::lights::BadfLightsPlugin>() {
            app.add_plugins(crate::lights::BadfLightsPlugin);
        }
        if !app.is_plugin_added::<crate::output::BadfOutputPlugin>() {
            app.add_plugins(crate::output::BadfOutputPlugin);
        }
        if !app.is_plugin_added::<crate::overrides::LayerOverridesPlugin>() {
            app.add_plugins(crate::overrides::LayerOverridesPlugin);
        }
        register_shaders(app);
        app.add_plugins(MaterialPlugin::<BadfMaterial>::default());
        if !app.world().contains_resource::<Assets<ShaderBuffer>>() {
            // Bevy's render plugin registers buffers; a renderless app may not have.
            app.init_asset::<ShaderBuffer>();
        }
        app.world_mut()
            .resource_mut::<Assets<ShaderBuffer>>()
            .insert(&NO_KEY_TABLE, BadfKeyTable::default().buffer())
            .expect("a uuid handle can always be inserted");
        app.add_plugins((
            bevy::render::extract_resource::ExtractResourcePlugin::<FailedSurfaceTextures>::default(
            ),
            bevy::render::extract_resource::ExtractResourcePlugin::<KeyWeightImages>::default(),
        ));
        init_resources(app);
        app.register_asset_reflect::<BadfMaterial>()
            .register_type::<BadfKeys>()
            .configure_sets(
                PostUpdate,
                BadfMaterialSystems::Maintain
                    .after(AssetEventSystems)
                    .before(crate::curvature::CurvatureSystems::UpdatePasses),
            )
            .add_systems(
                PostUpdate,
                (
                    (
                        publish_keyed_draws,
                        entity_keys::write_entity_keys_library
                            .run_if(resource_changed::<BadfEntityKeysCompiled>),
                    )
                        .chain()
                        .after(BadfMaterialSystems::Maintain)
                        .in_set(crate::scene_table::KeyedDrawSystems),
                    track_authored_output
                        .run_if(resource_changed::<Assets<BadfMaterial>>)
                        .in_set(crate::output::BadfOutputSystems::Inputs),
                    (
                        // Change-driven: they run only in frames with something to do.
                        keep_last_good_badf.run_if(on_message::<AssetEvent<BadfMaterial>>),
                        check_entity_keys.run_if(
                            |keyed: Query<(), With<BadfKeys>>, sets: Res<EntityKeySets>| {
                                !keyed.is_empty() || !sets.is_empty()
                            },
                        ),
                        update_key_weights,
                        rebind_curvature_texture,
                        mark_curvature_readers,
                        warn_absent_lights,
                        check_surface_textures,
                        check_warp_tangents,
                        send_prepare_again.run_if(|again: Res<PrepareAgain>| !again.is_empty()),
                    )
                        .chain()
                        .in_set(BadfMaterialSystems::Maintain),
                ),
            );
    }
}

/// Registers the WGSL libraries (the generated `bevy_badf::codes` among them) and the material
/// shader as embedded assets.
fn register_shaders(app: &mut App) {
    codes::register(app);
    load_shader_library!(app, "shaders/badf_types.wgsl");
    load_shader_library!(app, "shaders/badf_bindings.wgsl");
    load_shader_library!(app, "shaders/frame.wgsl");
    load_shader_library!(app, "shaders/color.wgsl");
    load_shader_library!(app, "shaders/profile.wgsl");
    load_shader_library!(app, "shaders/warp.wgsl");
    load_shader_library!(app, "shaders/layer_textures.wgsl");
    load_shader_library!(app, "shaders/layer.wgsl");
    crate::keys::register_shader(app);
    crate::scene_table::insert_library(
        &mut app.world_mut().resource_mut::<Assets<Shader>>(),
        &entity_keys::ENTITY_KEYS_COMPILED_SHADER,
        entity_keys::entity_keys_compiled_shader(false),
    );
    load_shader_library!(app, "shaders/badf.wgsl");
    load_shader_library!(app, "shaders/vertex_io.wgsl");
    load_shader_library!(app, "shaders/surface.wgsl");
    load_shader_library!(app, "shaders/fog.wgsl");
    embedded_asset!(app, "shaders/badf_material.wgsl");
    embedded_asset!(app, "shaders/badf_prepass.wgsl");
    app.world_mut()
        .resource_mut::<Assets<Shader>>()
        .insert(
            &BADF_VERTEX_SHADER,
            Shader::from_wgsl(
                include_str!("shaders/badf_vertex.wgsl"),
                "bevy_badf/material/shaders/badf_vertex.wgsl",
            ),
        )
        .expect("a uuid handle can always be inserted");
}

/// The main-world resources of [`BadfMaterialPlugin`].
fn init_resources(app: &mut App) {
    app.init_resource::<LastGoodBadfs>()
        .init_resource::<FailedSurfaceTextures>()
        .init_resource::<UnwarpedMeshes>()
        .init_resource::<KeyWeightCache>()
        .init_resource::<KeyWeightImages>()
        .init_resource::<SolvedKeyWeights>()
        .init_resource::<PerDrawKeyedMaterials>()
        .init_resource::<KeyedSlots>()
        .init_resource::<EntityKeySets>()
        .init_resource::<BadfEntityKeysCompiled>()
        .init_resource::<PrepareAgain>();
}
