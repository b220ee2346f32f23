//! Per-entity layer overrides: a [`BadfLayerOverrides`] component varies its entity's layers —
//! colour, coverage, where the profile falls — without a material of its own, so a thousand
//! characters on one look may each have their own team colour or state and still draw as one
//! batch. The overrides are per-entity data in the render world (the scene table's override
//! slots, found by the draw's `MeshTag`); no asset is written. The f64 reference is
//! [`crate::model::LayerOverride`].

mod slots;

use bevy::asset::uuid_handle;
use bevy::prelude::*;

use crate::model::{BadfError, LayerOverride, validate_overrides};

pub use slots::OverrideSlots;

/// How this entity's layers differ from its [`BadfMaterial`](crate::material::BadfMaterial)'s:
/// `layers[i]` changes layer `i` ([`LayerOverride`]: colour multiplier, alpha scale, offset
/// shift); layers past the list, and entries past the material's layers, are unchanged.
///
/// Applied after keys and before shape features and scene lights take the layer, on the GPU
/// per draw. Entities with equal overrides share one slot of the scene table (at most
/// [`OVERRIDE_CAPACITY`](crate::scene_table::OVERRIDE_CAPACITY) distinct sets at once); the
/// entity's `MeshTag` carries it, so an entity with a `MeshTag` of the app's own draws its
/// material's layers (one warning). An invalid value (NaN, out of range, more than
/// [`MAX_LAYERS`](crate::model::MAX_LAYERS) entries) is reported once with its field and
/// range, and the entity keeps its last good overrides. On an entity without a `BadfMaterial`
/// it does nothing (the entity gets the tag, which its material does not read).
#[derive(Component, Reflect, Clone, Debug, Default, PartialEq)]
#[reflect(Component, Debug, Clone, Default)]
pub struct BadfLayerOverrides {
    /// Per layer, bottom first.
    pub layers: Vec<LayerOverride>,
}

impl BadfLayerOverrides {
    /// Overrides of the first `layers.len()` layers.
    pub fn new(layers: Vec<LayerOverride>) -> Self {
        Self { layers }
    }

    /// One layer's override, the others unchanged.
    pub fn layer(index: usize, with: LayerOverride) -> Self {
        let mut layers = vec![LayerOverride::IDENTITY; index + 1];
        layers[index] = with;
        Self { layers }
    }

    /// Checks every entry; errors read `layers[1].alpha: …`.
    pub fn validate(&self) -> Result<(), BadfError> {
        validate_overrides(&self.layers)
    }

    /// Whether no entry changes anything.
    pub fn is_identity(&self) -> bool {
        self.layers.iter().all(LayerOverride::is_identity)
    }
}

/// Whether the shaders read overrides at all (the generated `bevy_badf::overrides_compiled`
/// library's `OVERRIDES_COMPILED`). Off until the first entity with overrides that change
/// something appears, then on for good: turning it on recompiles every BADF pipeline once (its
/// draws skip the frames that takes), and off again would do it twice more. Without it, a
/// look pays nothing for overrides (a software rasterizer runs both sides of a branch, so the
/// override reads would cost every fragment). An app that spawns overridden entities later
/// may insert `BadfOverridesCompiled(true)` at startup instead. Setting it back to `false`
/// makes every draw ignore its overrides.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BadfOverridesCompiled(pub bool);

/// The generated `bevy_badf::overrides_compiled` library ([`overrides_compiled_shader`]).
pub(crate) const OVERRIDES_COMPILED_SHADER: Handle<Shader> =
    uuid_handle!("8e3f0b6a-4c2d-4f1e-a9b7-2d5c6e7f8a90");

/// The `bevy_badf::overrides_compiled` library saying `compiled`.
pub(crate) fn overrides_compiled_shader(compiled: bool) -> Shader {
    crate::scene_table::gate_library(
        "bevy_badf::overrides_compiled",
        "OVERRIDES_COMPILED",
        "read their layer overrides",
        compiled,
    )
}

/// Turns [`BadfOverridesCompiled`] on when the first override slot is taken.
fn compile_in_when_used(slots: Res<OverrideSlots>, mut compiled: ResMut<BadfOverridesCompiled>) {
    if !compiled.0 && !slots.is_empty() {
        compiled.0 = true;
    }
}

/// Writes the generated library from [`BadfOverridesCompiled`] (when it changed).
fn write_compiled_library(
    compiled: Res<BadfOverridesCompiled>,
    mut shaders: ResMut<Assets<Shader>>,
) {
    crate::scene_table::insert_library(
        &mut shaders,
        &OVERRIDES_COMPILED_SHADER,
        overrides_compiled_shader(compiled.0),
    );
}

/// Adds [`BadfLayerOverrides`] and its system; part of [`BadfPlugin`](crate::BadfPlugin) (and
/// added by the material plugin, whose shader reads the overrides).
pub struct LayerOverridesPlugin;

/// The overrides' main-world system (`PostUpdate`, before the draw tags are written).
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct LayerOverrideSystems;

impl Plugin for LayerOverridesPlugin {
    fn build(&self, app: &mut App) {
        if !app.is_plugin_added::<crate::scene_table::SceneTablePlugin>() {
            app.add_plugins(crate::scene_table::SceneTablePlugin);
        }
        bevy::shader::load_shader_library!(app, "shaders/overrides.wgsl");
        crate::scene_table::insert_library(
            &mut app.world_mut().resource_mut::<Assets<Shader>>(),
            &OVERRIDES_COMPILED_SHADER,
            overrides_compiled_shader(false),
        );
        app.register_type::<BadfLayerOverrides>()
            .register_type::<LayerOverride>()
            .init_resource::<OverrideSlots>()
            .init_resource::<BadfOverridesCompiled>()
            .configure_sets(
                PostUpdate,
                LayerOverrideSystems.before(crate::scene_table::DrawTagSystems),
            )
            .add_systems(
                PostUpdate,
                (
                    slots::publish_layer_overrides,
                    compile_in_when_used,
                    write_compiled_library.run_if(resource_changed::<BadfOverridesCompiled>),
                )
                    .chain()
                    .in_set(LayerOverrideSystems),
            );
    }
}
