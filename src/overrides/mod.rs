//! Per-entity layer overrides: a [`BadfLayerOverrides`] component varies its entity's layers —
//! colour, coverage, where the profile falls — without a material of its own, so a thousand
//! characters on one look may each have their own team colour or state and still draw as one
//! batch. The overrides are per-entity data in the render world (the scene table's override
//! slots, found by the draw's `MeshTag`); no asset is written. The f64 reference is
//! [`crate::model::LayerOverride`].

mod slots;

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
/// range, and the entity keeps its last good overrides.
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
        app.register_type::<BadfLayerOverrides>()
            .register_type::<LayerOverride>()
            .init_resource::<OverrideSlots>()
            .configure_sets(
                PostUpdate,
                LayerOverrideSystems.before(crate::scene_table::DrawTagSystems),
            )
            .add_systems(
                PostUpdate,
                slots::publish_layer_overrides.in_set(LayerOverrideSystems),
            );
    }
}
