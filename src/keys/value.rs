//! The game's value for a `Value` key axis ([`crate::model::AxisSource::Value`]).

use bevy::prelude::*;

/// The number a look keyed along a `Value` axis reads for this entity (health, wetness, a
/// selection glow; any finite value, in the unit the look's axis keys are written in), per
/// draw. Change it as often as the game likes: the keyed layers are blended again, once per
/// view, in the frame it changes. Without it (or with a value that is not finite) the look
/// takes its axis' first key, with one warning.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Reflect)]
#[reflect(Component, Default, Debug)]
pub struct BadfValue(pub f32);
