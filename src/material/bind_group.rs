//! How a [`BadfMaterial`] binds: its `AsBindGroup`, written out because the derive cannot bind
//! a shared buffer asset (the empty key table) as a uniform, nor bind what the plugin derives
//! from the asset rather than stores in it: the key table is made here from the BADF, keys and
//! frame, the weights are the solved key set's ([`KeyWeightImages`]), κ and the scene table
//! are the shared [`CURVATURE_TEXTURE`] and [`SCENE_TABLE`], bound by their constant handles.
//! Uniforms and textures only — no storage buffer — so the layout is valid under WebGL2-class
//! limits, where a material may bind no storage buffer at all.
//!
//! | binding | what | stages |
//! | --- | --- | --- |
//! | 0 | [`BadfUniform`]: the prepared BADF | vertex, fragment |
//! | 1 | [`BadfKeyTable`](super::BadfKeyTable) (uniform; [`NO_KEY_TABLE`] without keys) | vertex, fragment |
//! | 2 | the key weights (data texture; Bevy's 1×1 fallback without keys) | vertex, fragment |
//! | 3 | κ from the curvature pass (`R32Float`, `R16Float` under [`CurvatureSupport::FragmentHalf`](crate::curvature::CurvatureSupport); the fallback when not read) | fragment |
//! | 4 | the scene table: scene lights, per-entity frames (data texture, shared; [`SCENE_TABLE`](crate::scene_table::SCENE_TABLE)) | vertex, fragment |
//! | 5 | [`BadfSurfaceUniform`]: base colour, emissive, UV transform, cut-off, fog | fragment |
//! | 6, 7 | the base colour texture and its sampler (Bevy's white fallback without one) | fragment |
//! | 8, 9 | the emissive texture and its sampler (the same fallback) | fragment |
//! | 10, 11 | the normal map and its sampler (the same fallback, never read) | fragment |
//! | 12 | the inverse-tonemapping table (3D data texture, shared; [`INVERSE_TONEMAPPING`]) | fragment |
//! | 13 + 2i, 14 + 2i | layer texture slot i < 4 (3 on a device of 16 fragment textures: `layer_textures::slot_count`; ramps, MatCaps, parameter maps; `layer_textures.rs`) and a sampler of its key's filter and addressing (the fallback where the slot is empty or its image missing) | fragment |

use core::num::NonZeroU64;

use bevy::ecs::system::SystemParamItem;
use bevy::ecs::system::lifetimeless::SRes;
use bevy::prelude::*;
use bevy::render::render_asset::RenderAssets;
use bevy::render::render_resource::{
    AsBindGroup, AsBindGroupError, BindGroupLayout, BindGroupLayoutEntry, BindingResources,
    BindingType, BufferBindingType, BufferInitDescriptor, BufferUsages, OwnedBindingResource,
    SamplerBindingType, ShaderStages, ShaderType, TextureSampleType, TextureViewDimension,
    UnpreparedBindGroup, encase,
};
use bevy::render::renderer::RenderDevice;
use bevy::render::storage::GpuShaderBuffer;
use bevy::render::texture::{FallbackImage, GpuImage};

use super::BadfMaterial;
use super::key_table::{BadfKeyTable, NO_KEY_TABLE, prepare_keys};
use super::keyed::KeyWeightImages;
use super::layer_textures::{FIRST_LAYER_TEXTURE_BINDING, TextureSlots, key_sampler, slot_count};
use super::pipeline_key::BadfPipelineKey;
use super::surface::BadfSurfaceUniform;
use super::textures::{FailedSurfaceTextures, is_surface_texture};
use super::uniform::{BadfUniform, prepare_bound};
use crate::curvature::CURVATURE_TEXTURE;
use crate::output::INVERSE_TONEMAPPING;
use crate::scene_table::SCENE_TABLE;

