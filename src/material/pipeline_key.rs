//! Specialization: the pipeline key of a [`BadfMaterial`](super::BadfMaterial) says which
//! shading types and blends its layers use (and whether it is keyed, shaped, a debug view or
//! double-sided), so the shader is compiled with only that code. Like bevy_pbr's
//! `StandardMaterialKey`, it is a set of bit flags; each flag but `DOUBLE_SIDED` turns on the
//! WGSL shader def of its name with a `BADF_` prefix (`SPECULAR` → `BADF_SPECULAR`).

use bevy::shader::ShaderDefVal;

use crate::model::{Badf, Blend, FrameSpace, IlluminationFrame, LightSource, ShadingType};

/// First bit of the shading-type flags: flag `1 << (SHADING_BIT + code)`.
pub(super) const SHADING_BIT: u32 = 1;
/// First bit of the blend flags: flag `1 << (BLEND_BIT + code)`.
pub(super) const BLEND_BIT: u32 = 4;
/// The first of the two (unnamed) bits that hold how many layer texture slots a look reads,
/// less one, where it reads any: the shader declares and samples only those (each sample site
/// costs every fragment that reaches it on a software renderer).
pub(super) const TEXTURE_SLOTS_BIT: u32 = 32;

bitflags::bitflags! {
    /// Which features a material uses; one pipeline (and shader permutation) per value.
    #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
    pub struct BadfPipelineKey: u64 {
        /// The BADF has at least one layer (else only the background is drawn).
        const HAS_LAYERS = 1 << 0;
        /// A diffuse layer (d = n).
        const DIFFUSE = 1 << (SHADING_BIT + ShadingType::Diffuse as u32);
        /// A specular layer (d = r).
        const SPECULAR = 1 << (SHADING_BIT + ShadingType::Specular as u32);
        /// A screen-aligned layer (d = n̄).
        const SCREEN = 1 << (SHADING_BIT + ShadingType::Screen as u32);
        /// An additive layer.
        const BLEND_ADD = 1 << (BLEND_BIT + Blend::Add as u32);
        /// A multiplicative layer.
        const BLEND_MULTIPLY = 1 << (BLEND_BIT + Blend::Multiply as u32);
        /// A subtractive layer.
        const BLEND_SUBTRACT = 1 << (BLEND_BIT + Blend::Subtract as u32);
        /// An alpha-blended layer.
        const BLEND_ALPHA = 1 << (BLEND_BIT + Blend::Alpha as u32);
        /// Some layer is evaluated in view space (a screen layer, or the frame follows the
        /// camera).
        const VIEW_SPACE = 1 << 8;
        /// Directional control: the material has keys and their weights are solved.
        const KEYS = 1 << 9;
        /// Shape features (Eqs. 7–8): the shader reads κ from the curvature pass.
        const SHAPE = 1 << 10;
        /// Debug view: κ as a diverging colour map instead of the BADF.
        const DEBUG_CURVATURE = 1 << 11;
        /// Back faces are drawn (no culling); not a shader def.
        const DOUBLE_SIDED = 1 << 12;
        /// A layer is lit by the sun (read from Bevy's view bindings, once per fragment).
        const SUN = 1 << 13;
        /// A layer is applied once per point or spot light (Bevy's clustered lights).
        const PER_LIGHT = 1 << 14;
        /// A layer bound to the sun or a channel receives its shadows.
        const SHADOWS = 1 << 15;
        /// A layer is lit by a channel's light (found among Bevy's lights per layer).
        const CHANNELS = 1 << 16;
        /// A per-light layer receives the lights' shadows (point cube maps, spot maps): Bevy's
        /// point and spot shadow lookups in the light loop.
        const LIGHT_SHADOWS = 1 << 17;
        /// With `KEYS`: ω varies per pixel (a `…PerPixel` key source), so the weights are
        /// looked up in every fragment. Without it the vertex stage finds them once per draw
        /// (the `BADF_KEYS_PER_DRAW` def, and the crate's vertex shader).
        const KEYS_PER_PIXEL = 1 << 18;
        /// The base colour is read (a `TimesBase` layer, or a mask or blend alpha mode): the
        /// surface's factor, × the vertex colours where the mesh has them.
        const BASE_COLOR = 1 << 19;
        /// With `BASE_COLOR`: × the base colour texture.
        const BASE_COLOR_TEXTURE = 1 << 20;
        /// The emissive colour (not black) is added.
        const EMISSIVE = 1 << 21;
        /// With `EMISSIVE`: × the emissive texture.
        const EMISSIVE_TEXTURE = 1 << 22;
        /// With `BASE_COLOR`: fragments whose base alpha is below the cut-off are discarded
        /// (`AlphaMode::Mask`; in the prepass and shadow passes too).
        const ALPHA_MASK = 1 << 23;
        /// A tangent-space normal map perturbs the normal (where the mesh has UVs and
        /// tangents).
        const NORMAL_MAP = 1 << 24;
        /// The composite is scene-referred radiance
        /// ([`BadfOutput::Scene`](crate::output::BadfOutput::Scene)), not the authored colour.
        const SCENE_OUTPUT = 1 << 25;
        /// With `KEYS_PER_PIXEL`: the keys have a `Depth` axis, whose weights the fragment
        /// finds from its distance to the camera (the key table holds key directions × axis
        /// keys).
        const KEYS_DEPTH = 1 << 26;
        /// A layer is warped ([`Layer::warp`](crate::model::Layer::warp)): the fragment builds
        /// the tangent frame and warps u, where the mesh has tangents (Bevy's
        /// `VERTEX_TANGENTS`; without them the layers are drawn unwarped).
        const WARP = 1 << 27;
        /// A layer reads a ramp ([`Ramp`](crate::model::Ramp)): α or its colour from
        /// T(u/π, y).
        const RAMP = 1 << 28;
        /// A layer's colour is × a MatCap ([`MatCap`](crate::model::MatCap)).
        const MATCAP = 1 << 29;
        /// A layer reads a shift or mask map at the mesh's UVs (without UVs: none).
        const PARAMETER_MAPS = 1 << 30;
        /// A layer has an SDF face shadow ([`FaceShadow`](crate::model::FaceShadow)): the
        /// vertex stage finds the mesh's face axes once per draw.
        const FACE_SHADOW = 1 << 31;
    }
}

