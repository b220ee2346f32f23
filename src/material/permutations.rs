//! The pipeline keys the tests compile, validate and compare: every shader permutation the
//! crate claims to draw ([`BadfPipelineKey::permutations`]).

use super::pipeline_key::{BLEND_BIT, BadfPipelineKey, SHADING_BIT};
use crate::model::ShadingType;

impl BadfPipelineKey {
    /// The keys the tests compile, validate and compare (single-sided, no debug view): the
    /// background-only key, for layered BADFs lit by the illumination frame each non-empty set
    /// of shading types × each non-empty set of blends × (view space or not, where a screen
    /// layer does not force it) × (keys or not) × (shape features or not): 1 + (3·2 + 4)·15·2·2
    /// = 601; with all four blends, keys per pixel too (`KEYS_PER_PIXEL`, and that with a
    /// `Depth` axis, `KEYS_DEPTH`; the weights' code does not depend on the blends): 40 more;
    /// the 128 [`BadfPipelineKey::lit_permutations`] and the 32
    /// [`BadfPipelineKey::surface_permutations`], the 10
    /// [`BadfPipelineKey::warp_permutations`] and the 16
    /// [`BadfPipelineKey::texture_permutations`]: 827.
    pub fn permutations() -> Vec<Self> {
        let mut keys = vec![Self::empty()];
        for shadings in 1u32..8 {
            for blends in 1u32..16 {
                for view in [false, true] {
                    let screen = shadings & (1 << ShadingType::Screen as u32) != 0;
                    if screen && !view {
                        continue;
                    }
                    let key = Self::HAS_LAYERS
                        | Self::from_bits_retain(u64::from(shadings) << SHADING_BIT)
                        | Self::from_bits_retain(u64::from(blends) << BLEND_BIT);
                    let key = key.with_if(Self::VIEW_SPACE, view);
                    for shaped in [false, true] {
                        let key = key.with_shape(shaped);
                        keys.push(key);
                        keys.push(key.with_keys(true));
                        if blends == 0b1111 {
                            let per_pixel = key.with_keys(true).with_keys_per_pixel(true);
                            keys.push(per_pixel);
                            keys.push(per_pixel.with_keys_depth(true));
                        }
                    }
                }
            }
        }
        keys.extend(Self::lit_permutations());
        keys.extend(Self::surface_permutations());
        keys.extend(Self::warp_permutations());
        keys.extend(Self::texture_permutations());
        keys
    }

    /// Every shading type and blend, in view space: the BADF the surface and texture
    /// permutations vary.
    fn every_layer_kind() -> Self {
        Self::HAS_LAYERS
            | Self::from_bits_retain(0b111 << SHADING_BIT)
            | Self::from_bits_retain(0b1111 << BLEND_BIT)
            | Self::VIEW_SPACE
    }

    /// The permutations with layer textures: `RAMP`, `MATCAP`, `PARAMETER_MAPS`,
    /// `FACE_SHADOW` and all four × 3 BADFs (every shading type and blend unlit; the same
    /// keyed and shaped; lit by the sun, a channel and per light with shadows: the texture
    /// code sits in the look, the profile and u, which every light path shares); and all four
    /// on a warped, textured surface: 16.
    pub fn texture_permutations() -> Vec<Self> {
        let all = Self::every_layer_kind();
        let bases = [
            all,
            all.with_shape(true).with_keys(true),
            all | Self::SUN
                | Self::CHANNELS
                | Self::PER_LIGHT
                | Self::SHADOWS
                | Self::LIGHT_SHADOWS,
        ];
        let every = Self::RAMP | Self::MATCAP | Self::PARAMETER_MAPS | Self::FACE_SHADOW;
        let one = [
            Self::RAMP,
            Self::MATCAP,
            Self::PARAMETER_MAPS,
            Self::FACE_SHADOW,
            every,
        ];
        let mut keys: Vec<Self> = bases
            .into_iter()
            .flat_map(|base| one.map(|t| base | t))
            .collect();
        keys.push(all | every | Self::WARP | Self::BASE_COLOR | Self::BASE_COLOR_TEXTURE);
        // Each look reads one slot; all four textures four (the permutations' images: a white
        // texel clamped under two filters, repeated, and the face map).
        keys.into_iter()
            .map(|k| k.with_texture_slots(if k.contains(every) { 4 } else { 1 }))
            .collect()
    }

