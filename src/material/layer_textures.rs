//! Layer textures on the GPU ([`LayerTextures`](crate::model::LayerTextures): ramps, MatCaps,
//! parameter maps, face shadows). A BADF's distinct texture keys ([`Badf::texture_keys`]) are its slots, in
//! order of first use, bound at 13 + 2i (texture) and 14 + 2i (a sampler made from the key's
//! filter and addressing; level 0 is read). A layer's two uniform rows say which slot each of
//! its textures reads (slot + 1; 0 where the layer has none, or its image is missing or
//! unusable: it is drawn without it) and hold its per-draw constants (the depth axis's
//! 1 / ln(far / near), found once here).

use bevy::math::{UVec4, Vec4};
use bevy::render::render_resource::{
    AddressMode, FilterMode, MipmapFilterMode, Sampler, SamplerDescriptor,
};
use bevy::render::renderer::RenderDevice;

use super::uniform::BadfLayerUniform;
use crate::model::{
    Badf, Layer, MAX_LAYER_TEXTURES, MAX_RAMP_DISTANCE, MAX_RAMP_EXPONENT, MIN_RAMP_EXPONENT,
    RampAxis, RampTarget, TextureAddress, TextureFilter, TextureKey,
};

/// The first binding of the layer texture slots: slot i's texture at `FIRST + 2i`, its
/// sampler at `FIRST + 2i + 1`.
pub(crate) const FIRST_LAYER_TEXTURE_BINDING: u32 = 13;
/// The fragment-stage textures besides the layer texture slots in a BADF draw's pipeline: the
/// material's seven (key weights, κ, scene table, base colour, emissive, normal map, inverse
/// tonemapping) and the six of Bevy's view and mesh bind groups with the crate's features
/// (measured: a 16-texture device fails with 17).
pub(crate) const OTHER_FRAGMENT_TEXTURES: u32 = 13;

/// The layer texture slots a device binds: [`MAX_LAYER_TEXTURES`], fewer where its
/// `max_sampled_textures_per_shader_stage` leaves less room (WebGPU's and WebGL2's 16: 3). A
/// BADF's keys past them are drawn as absent.
pub(crate) fn slot_count(device: &RenderDevice) -> usize {
    let limit = device.limits().max_sampled_textures_per_shader_stage;
    (limit.saturating_sub(OTHER_FRAGMENT_TEXTURES) as usize).min(MAX_LAYER_TEXTURES)
}

/// The layer texture slots the pipeline's material bind group layout has (the
/// `BADF_LAYER_TEXTURE_SLOTS` shader def: the shader declares and reads only those).
pub(crate) fn bound_slots(layout: &[bevy::material::descriptor::BindGroupLayoutDescriptor]) -> u32 {
    layout
        .iter()
        .filter(|l| l.label == "BadfMaterial")
        .flat_map(|l| &l.entries)
        .filter(|e| {
            e.binding >= FIRST_LAYER_TEXTURE_BINDING
                && (e.binding - FIRST_LAYER_TEXTURE_BINDING).is_multiple_of(2)
                && matches!(
                    e.ty,
                    bevy::render::render_resource::BindingType::Texture { .. }
                )
        })
        .count() as u32
}

/// `BadfLayerUniform::textures.x`: the ramp's target code (`RampTarget`) at this bit.
pub(crate) const RAMP_TARGET_SHIFT: u32 = 4;
/// `BadfLayerUniform::textures.x`: the ramp's axis code at this bit (0 flat, 1 depth, 2
/// orientation).
pub(crate) const RAMP_AXIS_SHIFT: u32 = 8;
/// `BadfLayerUniform::textures.x`: the face shadow map's slot + 1 at this bit.
pub(crate) const FACE_SLOT_SHIFT: u32 = 12;
/// The ramp target codes, for `bevy_badf::codes`.
pub(crate) const RAMP_TARGET_CODES: [(&str, u32); 2] = [("COLOR", 0), ("PROFILE", 1)];
/// The ramp axis codes, for `bevy_badf::codes`.
pub(crate) const RAMP_AXIS_CODES: [(&str, u32); 3] =
    [("FLAT", 0), ("DEPTH", 1), ("ORIENTATION", 2)];

