//! [`BadfMaterial`], the asset: what the artist authored (a BADF, its frame and keys, the
//! surface, the output), as a Bevy [`Material`]. What the plugin derives from it (the prepared
//! uniforms, the key table, the bound key weights, κ and the scene table) is made in the render
//! world when the material is prepared (`bind_group.rs`), never written back into the asset.

use std::collections::BTreeMap;

use bevy::asset::{embedded_path, uuid_handle};
use bevy::image::ImageLoaderSettings;
use bevy::mesh::MeshVertexBufferLayoutRef;
use bevy::pbr::{MaterialPipeline, MaterialPipelineKey};
use bevy::prelude::*;
use bevy::render::render_resource::{Face, RenderPipelineDescriptor, SpecializedMeshPipelineError};
use bevy::shader::{ShaderDefVal, ShaderRef};

use super::pipeline_key::BadfPipelineKey;
use super::surface::BadfSurface;
use crate::model::{Badf, BadfError, ColorSource, IlluminationFrame, Keys, Range, Unit, check};

/// The vertex shader of materials with per-draw values (`shaders/badf_vertex.wgsl`: Bevy's
/// mesh vertex stage plus the draw's key weights and frame).
pub(crate) const BADF_VERTEX_SHADER: Handle<Shader> =
    uuid_handle!("c8e0a3f2-6d1b-4e8a-b5c7-3f9d2a1e4b60");

/// A mesh material that shades with a layered BADF.
///
/// Colours are display-referred sRGB and composited in that space (like an image editor); the
/// shader converts the composite to linear light once at the end and, in the default
/// [`BadfOutput::Authored`](crate::output::BadfOutput) output, undoes the camera's display
/// transform, so that (without dithering) an sRGB target stores the composite's value to
/// within the target's rounding, wherever the tonemapper can show it (`docs/output.md`).
///
/// Works with any mesh Bevy's default mesh pipeline draws (skinned, morphed, instanced): the
/// fragment shader is replaced, and, where the material has frame-lit layers or keys per draw,
/// the main pass's vertex shader by the crate's mirror of Bevy's (`BADF_VERTEX_SHADER`, which
/// adds the draw's frame and key weights). The normal is read from the mesh, and, where the surface
/// uses them, the first UV set (textures) and the vertex colours (× the base colour).
///
/// Every change is validated ([`BadfMaterial::validate`]) when the asset is added or modified:
/// an invalid BADF or key set is logged with its field and range and replaced by the last
/// valid one this material had.
///
/// Its bindings (its `AsBindGroup`, in `material/bind_group.rs`): 0 the uniform
/// ([`BadfUniform`](super::BadfUniform)), 1 the key table (a uniform buffer), 2 the key
/// weights, 3 κ and 4 the scene table (data textures), 5 the surface
/// ([`BadfSurfaceUniform`](super::BadfSurfaceUniform)), 6–7 the base colour texture and its
/// sampler, 8–9 the emissive texture and its sampler, 10–11 the normal map and its sampler, 12
/// the inverse-tonemapping table ([`INVERSE_TONEMAPPING`](crate::output::INVERSE_TONEMAPPING))
/// — uniforms, textures and samplers only,
/// so the material binds under WebGL2-class limits.
#[derive(Asset, Reflect, Debug, Clone, PartialEq)]
#[reflect(Debug, Clone)]
pub struct BadfMaterial {
    /// The BADF.
    pub badf: Badf,
    /// The illumination frame, for the entities drawing this material without an
    /// `IlluminationFrameSource` (`crate::frame`); an entity with one is drawn with its own
    /// frame, which never writes this field.
    pub frame: IlluminationFrame,
    /// The textured model's inputs: base colour (factor × texture × vertex colour), emissive,
    /// UV transform ([`BadfSurface`]; the default is a white surface, which changes nothing).
    pub surface: BadfSurface,
    /// glTF's three modes: [`AlphaMode::Opaque`] (default); [`AlphaMode::Mask`]`(cut_off)`,
    /// cut-off in `[0, 1]`: fragments whose base alpha is below it are discarded in every pass
    /// (shadows included); [`AlphaMode::Blend`]: blended by the composite's alpha × the base
    /// alpha. Bevy's other modes are handed to Bevy's pipeline as they are.
    pub alpha_mode: AlphaMode,
    /// Draw back faces too (their normal is flipped towards the viewer).
    pub double_sided: bool,
    /// What the composite means to the camera's tonemapper and exposure
    /// ([`BadfOutput`](crate::output::BadfOutput)): `Authored` (default), what the screen
    /// shows; `Scene`, linear radiance tonemapped like an unlit `StandardMaterial`.
    pub output: crate::output::BadfOutput,
    /// Whether the camera's `DistanceFog` applies (as `StandardMaterial::fog_enabled`;
    /// default true).
    pub fog_enabled: bool,
    /// Key directions (Section 3.4): the layers' values at a few directions, interpolated in
    /// between by biharmonic weights. Empty: no directional control. An entity with its own
    /// [`BadfKeys`](super::BadfKeys) draws those instead (this field is never written by the
    /// plugin). The weights are solved once per key set,
    /// off the frame ([`KeyWeightCache`](super::KeyWeightCache)); until they are ready the
    /// material draws its base values.
    pub keys: Keys,
    /// Draw a debug view instead of the BADF.
    pub debug_view: BadfDebugView,
    /// The images of the layers' textures ([`Layer::textures`](crate::model::Layer::textures):
    /// ramps, MatCaps, parameter maps) by the asset path the BADF names them with. The preset
    /// loader fills it ([`BadfMaterial::load_layer_images`]); a material made in code adds
    /// its own ([`BadfMaterial::with_layer_image`]). A named image missing here, failing to
    /// load or not a 2D colour texture is drawn as absent (the layer without that texture),
    /// with one warning naming it.
    pub layer_images: BTreeMap<String, Handle<Image>>,
}