/// A uniform buffer holding `value`.
fn uniform_buffer(
    render_device: &RenderDevice,
    label: &'static str,
    value: &(impl ShaderType + encase::internal::WriteInto),
) -> bevy::render::render_resource::Buffer {
    let mut bytes = encase::UniformBuffer::new(Vec::new());
    bytes.write(value).expect("a uniform always encodes");
    render_device.create_buffer_with_data(&BufferInitDescriptor {
        label: Some(label),
        usage: BufferUsages::UNIFORM,
        contents: bytes.as_ref(),
    })
}

/// Bevy's prepared images, its fallback and the surface textures that failed: what the
/// material's texture bindings are made of.
struct Textures<'a> {
    images: &'a RenderAssets<GpuImage>,
    fallback: &'a FallbackImage,
    failed: Option<&'a FailedSurfaceTextures>,
}

impl Textures<'_> {
    /// A layer texture's image on the GPU: `None` for no handle, one that failed or is not a
    /// 2D colour texture (drawn as absent); not there yet: try again next frame.
    fn layer(&self, handle: Option<&Handle<Image>>) -> Result<Option<&GpuImage>, AsBindGroupError> {
        let Some(h) = handle else { return Ok(None) };
        if self.failed.is_some_and(|f| f.0.contains(&h.id())) {
            return Ok(None);
        }
        let gpu = self.gpu(h)?;
        let view = gpu
            .texture_view_descriptor
            .as_ref()
            .and_then(|v| v.dimension);
        Ok(is_surface_texture(&gpu.texture_descriptor, view).then_some(gpu))
    }

    /// The image on the GPU; not there yet: try again next frame (as the derive does).
    fn gpu(&self, handle: &Handle<Image>) -> Result<&GpuImage, AsBindGroupError> {
        self.images
            .get(handle)
            .ok_or(AsBindGroupError::RetryNextUpdate)
    }

    /// A 2D texture binding: the image, or Bevy's 2D fallback for none.
    fn view(
        &self,
        handle: Option<&Handle<Image>>,
    ) -> Result<OwnedBindingResource, AsBindGroupError> {
        let view = match handle {
            Some(h) => self.gpu(h)?.texture_view.clone(),
            None => self.fallback.d2.texture_view.clone(),
        };
        Ok(OwnedBindingResource::TextureView(
            TextureViewDimension::D2,
            view,
        ))
    }

    /// A surface texture and its own sampler (as imported), where the shader reads it; Bevy's
    /// white fallback for none, and for one that failed to load or is not a colour texture:
    /// the factor alone is drawn (`check_surface_textures` names it).
    fn surface(
        &self,
        handle: Option<&Handle<Image>>,
    ) -> Result<(OwnedBindingResource, OwnedBindingResource), AsBindGroupError> {
        let gpu = match handle {
            Some(h) if self.failed.is_some_and(|f| f.0.contains(&h.id())) => &self.fallback.d2,
            Some(h) => {
                let gpu = self.gpu(h)?;
                let view = gpu
                    .texture_view_descriptor
                    .as_ref()
                    .and_then(|v| v.dimension);
                if is_surface_texture(&gpu.texture_descriptor, view) {
                    gpu
                } else {
                    &self.fallback.d2
                }
            }
            None => &self.fallback.d2,
        };
        Ok((
            OwnedBindingResource::TextureView(TextureViewDimension::D2, gpu.texture_view.clone()),
            OwnedBindingResource::Sampler(SamplerBindingType::Filtering, gpu.sampler.clone()),
        ))
    }
}

/// `h` where the pipeline `key` has `flag` (the shader reads that texture).
fn read(
    h: &Option<Handle<Image>>,
    key: BadfPipelineKey,
    flag: BadfPipelineKey,
) -> Option<&Handle<Image>> {
    h.as_ref().filter(|_| key.contains(flag))
}

