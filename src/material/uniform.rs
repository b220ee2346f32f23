//! The GPU layout of a BADF: the [`PreparedBadf`] of the model as a `ShaderType` uniform,
//! mirrored by `BadfUniform` / `BadfLayer` in `shaders/badf.wgsl` and `shaders/layer.wgsl`.

use bevy::math::{UVec4, Vec4};
use bevy::render::render_resource::ShaderType;

use crate::model::{MAX_LAYERS, PreparedBadf, PreparedLayer};

/// One layer on the GPU (64 bytes); see [`PreparedLayer`] for the meaning of each row.
#[derive(Clone, Copy, Debug, Default, ShaderType)]
pub struct BadfLayerUniform {
    /// xyz: unit direction towards the light, in the layer's evaluation space.
    pub light: Vec4,
    /// (offset τ, cut-off width C, 1/sin²(C/2), exponent γ).
    pub profile: Vec4,
    /// Colour, display-referred sRGB, straight alpha.
    pub color: Vec4,
    /// (shading code, blend code, space 0 world / 1 view, hard step flag).
    pub mode: UVec4,
}

/// The material's uniform at `@binding(0)` of the material bind group (1056 bytes).
#[derive(Clone, Copy, Debug, ShaderType)]
pub struct BadfUniform {
    /// Background colour C_0.
    pub background: Vec4,
    /// Number of layers in use.
    pub layer_count: u32,
    /// Layers, bottom first.
    pub layers: [BadfLayerUniform; MAX_LAYERS],
}

impl From<&PreparedLayer> for BadfLayerUniform {
    fn from(l: &PreparedLayer) -> Self {
        Self {
            light: Vec4::from_array(l.light),
            profile: Vec4::from_array(l.profile),
            color: Vec4::from_array(l.color),
            mode: UVec4::from_array(l.mode),
        }
    }
}

impl From<&PreparedBadf> for BadfUniform {
    fn from(p: &PreparedBadf) -> Self {
        Self {
            background: Vec4::from_array(p.background),
            layer_count: p.layer_count,
            layers: p.layers.each_ref().map(BadfLayerUniform::from),
        }
    }
}
