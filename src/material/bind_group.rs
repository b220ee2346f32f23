//! How a [`BadfMaterial`] binds: its `AsBindGroup`, written out because the derive cannot bind
//! a shared buffer asset (the key table) as a uniform. Uniforms and textures only — no storage
//! buffer — so the layout is valid under WebGL2-class limits, where a material may bind no
//! storage buffer at all.
//!
//! | binding | what | stages |
//! | --- | --- | --- |
//! | 0 | [`BadfUniform`]: the prepared BADF | vertex, fragment |
//! | 1 | [`BadfKeyTable`](super::BadfKeyTable) (uniform; [`NO_KEY_TABLE`] without keys) | vertex, fragment |
//! | 2 | the key weights (data texture; Bevy's 1×1 fallback without keys) | vertex, fragment |
//! | 3 | κ from the curvature pass (`R32Float`; the fallback when not read) | fragment |
//! | 4 | the scene-lights table (data texture, shared) | fragment |

use core::num::NonZeroU64;

use bevy::ecs::system::SystemParamItem;
use bevy::ecs::system::lifetimeless::SRes;
use bevy::prelude::*;
use bevy::render::render_asset::RenderAssets;
use bevy::render::render_resource::{
    AsBindGroup, AsBindGroupError, BindGroupLayout, BindGroupLayoutEntry, BindingResources,
    BindingType, BufferBindingType, BufferInitDescriptor, BufferUsages, OwnedBindingResource,
    ShaderStages, ShaderType, TextureSampleType, TextureViewDimension, UnpreparedBindGroup, encase,
};
use bevy::render::renderer::RenderDevice;
use bevy::render::storage::GpuShaderBuffer;
use bevy::render::texture::{FallbackImage, GpuImage};

use super::BadfMaterial;
use super::key_table::{BadfKeyTable, NO_KEY_TABLE};
use super::pipeline_key::BadfPipelineKey;
use super::uniform::{BadfUniform, prepare};

impl AsBindGroup for BadfMaterial {
    type Data = BadfPipelineKey;
    type Param = (
        SRes<RenderAssets<GpuImage>>,
        SRes<FallbackImage>,
        SRes<RenderAssets<GpuShaderBuffer>>,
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
        (images, fallback, buffers): &mut SystemParamItem<'_, '_, Self::Param>,
        _force_no_bindless: bool,
    ) -> Result<UnpreparedBindGroup, AsBindGroupError> {
        // An image or buffer not on the GPU yet: try again next frame (as the derive does).
        let texture = |handle: Option<&Handle<Image>>| {
            let view = match handle {
                Some(h) => images
                    .get(h)
                    .ok_or(AsBindGroupError::RetryNextUpdate)?
                    .texture_view
                    .clone(),
                None => fallback.d2.texture_view.clone(),
            };
            Ok::<_, AsBindGroupError>(OwnedBindingResource::TextureView(
                TextureViewDimension::D2,
                view,
            ))
        };
        let key_table = buffers
            .get(self.key_table.as_ref().unwrap_or(&NO_KEY_TABLE))
            .ok_or(AsBindGroupError::RetryNextUpdate)?
            .buffer
            .clone();
        let weights = texture(self.key_weights.as_ref())?;
        let curvature = texture(self.curvature.as_ref())?;
        let scene_lights = texture(Some(&self.scene_lights))?;
        let mut bytes = encase::UniformBuffer::new(Vec::new());
        bytes
            .write(&prepare(&self.badf, &self.frame))
            .expect("a BadfUniform always encodes");
        let uniform = render_device.create_buffer_with_data(&BufferInitDescriptor {
            label: Some("badf_uniform"),
            usage: BufferUsages::UNIFORM,
            contents: bytes.as_ref(),
        });
        Ok(UnpreparedBindGroup {
            bindings: BindingResources(vec![
                (0, OwnedBindingResource::Buffer(uniform)),
                (1, OwnedBindingResource::Buffer(key_table)),
                (2, weights),
                (3, curvature),
                (4, scene_lights),
            ]),
        })
    }

    fn bind_group_layout_entries(
        _render_device: &RenderDevice,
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
        let texture = |binding, visibility| BindGroupLayoutEntry {
            binding,
            visibility,
            ty: BindingType::Texture {
                sample_type: TextureSampleType::Float { filterable: false },
                view_dimension: TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        vec![
            uniform(0, BadfUniform::min_size()),
            uniform(1, BadfKeyTable::min_size()),
            texture(2, both),
            texture(3, ShaderStages::FRAGMENT),
            texture(4, ShaderStages::FRAGMENT),
        ]
    }
}
