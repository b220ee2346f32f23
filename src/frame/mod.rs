//! Where an entity's illumination frame comes from: fixed in world space, following the
//! camera, or following a [`DirectionalLight`] so a game's existing light rig drives the BADF.

use bevy::asset::AssetEventSystems;
use bevy::platform::collections::HashMap;
use bevy::prelude::*;
use bevy::transform::TransformSystems;

use crate::material::BadfMaterial;
use crate::model::IlluminationFrame;

/// Adds [`IlluminationFrameSource`]; part of [`BadfPlugin`](crate::BadfPlugin).
pub struct IlluminationFramePlugin;

impl Plugin for IlluminationFramePlugin {
    fn build(&self, app: &mut App) {
        app.register_type::<IlluminationFrameSource>().add_systems(
            PostUpdate,
            apply_frame_sources
                .after(TransformSystems::Propagate)
                .before(AssetEventSystems),
        );
    }
}

/// The source of the illumination frame of this entity's [`BadfMaterial`].
///
/// Each frame (in `PostUpdate`, after transform propagation) the resolved frame is written into
/// the entity's material when it differs, so changes show on the next rendered frame.
/// Entities that share a material share its frame: if they name different frames, the first
/// one wins and a warning is logged. Without this component a material keeps its own
/// [`BadfMaterial::frame`].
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
        let to_d = |q: Quat| q.normalize().as_dquat();
        match *self {
            Self::World(q) => Some(IlluminationFrame::world(to_d(q))),
            Self::Camera(q) => Some(IlluminationFrame::view(to_d(q))),
            Self::Light { light, offset } => {
                let (_, rotation, _) = transforms.get(light).ok()?.to_scale_rotation_translation();
                Some(IlluminationFrame::world(to_d(rotation * offset)))
            }
        }
    }
}

/// Writes each entity's resolved frame into its material (an
/// [`IlluminationFramePlugin`] system, public for custom schedules and tests).
pub fn apply_frame_sources(
    sources: Query<(
        Entity,
        &IlluminationFrameSource,
        &MeshMaterial3d<BadfMaterial>,
    )>,
    transforms: Query<&GlobalTransform>,
    mut materials: ResMut<Assets<BadfMaterial>>,
    mut warned: Local<bevy::platform::collections::HashSet<(Entity, Entity)>>,
) {
    let mut claimed: HashMap<AssetId<BadfMaterial>, (Entity, IlluminationFrame)> =
        HashMap::default();
    for (entity, source, material) in &sources {
        let Some(frame) = source.resolve(&transforms) else {
            if warned.insert((entity, entity)) {
                warn!("{entity}: IlluminationFrameSource names a light without a transform");
            }
            continue;
        };
        let id = material.id();
        if let Some((first, first_frame)) = claimed.get(&id) {
            if *first_frame != frame && warned.insert((*first, entity)) {
                warn!(
                    "{entity} and {first} share a BadfMaterial but name different illumination \
                     frames; {first}'s is used (give them separate materials)"
                );
            }
            continue;
        }
        claimed.insert(id, (entity, frame));
        if materials.get(id).is_some_and(|m| m.frame != frame)
            && let Some(mut m) = materials.get_mut(id)
        {
            m.frame = frame;
        }
    }
}
