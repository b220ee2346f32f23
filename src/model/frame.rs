//! The illumination frame 𝓛 (Section 3): one rotation that carries the lights of every
//! diffuse and specular layer, manipulated by the user as a whole, like an environment map.

use bevy::math::{DQuat, DVec3};
use bevy::reflect::Reflect;
use serde::{Deserialize, Serialize};

/// The space the illumination frame is attached to.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Reflect, Serialize, Deserialize)]
#[repr(u32)]
pub enum FrameSpace {
    /// The frame's rotation is relative to world space: lights stay put as the camera moves.
    #[default]
    World = 0,
    /// The frame's rotation is relative to the viewing camera (view space: +Z towards the
    /// viewer, +Y up): lights follow the camera, per camera.
    View = 1,
}

impl FrameSpace {
    /// Every space, in declaration order (the discriminant is the shader's code).
    pub const ALL: [FrameSpace; 2] = [Self::World, Self::View];
}

/// An illumination frame: light directions l_i of non-screen layers are given in the frame,
/// and `rotation` carries them into `space`.
#[derive(Clone, Copy, Debug, PartialEq, Reflect, Serialize, Deserialize)]
pub struct IlluminationFrame {
    /// Rotation from frame coordinates into `space` (unit quaternion).
    pub rotation: DQuat,
    /// The space the frame is attached to.
    pub space: FrameSpace,
}

impl Default for IlluminationFrame {
    fn default() -> Self {
        Self::WORLD
    }
}

impl IlluminationFrame {
    /// The identity frame in world space: frame coordinates are world coordinates.
    pub const WORLD: Self = Self {
        rotation: DQuat::IDENTITY,
        space: FrameSpace::World,
    };

    /// A frame in world space with the given rotation.
    pub fn world(rotation: DQuat) -> Self {
        Self {
            rotation,
            space: FrameSpace::World,
        }
    }

    /// A frame attached to the camera with the given rotation relative to view space.
    pub fn view(rotation: DQuat) -> Self {
        Self {
            rotation,
            space: FrameSpace::View,
        }
    }

    /// Carries a frame direction into the frame's space.
    pub fn to_space(&self, dir: DVec3) -> DVec3 {
        self.rotation.normalize() * dir
    }
}

/// Where the shading is evaluated: the illumination frame and the viewing camera.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EvalContext {
    /// The illumination frame.
    pub frame: IlluminationFrame,
    /// The camera's rotation, view space → world space (view space: −Z forward, +Y up).
    pub world_from_view: DQuat,
}
