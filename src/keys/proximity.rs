//! The targets of [`KeySource::Proximity`](crate::model::KeySource::Proximity): an object
//! keyed by proximity takes its key direction ω from the vector to its target — the entity its [`BadfProximityTarget`] names,
//! else the nearest entity marked [`BadfProximity`] — in its own space, once per frame and
//! draw (`material::publish_keyed_draws`), so a character can glow on the side that faces a
//! torch or an enemy.

use bevy::math::DVec3;
use bevy::prelude::*;

/// Marks an entity (with a `GlobalTransform`) as a proximity target: objects whose keys use
/// [`KeySource::Proximity`](crate::model::KeySource::Proximity) and name no target of their
/// own follow the nearest one.
#[derive(Component, Reflect, Clone, Copy, Debug, Default, PartialEq, Eq)]
#[reflect(Component, Default)]
pub struct BadfProximity;

/// Names an object's own proximity target (any entity with a `GlobalTransform`, marked or
/// not), instead of the nearest [`BadfProximity`]. A target that is gone (despawned, or
/// without a transform) leaves the object without a target: ω is its +Z, with one warning.
#[derive(Component, Reflect, Clone, Copy, Debug, PartialEq, Eq)]
#[reflect(Component)]
pub struct BadfProximityTarget(pub Entity);

/// The world-space vector from `at` (an object's origin) to its target: the position of
/// `named` (its [`BadfProximityTarget`]) when given — `None` if `position_of` gives that
/// entity none — else to the nearest of `marked` (the [`BadfProximity`] entities'
/// positions, with their entities; `object` itself is skipped, and so is a target at `at`).
/// Ties go to the first in `marked`'s order. A linear scan: O(marked) per object.
pub fn proximity_vector(
    object: Entity,
    at: DVec3,
    named: Option<Entity>,
    position_of: impl Fn(Entity) -> Option<DVec3>,
    marked: impl IntoIterator<Item = (Entity, DVec3)>,
) -> Option<DVec3> {
    if let Some(target) = named {
        let d = position_of(target)? - at;
        return (d.length_squared() > 0.0 && d.is_finite()).then_some(d);
    }
    marked
        .into_iter()
        .filter(|&(e, p)| e != object && p.is_finite())
        .map(|(_, p)| p - at)
        .filter(|d| d.length_squared() > 0.0)
        .min_by(|a, b| a.length_squared().total_cmp(&b.length_squared()))
}
