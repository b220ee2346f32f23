//! The texels of a keyed slot's entry (`keyed_draws.rs` writes them): the view's axes, then
//! either the blended layers' prepared values or, for a material with a `Depth` axis and
//! per-draw key directions, those directions' weights.

use bevy::prelude::*;

use super::BadfMaterial;
use super::keyed_draws::KeyView;
use super::uniform::prepare_layer;
use crate::model::MAX_LAYERS;
use crate::scene_table::{KEYED_ENTRY_TEXELS, KEYED_LAYER_TEXELS};

/// The texels of one entry: the view's axes (w = 1: written), then per layer its light,
/// profile constants (γ = −1 for the hard step), colours and shape.
pub(super) fn entry_texels(
    view: &KeyView,
    layers: &[crate::model::Layer],
    material: &BadfMaterial,
) -> Vec<Vec4> {
    let mut texels = vec![Vec4::ZERO; KEYED_ENTRY_TEXELS];
    texels[0] = view.back.extend(1.0);
    texels[1] = view.up.extend(0.0);
    for (i, layer) in layers.iter().take(MAX_LAYERS).enumerate() {
        let u = prepare_layer(layer, &material.frame);
        let at = 2 + i * KEYED_LAYER_TEXELS;
        let gamma = if u.mode.w != 0 { -1.0 } else { u.profile.w };
        texels[at] = u.light;
        texels[at + 1] = u.profile.truncate().extend(gamma);
        texels[at + 2] = u.color;
        texels[at + 3] = u.concave;
        texels[at + 4] = u.shape;
    }
    texels
}

/// The texels of one entry of a material with a `Depth` axis and per-draw key directions: the
/// view's axes (as [`entry_texels`]), then the directions' weights w_0 … w_3, w_4 … w_7.
pub(super) fn weight_texels(view: &KeyView, w: &[f64]) -> Vec<Vec4> {
    let mut texels = vec![Vec4::ZERO; KEYED_ENTRY_TEXELS];
    texels[0] = view.back.extend(1.0);
    texels[1] = view.up.extend(0.0);
    for (k, wk) in w.iter().take(8).enumerate() {
        texels[2 + k / 4][k % 4] = *wk as f32;
    }
    texels
}