fn target_code(t: RampTarget) -> u32 {
    match t {
        RampTarget::Color => 0,
        RampTarget::Profile => 1,
    }
}

/// A BADF's texture slots: its distinct keys (at most [`MAX_LAYER_TEXTURES`]), each bound or
/// not.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct TextureSlots {
    keys: Vec<(TextureKey, bool)>,
}

impl TextureSlots {
    /// The first `count` slots of `badf`, with `bound(key)` saying whether the key's image is
    /// bound (loaded, usable); the others, and keys past `count`, read as absent.
    pub(crate) fn new(badf: &Badf, count: usize, bound: impl Fn(&TextureKey) -> bool) -> Self {
        let keys = badf
            .texture_keys()
            .into_iter()
            .take(count.min(MAX_LAYER_TEXTURES))
            .map(|k| {
                let on = bound(&k);
                (k, on)
            })
            .collect();
        Self { keys }
    }

    /// The keys, slot by slot, with whether each is bound.
    pub(crate) fn keys(&self) -> &[(TextureKey, bool)] {
        &self.keys
    }

    /// Slot + 1 of `key` where it is bound, else 0.
    fn code(&self, key: Option<TextureKey>) -> u32 {
        key.and_then(|k| self.keys.iter().position(|(s, on)| *on && *s == k))
            .map_or(0, |i| i as u32 + 1)
    }
}

/// A layer uniform whose texture rows hold `layer`'s textures under `slots`; its other rows
/// are zero, for `..` in a struct update.
pub(crate) fn texture_rows(layer: &Layer, slots: &TextureSlots) -> BadfLayerUniform {
    let t = &layer.textures;
    let (mut ramp, mut params) = (slots.code(t.ramp_key()), Vec4::ZERO);
    if let Some(r) = &t.ramp {
        ramp |= target_code(r.target) << RAMP_TARGET_SHIFT;
        match r.axis {
            RampAxis::Flat => {}
            RampAxis::Depth { near, far } => {
                // Sanitised: 0 < near < far, so 1 / ln(far / near) is finite.
                let near = fin(near, 1.0).clamp(1e-9, MAX_RAMP_DISTANCE);
                let far = fin(far, 2.0 * near).clamp(near * (1.0 + 1e-6), 2.0 * MAX_RAMP_DISTANCE);
                ramp |= 1 << RAMP_AXIS_SHIFT;
                params.x = near as f32;
                params.y = (1.0 / (far / near).ln()) as f32;
            }
            RampAxis::Orientation { exponent } => {
                ramp |= 2 << RAMP_AXIS_SHIFT;
                params.z = fin(exponent, 1.0).clamp(MIN_RAMP_EXPONENT, MAX_RAMP_EXPONENT) as f32;
            }
        }
    }
    ramp |= slots.code(t.face_key()) << FACE_SLOT_SHIFT;
    if let Some(s) = &t.shift_map {
        params.w = fin(s.amount, 0.0).clamp(0.0, core::f64::consts::PI) as f32;
    }
    BadfLayerUniform {
        textures: UVec4::new(
            ramp,
            slots.code(t.matcap_key()),
            slots.code(t.shift_key()),
            slots.code(t.mask_key()),
        ),
        texture_params: params,
        ..Default::default()
    }
}

fn fin(x: f64, or: f64) -> f64 {
    if x.is_finite() { x } else { or }
}

/// The sampler of a texture key: its filter for min and mag, level 0 only, its addressing.
pub(crate) fn key_sampler(device: &RenderDevice, key: &TextureKey) -> Sampler {
    let filter = match key.filter {
        TextureFilter::Linear => FilterMode::Linear,
        TextureFilter::Nearest => FilterMode::Nearest,
    };
    let address = match key.address {
        TextureAddress::ClampToEdge => AddressMode::ClampToEdge,
        TextureAddress::Repeat => AddressMode::Repeat,
    };
    device.create_sampler(&SamplerDescriptor {
        label: Some("badf_layer_texture_sampler"),
        address_mode_u: address,
        address_mode_v: address,
        address_mode_w: address,
        mag_filter: filter,
        min_filter: filter,
        mipmap_filter: MipmapFilterMode::Nearest,
        ..Default::default()
    })
}