impl BadfPipelineKey {
    /// The flag of a shading type.
    pub const fn shading(shading: ShadingType) -> Self {
        Self::from_bits_retain(1 << (SHADING_BIT + shading as u32))
    }

    /// The flag of a blend.
    pub const fn blend(blend: Blend) -> Self {
        Self::from_bits_retain(1 << (BLEND_BIT + blend as u32))
    }

    /// The key of `badf` under `frame`: its layers' shading types and blends, view space, and
    /// shape features (no keys, debug view or sidedness; see the `with_*` methods).
    pub fn new(badf: &Badf, frame: &IlluminationFrame) -> Self {
        let mut key = Self::empty();
        for layer in badf.layers.iter().take(crate::model::MAX_LAYERS) {
            key |= Self::HAS_LAYERS | Self::shading(layer.shading) | Self::blend(layer.blend);
            if layer.shading == ShadingType::Screen || frame.space == FrameSpace::View {
                key |= Self::VIEW_SPACE;
            }
            if layer.warp.is_some() {
                key |= Self::WARP;
            }
            let scene = layer.scene;
            key |= match scene.source {
                LightSource::Frame => Self::empty(),
                LightSource::Sun => Self::SUN,
                LightSource::Channel(_) => Self::CHANNELS,
                _ => Self::PER_LIGHT,
            };
            if scene.source.is_scene() && scene.shadows {
                key |= if scene.source.per_light() {
                    Self::LIGHT_SHADOWS
                } else {
                    Self::SHADOWS
                };
            }
        }
        key.with_shape(badf.uses_shape())
    }

    /// The same key with directional control on (when `keyed` and the key has layers).
    pub fn with_keys(self, keyed: bool) -> Self {
        self.with_if(Self::KEYS, keyed && self.contains(Self::HAS_LAYERS))
            .with_if(
                Self::KEYS_PER_PIXEL,
                keyed && self.contains(Self::KEYS_PER_PIXEL),
            )
            .with_if(Self::KEYS_DEPTH, keyed && self.contains(Self::KEYS_DEPTH))
    }

    /// The same key with ω per pixel (when `per_pixel` and the key has `KEYS`).
    pub fn with_keys_per_pixel(self, per_pixel: bool) -> Self {
        self.with_if(Self::KEYS_PER_PIXEL, per_pixel && self.contains(Self::KEYS))
            .with_if(
                Self::KEYS_DEPTH,
                per_pixel && self.contains(Self::KEYS | Self::KEYS_DEPTH),
            )
    }