impl BadfMaterial {
    /// The layer texture slots (which are bound) and their bindings: slot i's image view (the
    /// 2D fallback for an empty or absent one) and a sampler of its key.
    fn layer_bindings(
        &self,
        textures: &Textures,
        render_device: &RenderDevice,
    ) -> Result<(TextureSlots, Vec<(u32, OwnedBindingResource)>), AsBindGroupError> {
        let count = slot_count(render_device);
        let keys = self.badf.texture_keys();
        let mut images = Vec::new();
        for key in keys.iter().take(count) {
            images.push(textures.layer(self.layer_images.get(&key.image))?);
        }
        let slots = TextureSlots::new(&self.badf, count, |k| {
            let i = keys.iter().position(|x| x == k);
            i.is_some_and(|i| images[i].is_some())
        });
        let mut bindings = Vec::new();
        for i in 0..count {
            let bound = slots.keys().get(i).filter(|(_, on)| *on);
            let image = bound.and(images.get(i).copied().flatten());
            let view = image.map_or(&textures.fallback.d2.texture_view, |g| &g.texture_view);
            let sampler = match bound {
                Some((k, _)) => key_sampler(render_device, k),
                None => textures.fallback.d2.sampler.clone(),
            };
            let binding = FIRST_LAYER_TEXTURE_BINDING + 2 * i as u32;
            let view = OwnedBindingResource::TextureView(TextureViewDimension::D2, view.clone());
            let sampler = OwnedBindingResource::Sampler(SamplerBindingType::Filtering, sampler);
            bindings.extend([(binding, view), (binding + 1, sampler)]);
        }
        Ok((slots, bindings))
    }

    /// The key table and weights, once the weights of the material's key set are solved
    /// (`KeyWeightImages`); before that, and without keys, the zeroed table: the base values.
    fn key_bindings(
        &self,
        key: BadfPipelineKey,
        keyed: Option<&KeyWeightImages>,
        buffers: &RenderAssets<GpuShaderBuffer>,
        render_device: &RenderDevice,
        textures: &Textures,
    ) -> Result<(bevy::render::render_resource::Buffer, OwnedBindingResource), AsBindGroupError>
    {
        let solved = keyed
            .and_then(|k| k.get(&self.keys))
            .filter(|_| key.contains(BadfPipelineKey::KEYS));
        Ok(match solved {
            Some(weights) => (
                uniform_buffer(
                    render_device,
                    "badf_key_table",
                    &prepare_keys(&self.badf, &self.keys, &self.frame),
                ),
                textures.view(Some(weights))?,
            ),
            None => (
                buffers
                    .get(&NO_KEY_TABLE)
                    .ok_or(AsBindGroupError::RetryNextUpdate)?
                    .buffer
                    .clone(),
                textures.view(None)?,
            ),
        })
    }
}

impl AsBindGroup for BadfMaterial {
    type Data = BadfPipelineKey;
    type Param = (
        SRes<RenderAssets<GpuImage>>,
        SRes<FallbackImage>,
        SRes<RenderAssets<GpuShaderBuffer>>,
        Option<SRes<FailedSurfaceTextures>>,
        Option<SRes<KeyWeightImages>>,
    );

