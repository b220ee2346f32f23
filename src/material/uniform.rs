//! The GPU layout of a BADF: the [`PreparedBadf`] of the model as a `ShaderType` uniform,
//! mirrored by `BadfUniform` / `BadfLayer` in `shaders/badf.wgsl` and `shaders/layer.wgsl`.

use bevy::math::{UVec4, Vec4};
use bevy::render::render_resource::ShaderType;

use crate::model::{MAX_KEYS, MAX_LAYERS, PreparedBadf, PreparedKeys, PreparedLayer};

/// One layer on the GPU (96 bytes); see [`PreparedLayer`] for the meaning of each row.
#[derive(Clone, Copy, Debug, Default, ShaderType)]
pub struct BadfLayerUniform {
    /// xyz: unit direction towards the light, in the layer's evaluation space.
    pub light: Vec4,
    /// (offset τ, cut-off width C, 1/sin²(C/2), exponent γ).
    pub profile: Vec4,
    /// Convex colour (the colour without shape features), display-referred sRGB.
    pub color: Vec4,
    /// (shading code, blend code, space 0 world / 1 view, hard step flag).
    pub mode: UVec4,
    /// Concave colour (the colour without shape features).
    pub concave: Vec4,
    /// (shape slope s, shape offset t, 0, 0).
    pub shape: Vec4,
}

/// The material's uniform at `@binding(0)` of the material bind group (1568 bytes).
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
            concave: Vec4::from_array(l.concave),
            shape: Vec4::from_array(l.shape),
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

/// One layer at one key on the GPU (80 bytes); see [`PreparedKeyLayer`].
#[derive(Clone, Copy, Debug, Default, ShaderType)]
pub struct KeyLayerUniform {
    /// xyz: unit light direction in the layer's evaluation space.
    pub light: Vec4,
    /// (τ, f, c, 0), radians.
    pub profile: Vec4,
    /// Convex colour (the colour without shape features).
    pub color: Vec4,
    /// Concave colour (the colour without shape features).
    pub concave: Vec4,
    /// (shape slope s, shape offset t, 0, 0).
    pub shape: Vec4,
}

/// The material's key table at `@binding(1)`; see [`PreparedKeys`].
#[derive(Clone, Copy, Debug, ShaderType)]
pub struct BadfKeysUniform {
    /// The frame's main light; w = 1 when given in view space.
    pub main_light: Vec4,
    /// Number of keys.
    pub count: u32,
    /// Key source code.
    pub source: u32,
    /// Bit i: layer i has keyed values.
    pub keyed_layers: u32,
    /// `layers[k * MAX_LAYERS + i]`.
    pub layers: [KeyLayerUniform; MAX_KEYS * MAX_LAYERS],
}

impl From<&PreparedKeys> for BadfKeysUniform {
    fn from(p: &PreparedKeys) -> Self {
        Self {
            main_light: Vec4::from_array(p.main_light),
            count: p.count,
            source: p.source,
            keyed_layers: p.keyed_layers,
            layers: p.layers.each_ref().map(|l| KeyLayerUniform {
                light: Vec4::from_array(l.light),
                profile: Vec4::from_array(l.profile),
                color: Vec4::from_array(l.color),
                concave: Vec4::from_array(l.concave),
                shape: Vec4::from_array(l.shape),
            }),
        }
    }
}