    /// The same key with a `Depth` key axis (when `depth` and the key has `KEYS_PER_PIXEL`).
    pub fn with_keys_depth(self, depth: bool) -> Self {
        self.with_if(
            Self::KEYS_DEPTH,
            depth && self.contains(Self::KEYS_PER_PIXEL),
        )
    }

    /// Whether a draw's own illumination frame
    /// ([`IlluminationFrameSource`](crate::frame::IlluminationFrameSource)) may change the
    /// shading: a diffuse or specular layer (which may be lit by the frame), or keys (whose
    /// `LightInView` source follows the frame). The vertex stage then finds the draw's frame
    /// (its own from the scene table, else its material's) once per draw.
    pub fn entity_frames(&self) -> bool {
        self.contains(Self::HAS_LAYERS)
            && self.intersects(Self::DIFFUSE | Self::SPECULAR | Self::KEYS)
    }

    /// Whether the crate's vertex stage runs (`BADF_VERTEX`): it finds what is constant per
    /// draw — the key weights ([`BadfPipelineKey::keys_per_draw`]), the draw's frame
    /// ([`BadfPipelineKey::entity_frames`]) — once per vertex instead of per fragment.
    pub fn custom_vertex(&self) -> bool {
        self.keys_per_draw() || self.entity_frames()
    }

    /// Whether the key weights are found once per draw, in the vertex stage.
    pub fn keys_per_draw(&self) -> bool {
        self.contains(Self::KEYS) && !self.contains(Self::KEYS_PER_PIXEL)
    }

    /// The same key with shape features on (when `shaped` and the key has layers).
    pub fn with_shape(self, shaped: bool) -> Self {
        self.with_if(Self::SHAPE, shaped && self.contains(Self::HAS_LAYERS))
    }

    /// The same key drawing the curvature debug view (when `debug`).
    pub fn with_debug_curvature(self, debug: bool) -> Self {
        self.with_if(Self::DEBUG_CURVATURE, debug)
    }

    /// The same key with the surface inputs a material uses: the base colour (when
    /// `base_color`), its texture (when also `base_texture`), the alpha mask (when also
    /// `mask`), emissive (when `emissive`) and its texture (when also `emissive_texture`).
    pub fn with_surface(
        self,
        base_color: bool,
        base_texture: bool,
        emissive: bool,
        emissive_texture: bool,
        mask: bool,
    ) -> Self {
        self.with_if(Self::BASE_COLOR, base_color)
            .with_if(Self::BASE_COLOR_TEXTURE, base_color && base_texture)
            .with_if(Self::ALPHA_MASK, base_color && mask)
            .with_if(Self::EMISSIVE, emissive)
            .with_if(Self::EMISSIVE_TEXTURE, emissive && emissive_texture)
    }

    /// The same key with a normal map (when `normal_map` and the key has layers).
    pub fn with_normal_map(self, normal_map: bool) -> Self {
        self.with_if(
            Self::NORMAL_MAP,
            normal_map && self.contains(Self::HAS_LAYERS),
        )
    }

    /// The same key with the layer textures `badf` reads (ramps, MatCaps, parameter maps),
    /// where the key has layers.
    pub fn with_layer_textures(self, badf: &Badf) -> Self {
        let on = self.contains(Self::HAS_LAYERS);
        let layers = &badf.layers[..badf.layers.len().min(crate::model::MAX_LAYERS)];
        let any = |f: fn(&crate::model::LayerTextures) -> bool| {
            on && layers.iter().any(|l| f(&l.textures))
        };
        self.with_if(Self::RAMP, any(|t| t.ramp.is_some()))
            .with_if(Self::MATCAP, any(|t| t.matcap.is_some()))
            .with_if(
                Self::PARAMETER_MAPS,
                any(|t| t.shift_map.is_some() || t.mask_map.is_some()),
            )
            .with_if(Self::FACE_SHADOW, any(|t| t.face_shadow.is_some()))
            .with_texture_slots(badf.texture_keys().len())
    }

    /// The flags that read layer textures.
    const LAYER_TEXTURES: Self = Self::RAMP
        .union(Self::MATCAP)
        .union(Self::PARAMETER_MAPS)
        .union(Self::FACE_SHADOW);

