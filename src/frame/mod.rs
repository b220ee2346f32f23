//! Where an entity's illumination frame comes from: fixed in world space, following the
//! camera, or following a [`DirectionalLight`] so a game's existing light rig drives the BADF.
//! Per entity, in the render world: an entity's frame never writes its material.

mod row;
mod slots;

use bevy::prelude::*;
use bevy::transform::TransformSystems;

use crate::model::IlluminationFrame;

pub use row::{compose_to_material, entity_frame_row};
pub use slots::FrameSlots;

/// Adds [`IlluminationFrameSource`]; part of [`BadfPlugin`](crate::BadfPlugin).
pub struct IlluminationFramePlugin;

/// The frame sources' main-world system (in `PostUpdate`).
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct IlluminationFrameSystems;

impl Plugin for IlluminationFramePlugin {
    fn build(&self, app: &mut App) {
        if !app.is_plugin_added::<crate::scene_table::SceneTablePlugin>() {
            app.add_plugins(crate::scene_table::SceneTablePlugin);
        }
        app.register_type::<IlluminationFrameSource>()
            .init_resource::<FrameSlots>()
            .configure_sets(
                PostUpdate,
                IlluminationFrameSystems
                    .after(TransformSystems::Propagate)
                    .before(crate::scene_table::KeyedDrawSystems)
                    .before(crate::scene_table::DrawTagSystems),
            )
            .add_systems(
                PostUpdate,
                slots::publish_entity_frames.in_set(IlluminationFrameSystems),
            );
    }
}

/// The source of this entity's illumination frame, in place of its material's
/// [`BadfMaterial::frame`](crate::material::BadfMaterial::frame).
///
/// Per entity: entities that share a material may each follow their own light or frame, and
/// each is drawn with its own. Each frame (in `PostUpdate`, after transform propagation) the
/// resolved frame is published to the render world (the scene table, [`crate::scene_table`]),
/// so changes show on the next rendered frame; no asset is written. Entities with the same
/// source share one slot there (a light turning writes one slot, however many entities follow
/// it; the vertex stage composes it with each draw's material frame). The entity's `MeshTag`
/// carries its slot: the plugin sets it (tags with bit 31 set,
/// [`DRAW_TAG`](crate::scene_table::DRAW_TAG)); an entity with a `MeshTag` of the app's own
/// keeps its material's frame (one warning). At most
/// [`ENTITY_FRAME_CAPACITY`](crate::scene_table::ENTITY_FRAME_CAPACITY) distinct sources at
/// once, for any number of entities.
#[derive(Component, Reflect, Clone, Copy, Debug, PartialEq)]
#[reflect(Component, Debug, Clone)]
pub enum IlluminationFrameSource {
    /// Fixed in world space: the rotation carries frame coordinates to world coordinates.
    World(Quat),
    /// Follows the viewing camera, per camera: the rotation carries frame coordinates to view
    /// space (+Z towards the viewer, +Y up).
    Camera(Quat),
    /// Follows a `DirectionalLight` entity (the scene's sun): the frame is the light's global
    /// rotation times `offset`. With `offset = IDENTITY` the frame's +Z points towards the
    /// light (a directional light shines along its local −Z), so a layer with light (0, 0, 1)
    /// is lit by the sun.
    Light {
        /// The light entity (any entity with a `GlobalTransform`; normally a `DirectionalLight`).
        light: Entity,
        /// Rotation applied in the light's frame before its own rotation.
        offset: Quat,
    },
}

impl Default for IlluminationFrameSource {
    fn default() -> Self {
        Self::World(Quat::IDENTITY)
    }
}

impl IlluminationFrameSource {
    /// Follows `light` with no offset.
    pub fn light(light: Entity) -> Self {
        Self::Light {
            light,
            offset: Quat::IDENTITY,
        }
    }

    /// The frame this source gives now, or `None` when the light entity has no transform.
    pub fn resolve(&self, transforms: &Query<&GlobalTransform>) -> Option<IlluminationFrame> {
        self.resolve_by(|light| Some(transforms.get(light).ok()?.rotation()))
    }

    /// The frame this source gives when `light_rotation` gives a light entity's global
    /// rotation (`None`: the light has no transform), so a caller resolving many sources can
    /// find each light's rotation once.
    pub fn resolve_by(
        &self,
        mut light_rotation: impl FnMut(Entity) -> Option<Quat>,
    ) -> Option<IlluminationFrame> {
        let to_d = |q: Quat| q.normalize().as_dquat();
        match *self {
            Self::World(q) => Some(IlluminationFrame::world(to_d(q))),
            Self::Camera(q) => Some(IlluminationFrame::view(to_d(q))),
            Self::Light { light, offset } => Some(IlluminationFrame::world(to_d(
                light_rotation(light)? * offset,
            ))),
        }
    }
}