    fn label() -> &'static str {
        "BadfMaterial"
    }

    fn bind_group_data(&self) -> Self::Data {
        BadfPipelineKey::from(self)
    }

    fn unprepared_bind_group(
        &self,
        _layout: &BindGroupLayout,
        render_device: &RenderDevice,
        (images, fallback, buffers, failed, keyed): &mut SystemParamItem<'_, '_, Self::Param>,
        _force_no_bindless: bool,
    ) -> Result<UnpreparedBindGroup, AsBindGroupError> {
        let textures = Textures {
            images,
            fallback,
            failed: failed.as_deref(),
        };
        let key = BadfPipelineKey::from(self);
        let (key_table, weights) =
            self.key_bindings(key, keyed.as_deref(), buffers, render_device, &textures)?;
        // κ from the curvature pass (shared) where the shader reads it.
        let curvature = textures.view(key.reads_curvature().then_some(&CURVATURE_TEXTURE))?;
        let scene_table = textures.view(Some(&SCENE_TABLE))?;
        let s = &self.surface;
        let (base_texture, base_sampler) = textures.surface(read(
            &s.base_color_texture,
            key,
            BadfPipelineKey::BASE_COLOR_TEXTURE,
        ))?;
        let (emissive_texture, emissive_sampler) = textures.surface(read(
            &s.emissive_texture,
            key,
            BadfPipelineKey::EMISSIVE_TEXTURE,
        ))?;
        let (normal_map, normal_map_sampler) = textures.surface(read(
            &s.normal_map_texture,
            key,
            BadfPipelineKey::NORMAL_MAP,
        ))?;
        let inverse_tonemapping = OwnedBindingResource::TextureView(
            TextureViewDimension::D3,
            textures.gpu(&INVERSE_TONEMAPPING)?.texture_view.clone(),
        );
        let (slots, layer_textures) = self.layer_bindings(&textures, render_device)?;
        let uniform = uniform_buffer(
            render_device,
            "badf_uniform",
            &prepare_bound(&self.badf, &self.frame, &slots),
        );
        let surface = uniform_buffer(
            render_device,
            "badf_surface",
            &BadfSurfaceUniform::new(&self.surface, self.alpha_mode, self.fog_enabled),
        );
        Ok(UnpreparedBindGroup {
            bindings: BindingResources(
                vec![
                    (0, OwnedBindingResource::Buffer(uniform)),
                    (1, OwnedBindingResource::Buffer(key_table)),
                    (2, weights),
                    (3, curvature),
                    (4, scene_table),
                    (5, OwnedBindingResource::Buffer(surface)),
                    (6, base_texture),
                    (7, base_sampler),
                    (8, emissive_texture),
                    (9, emissive_sampler),
                    (10, normal_map),
                    (11, normal_map_sampler),
                    (12, inverse_tonemapping),
                ]
                .into_iter()
                .chain(layer_textures)
                .collect(),
            ),
        })
    }

    fn bind_group_layout_entries(
        render_device: &RenderDevice,
        _force_no_bindless: bool,
    ) -> Vec<BindGroupLayoutEntry> {
        let both = ShaderStages::VERTEX | ShaderStages::FRAGMENT;
        let uniform = |binding, size: NonZeroU64| BindGroupLayoutEntry {
            binding,
            visibility: both,
            ty: BindingType::Buffer {
                ty: BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: Some(size),
            },
            count: None,
        };
        let texture = |binding, visibility, filterable| BindGroupLayoutEntry {
            binding,
            visibility,
            ty: BindingType::Texture {
                sample_type: TextureSampleType::Float { filterable },
                view_dimension: TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        let sampler = |binding| BindGroupLayoutEntry {
            binding,
            visibility: ShaderStages::FRAGMENT,
            ty: BindingType::Sampler(SamplerBindingType::Filtering),
            count: None,
        };
        let fragment = ShaderStages::FRAGMENT;
        let mut surface = uniform(5, BadfSurfaceUniform::min_size());
        surface.visibility = fragment;
        let layer_textures = (0..slot_count(render_device) as u32).flat_map(|i| {
            let binding = FIRST_LAYER_TEXTURE_BINDING + 2 * i;
            [texture(binding, fragment, true), sampler(binding + 1)]
        });
        let mut entries = vec![
            uniform(0, BadfUniform::min_size()),
            uniform(1, BadfKeyTable::min_size()),
            texture(2, both, false),
            texture(3, fragment, false),
            texture(4, both, false),
            surface,
            texture(6, fragment, true),
            sampler(7),
            texture(8, fragment, true),
            sampler(9),
            texture(10, fragment, true),
            sampler(11),
            BindGroupLayoutEntry {
                binding: 12,
                visibility: fragment,
                ty: BindingType::Texture {
                    sample_type: TextureSampleType::Float { filterable: false },
                    view_dimension: TextureViewDimension::D3,
                    multisampled: false,
                },
                count: None,
            },
        ];
        entries.extend(layer_textures);
        entries
    }
}