    /// The same key reading `slots` layer texture slots (1 ..= `MAX_LAYER_TEXTURES`), where it
    /// reads any.
    pub fn with_texture_slots(self, slots: usize) -> Self {
        let mask = Self::from_bits_retain(3 << TEXTURE_SLOTS_BIT);
        let key = self.difference(mask);
        if !key.intersects(Self::LAYER_TEXTURES) {
            return key;
        }
        let n = slots.clamp(1, crate::model::MAX_LAYER_TEXTURES) as u64 - 1;
        key | Self::from_bits_retain(n << TEXTURE_SLOTS_BIT)
    }

    /// How many layer texture slots the look reads (0 without layer textures).
    pub fn texture_slots(&self) -> u32 {
        if !self.intersects(Self::LAYER_TEXTURES) {
            return 0;
        }
        ((self.bits() >> TEXTURE_SLOTS_BIT) & 3) as u32 + 1
    }

    /// The same key for a double-sided material (when `double_sided`).
    pub fn with_double_sided(self, double_sided: bool) -> Self {
        self.with_if(Self::DOUBLE_SIDED, double_sided)
    }

    pub(crate) fn with_if(mut self, flag: Self, on: bool) -> Self {
        self.set(flag, on);
        self
    }

    /// Whether the material reads the curvature pass (shape features or the debug view).
    pub fn reads_curvature(&self) -> bool {
        self.intersects(Self::SHAPE | Self::DEBUG_CURVATURE)
    }

    /// The shader defs of this key: `BADF_` + each flag's name (but `DOUBLE_SIDED`), plus
    /// `BADF_READS_CURVATURE` for shape features or the curvature debug view, `BADF_LIT` for
    /// scene lights of any kind, `BADF_CLUSTERED` for those found in Bevy's clusters
    /// (channels, per-light layers) and `BADF_CLUSTERED_SHADOWS` where a point or spot light's
    /// shadow may be read (a channel layer with shadows, a per-light layer with shadows), and
    /// `BADF_ANY_SHADOWS` with either shadow flag, `BADF_KEYS_PER_DRAW` for keys without
    /// `KEYS_PER_PIXEL`, `BADF_ENTITY_FRAMES` where a draw's own illumination frame may
    /// change the shading ([`BadfPipelineKey::entity_frames`]), `BADF_VERTEX` where the crate's
    /// vertex stage runs ([`BadfPipelineKey::custom_vertex`]), `BADF_SURFACE` where the
    /// surface is read (`BASE_COLOR`, `EMISSIVE` or `NORMAL_MAP`), and `BADF_LAYER_TEXTURES`
    /// where a layer reads a texture (`RAMP`, `MATCAP`, `PARAMETER_MAPS` or `FACE_SHADOW`).
    pub fn shader_defs(&self) -> Vec<ShaderDefVal> {
        let mut defs: Vec<ShaderDefVal> = self
            .difference(Self::DOUBLE_SIDED)
            .iter_names()
            .map(|(name, _)| format!("BADF_{name}").into())
            .collect();
        if self.reads_curvature() {
            defs.push("BADF_READS_CURVATURE".into());
        }
        if self.intersects(Self::SUN | Self::CHANNELS | Self::PER_LIGHT) {
            defs.push("BADF_LIT".into());
        }
        if self.intersects(Self::CHANNELS | Self::PER_LIGHT) {
            defs.push("BADF_CLUSTERED".into());
        }
        if self.contains(Self::CHANNELS | Self::SHADOWS) || self.contains(Self::LIGHT_SHADOWS) {
            defs.push("BADF_CLUSTERED_SHADOWS".into());
        }
        if self.intersects(Self::SHADOWS | Self::LIGHT_SHADOWS) {
            defs.push("BADF_ANY_SHADOWS".into());
        }
        if self.keys_per_draw() {
            defs.push("BADF_KEYS_PER_DRAW".into());
        }
        if self.entity_frames() {
            defs.push("BADF_ENTITY_FRAMES".into());
        }
        if self.custom_vertex() {
            defs.push("BADF_VERTEX".into());
        }
        if self.intersects(Self::BASE_COLOR | Self::EMISSIVE | Self::NORMAL_MAP) {
            defs.push("BADF_SURFACE".into());
        }
        if self.intersects(Self::LAYER_TEXTURES) {
            defs.push("BADF_LAYER_TEXTURES".into());
        }
        defs
    }
}