/// What a [`BadfMaterial`] draws instead of its BADF, for debugging.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Reflect)]
pub enum BadfDebugView {
    /// The BADF (no debug view).
    #[default]
    Off,
    /// κ from the curvature pass as a diverging colour map
    /// ([`debug_color`](crate::curvature::debug_color): white flat, red convex, blue concave).
    Curvature,
}

impl BadfMaterial {
    /// A material for a validated `badf`, in the world illumination frame, without keys.
    pub fn new(badf: Badf) -> Result<Self, BadfError> {
        let material = Self::from(badf);
        material.validate()?;
        Ok(material)
    }

    /// Validates the material's BADF and keys ([`crate::model::validate`]: ranges, the level,
    /// key count, directions and spacing, every layer at every key).
    pub fn validate(&self) -> Result<(), BadfError> {
        crate::model::validate(&self.badf, &self.keys)?;
        self.surface.validate()?;
        if let AlphaMode::Mask(cut_off) = self.alpha_mode {
            check(
                "alpha_mode.cut_off",
                f64::from(cut_off),
                Range::new(0.0, 1.0, Unit::Number),
            )?;
        }
        Ok(())
    }

    /// Whether the shader reads the base colour: some layer takes it
    /// ([`ColorSource::TimesBase`](crate::model::ColorSource::TimesBase)), or the alpha mode
    /// uses its alpha (mask, blend).
    pub fn reads_base_color(&self) -> bool {
        self.badf
            .layers
            .iter()
            .any(|l| l.color_source == ColorSource::TimesBase)
            || !matches!(self.alpha_mode, AlphaMode::Opaque)
    }

    /// The same material on `surface`.
    pub fn with_surface(mut self, surface: BadfSurface) -> Self {
        self.surface = surface;
        self
    }

    /// Whether a layer has shape features, or a key gives it some.
    pub fn uses_shape(&self) -> bool {
        self.badf.uses_shape()
            || self
                .keys
                .keys
                .iter()
                .any(|k| k.layers.iter().any(|l| l.keys_shape()))
    }

    /// Whether the material reads κ from the curvature pass (shape features or the curvature
    /// debug view), so the cameras that see it run the pass.
    pub fn reads_curvature(&self) -> bool {
        self.uses_shape() || self.debug_view == BadfDebugView::Curvature
    }

    /// The same material drawing `view` instead of the BADF.
    pub fn with_debug_view(mut self, view: BadfDebugView) -> Self {
        self.debug_view = view;
        self
    }

    /// The same material with key directions, validated against its BADF (the weights are
    /// solved once the material is added).
    pub fn with_keys(mut self, keys: Keys) -> Result<Self, BadfError> {
        crate::model::validate(&self.badf, &keys)?;
        self.keys = keys;
        Ok(self)
    }

    /// The same material with `image` as the layer texture named `path`.
    pub fn with_layer_image(mut self, path: impl Into<String>, image: Handle<Image>) -> Self {
        self.layer_images.insert(path.into(), image);
        self
    }