    /// The permutations with warped layers (on a mesh with tangents): each shading type alone
    /// and all three (the warp code depends on which d it compares and in which space), each
    /// unlit and lit by the sun, a channel and per light, with all four blends; diffuse and
    /// specular with the frame following the camera; all three keyed and shaped: 10.
    pub fn warp_permutations() -> Vec<Self> {
        let lit = Self::SUN | Self::CHANNELS | Self::PER_LIGHT;
        let mut keys = Vec::new();
        for shadings in [1u32, 2, 4, 7] {
            let screen = shadings & (1 << ShadingType::Screen as u32) != 0;
            let key = (Self::HAS_LAYERS
                | Self::WARP
                | Self::from_bits_retain(u64::from(shadings) << SHADING_BIT)
                | Self::from_bits_retain(0b1111 << BLEND_BIT))
            .with_if(Self::VIEW_SPACE, screen);
            keys.push(key);
            keys.push(key | lit);
        }
        let all = keys[keys.len() - 2];
        let diffuse_specular = Self::SCREEN.union(Self::VIEW_SPACE);
        keys.push(all.difference(diffuse_specular) | Self::VIEW_SPACE);
        keys.push(all.with_shape(true).with_keys(true));
        keys
    }

    /// The permutations with a textured surface: each of 8 sets of the surface flags (the
    /// base colour; with its texture; with the mask; with both; emissive; with its texture;
    /// the normal map; all six) × 4 BADFs (every shading type and blend unlit, the same keyed
    /// and shaped, the same lit by the sun with shadows, and that keyed and shaped): 32. The surface code
    /// does not depend on the layers' code but where the vertex stage (keys per draw) or the
    /// lights are.
    pub fn surface_permutations() -> Vec<Self> {
        let all = Self::every_layer_kind();
        let bases = [
            all,
            all.with_shape(true).with_keys(true),
            all | Self::SUN | Self::SHADOWS,
            (all | Self::SUN | Self::SHADOWS)
                .with_shape(true)
                .with_keys(true),
        ];
        let surfaces = [
            Self::BASE_COLOR,
            Self::BASE_COLOR | Self::BASE_COLOR_TEXTURE,
            Self::BASE_COLOR | Self::ALPHA_MASK,
            Self::BASE_COLOR | Self::BASE_COLOR_TEXTURE | Self::ALPHA_MASK,
            Self::EMISSIVE,
            Self::EMISSIVE | Self::EMISSIVE_TEXTURE,
            Self::NORMAL_MAP,
            Self::BASE_COLOR
                | Self::BASE_COLOR_TEXTURE
                | Self::ALPHA_MASK
                | Self::EMISSIVE
                | Self::EMISSIVE_TEXTURE
                | Self::NORMAL_MAP,
        ];
        bases
            .into_iter()
            .flat_map(|base| surfaces.map(|surface| base | surface))
            .collect()
    }

    /// The permutations with scene lights: `SUN`, `CHANNELS`, `PER_LIGHT` and all three, each
    /// with and without shadows (`SHADOWS` and `LIGHT_SHADOWS` as the layers have them) × each shading type alone and all three (the light code
    /// depends on the shading type: which d it compares) × all four blends (their code does
    /// not depend on the light) × keys or not × shape features or not: 8·4·2·2 = 128. The
    /// full cross product with every set of the three light flags, shading types and blends
    /// would be 8 400 more shaders.
    pub fn lit_permutations() -> Vec<Self> {
        let lights = [
            Self::SUN,
            Self::CHANNELS,
            Self::PER_LIGHT,
            Self::SUN | Self::CHANNELS | Self::PER_LIGHT,
        ];
        let shadings = [1u32, 2, 4, 7];
        let mut keys = Vec::new();
        for light in lights {
            for shadows in [false, true] {
                for shadings in shadings {
                    let screen = shadings & (1 << ShadingType::Screen as u32) != 0;
                    let key = (Self::HAS_LAYERS
                        | light
                        | Self::from_bits_retain(u64::from(shadings) << SHADING_BIT)
                        | Self::from_bits_retain(0b1111 << BLEND_BIT))
                    .with_if(
                        Self::SHADOWS,
                        shadows && light.intersects(Self::SUN | Self::CHANNELS),
                    )
                    .with_if(
                        Self::LIGHT_SHADOWS,
                        shadows && light.contains(Self::PER_LIGHT),
                    )
                    .with_if(Self::VIEW_SPACE, screen);
                    for shaped in [false, true] {
                        let key = key.with_shape(shaped);
                        keys.push(key);
                        keys.push(key.with_keys(true));
                    }
                }
            }
        }
        keys
    }
}