    /// Loads every layer texture the BADF names that [`BadfMaterial::layer_images`] lacks, as
    /// stored (no sRGB decoding: ramp and MatCap texels are the display-referred colours the
    /// BADF composites; the maps are data), through `load` (e.g. `|path, settings|
    /// server.load_builder().with_settings(settings).load(path)`, or a loader's
    /// `load_builder`).
    pub fn load_layer_images(
        &mut self,
        mut load: impl FnMut(String, fn(&mut ImageLoaderSettings)) -> Handle<Image>,
    ) {
        for key in self.badf.texture_keys() {
            if let std::collections::btree_map::Entry::Vacant(e) =
                self.layer_images.entry(key.image)
            {
                let handle = load(e.key().clone(), as_stored);
                e.insert(handle);
            }
        }
    }

    /// The same material with another illumination frame.
    pub fn with_frame(mut self, frame: IlluminationFrame) -> Self {
        self.frame = frame;
        self
    }
}

/// Layer textures load as stored: no sRGB decoding.
fn as_stored(settings: &mut ImageLoaderSettings) {
    settings.is_srgb = false;
}

impl From<Badf> for BadfMaterial {
    /// Wraps a BADF without validating it here; the material is validated when added.
    fn from(badf: Badf) -> Self {
        Self {
            badf,
            frame: IlluminationFrame::WORLD,
            surface: BadfSurface::default(),
            alpha_mode: AlphaMode::Opaque,
            double_sided: false,
            fog_enabled: true,
            output: crate::output::BadfOutput::Authored,
            keys: Keys::default(),
            debug_view: BadfDebugView::Off,
            layer_images: BTreeMap::new(),
        }
    }
}

impl From<&BadfMaterial> for BadfPipelineKey {
    fn from(material: &BadfMaterial) -> Self {
        BadfPipelineKey::new(&material.badf, &material.frame)
            .with_shape(material.uses_shape())
            .with_keys(!material.keys.is_empty())
            .with_keys_per_pixel(material.keys.per_pixel())
            .with_keys_depth(material.keys.depth_axis().is_some())
            .with_debug_curvature(material.debug_view == BadfDebugView::Curvature)
            .with_double_sided(material.double_sided)
            .with_surface(
                material.reads_base_color(),
                material.surface.base_color_texture.is_some(),
                material.surface.is_emissive(),
                material.surface.emissive_texture.is_some(),
                matches!(material.alpha_mode, AlphaMode::Mask(_)),
            )
            .with_normal_map(material.surface.normal_map_texture.is_some())
            .with_layer_textures(&material.badf)
            .with_if(
                BadfPipelineKey::SCENE_OUTPUT,
                material.output == crate::output::BadfOutput::Scene,
            )
    }
}

impl Material for BadfMaterial {
    fn fragment_shader() -> ShaderRef {
        ShaderRef::Path(
            bevy::asset::AssetPath::from_path_buf(embedded_path!("shaders/badf_material.wgsl"))
                .with_source("embedded"),
        )
    }

    fn prepass_fragment_shader() -> ShaderRef {
        ShaderRef::Path(
            bevy::asset::AssetPath::from_path_buf(embedded_path!("shaders/badf_prepass.wgsl"))
                .with_source("embedded"),
        )
    }

    fn alpha_mode(&self) -> AlphaMode {
        self.alpha_mode
    }

    fn specialize(
        pipeline: &MaterialPipeline,
        descriptor: &mut RenderPipelineDescriptor,
        _layout: &MeshVertexBufferLayoutRef,
        key: MaterialPipelineKey<Self>,
    ) -> Result<(), SpecializedMeshPipelineError> {
        let mut defs = key.bind_group_data.shader_defs();
        // The slots the look reads, of those the device's layout has.
        let slots = super::layer_textures::bound_slots(&descriptor.layout)
            .min(key.bind_group_data.texture_slots());
        defs.push(ShaderDefVal::UInt("BADF_LAYER_TEXTURE_SLOTS".into(), slots));
        defs.extend(crate::output::shader_defs(
            key.bind_group_data.contains(BadfPipelineKey::SCENE_OUTPUT),
            key.bind_group_data.contains(BadfPipelineKey::EMISSIVE),
            key.mesh_key,
        ));
        // Values constant per draw (key weights, the draw's frame) come from the crate's vertex
        // stage, in the main pass only (the prepass and shadow passes keep their own vertex
        // shaders).
        if key.bind_group_data.custom_vertex()
            && descriptor.vertex.shader == pipeline.mesh_pipeline.shader
        {
            descriptor.vertex.shader = BADF_VERTEX_SHADER;
            descriptor.vertex.shader_defs.extend(defs.iter().cloned());
        }
        if let Some(fragment) = descriptor.fragment.as_mut() {
            fragment.shader_defs.extend(defs);
        }
        descriptor.primitive.cull_mode =
            if key.bind_group_data.contains(BadfPipelineKey::DOUBLE_SIDED) {
                None
            } else {
                Some(Face::Back)
            };
        Ok(())
    }
}
