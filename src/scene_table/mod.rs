//! The scene table: one data texture, [`SCENE_TABLE`], that every BADF material binds at
//! `@binding(4)`, holding what the scene gives every draw that is not in the material:
//!
//! - row 0: the scene lights (which of Bevy's lights are the sun and the channels' lights,
//!   E_ref, and the point and spot channel lights' indices among Bevy's clustered lights, which
//!   the render world fills), written by [`crate::lights`];
//! - from texel [`ENTITY_FRAME_BASE`] on (row 1 on): the per-entity illumination frames,
//!   [`ENTITY_FRAME_TEXELS`] texels per frame source, written by [`crate::frame`]; a draw finds its
//!   entity's texels by its `MeshTag` ([`ENTITY_FRAME_TAG`]; `shaders/entity_frame.wgsl`).
//!
//! The main world publishes the texels in two resources ([`SceneLightTexels`],
//! [`EntityFrameTexels`]) when they change; the render world writes the part that changed into
//! the texture (`RenderQueue::write_texture`). A moving light or frame source so writes no asset
//! and rebuilds no bind group: the texture is created once, at its full size, and never
//! re-created.

use bevy::asset::uuid_handle;
use bevy::math::Vec4;
use bevy::prelude::*;
use bevy::render::extract_resource::{ExtractResource, ExtractResourcePlugin};
use bevy::render::render_asset::RenderAssets;
use bevy::render::render_resource::{
    Extent3d, Origin3d, TexelCopyBufferLayout, TexelCopyTextureInfo, TextureAspect,
};
use bevy::render::renderer::RenderQueue;
use bevy::render::texture::GpuImage;
use bevy::render::{Render, RenderApp, RenderSystems};
use bevy::shader::load_shader_library;

use crate::data_texture::{DATA_TEXTURE_WIDTH, data_image};

/// The scene table's texture (`Rgba32Float`, [`DATA_TEXTURE_WIDTH`] × [`SCENE_TABLE_ROWS`]
/// texels), bound by every BADF material.
pub(crate) const SCENE_TABLE: Handle<Image> = uuid_handle!("5d0a7c3e-2b8f-4d6a-9e41-7f3b2c1d0e59");

/// The most distinct illumination frame sources at once (each a slot, shared by every entity
/// with that source); past it, an entity with a new source draws with its material's frame
/// (one warning names it).
pub const ENTITY_FRAME_CAPACITY: usize = 4096;

/// Texels per frame slot: the unit quaternion of the source's rotation R_entity (xyzw, w ≥ 0),
/// then (its space code (`FrameSpace`), 1 (a written row), 0, 0); `frame::entity_frame_row`.
pub const ENTITY_FRAME_TEXELS: usize = 2;

/// The first texel of the entity frames: the start of row 1.
pub(crate) const ENTITY_FRAME_BASE: usize = DATA_TEXTURE_WIDTH;

/// The bit of a `MeshTag` that says the rest is the entity's frame slot. Tags the plugin does
/// not set (this bit clear) are left to the app and mean "no entity frame".
pub const ENTITY_FRAME_TAG: u32 = 1 << 31;

/// Rows of the scene table: row 0 the scene lights, then the entity frames.
pub(crate) const SCENE_TABLE_ROWS: usize =
    1 + (ENTITY_FRAME_CAPACITY * ENTITY_FRAME_TEXELS).div_ceil(DATA_TEXTURE_WIDTH);

/// The scene lights' texels (row 0; `lights::SceneLightsUniform::texels`), published by
/// [`crate::lights`] when they change.
#[derive(Resource, ExtractResource, Clone, Debug, Default, PartialEq)]
pub struct SceneLightTexels(pub Vec<Vec4>);

/// The entity frames' texels, slot after slot ([`ENTITY_FRAME_TEXELS`] each, at most
/// [`ENTITY_FRAME_CAPACITY`] slots), published by [`crate::frame`] when they change.
#[derive(Resource, ExtractResource, Clone, Debug, Default, PartialEq)]
pub struct EntityFrameTexels(pub Vec<Vec4>);

/// Adds the scene table, its resources and its render-world writer; added by the lights and
/// frame plugins (and so by [`BadfPlugin`](crate::BadfPlugin)).
pub struct SceneTablePlugin;

impl Plugin for SceneTablePlugin {
    fn build(&self, app: &mut App) {
        let texels = DATA_TEXTURE_WIDTH * SCENE_TABLE_ROWS;
        app.world_mut()
            .resource_mut::<Assets<Image>>()
            .insert(&SCENE_TABLE, data_image(&vec![0.0; texels * 4], false))
            .expect("a uuid handle can always be inserted");
        load_shader_library!(app, "shaders/scene_table.wgsl");
        load_shader_library!(app, "shaders/entity_frame.wgsl");
        app.init_resource::<SceneLightTexels>()
            .init_resource::<EntityFrameTexels>()
            .add_plugins((
                ExtractResourcePlugin::<SceneLightTexels>::default(),
                ExtractResourcePlugin::<EntityFrameTexels>::default(),
            ));
        if let Some(render_app) = app.get_sub_app_mut(RenderApp) {
            render_app.add_systems(
                Render,
                write_scene_table
                    .in_set(RenderSystems::PrepareResources)
                    .in_set(SceneTableSystems),
            );
        }
    }
}

/// The render-world system that writes the scene table's texture (in
/// `RenderSystems::PrepareResources`): what changes the render world's [`SceneLightTexels`] or
/// [`EntityFrameTexels`] runs before it.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SceneTableSystems;

/// What the render world last wrote: the texture it wrote into.
#[derive(Default)]
struct Written(Option<bevy::render::render_resource::TextureId>);

/// Writes the scene table's changed parts into its texture; everything again when the texture
/// is new (its first frame on the GPU).
fn write_scene_table(
    lights: Option<Res<SceneLightTexels>>,
    frames: Option<Res<EntityFrameTexels>>,
    images: Res<RenderAssets<GpuImage>>,
    queue: Res<RenderQueue>,
    mut written: Local<Written>,
) {
    let Some(gpu) = images.get(&SCENE_TABLE) else {
        return;
    };
    let fresh = written.0 != Some(gpu.texture.id());
    written.0 = Some(gpu.texture.id());
    let write = |first: usize, texels: &[Vec4]| {
        if texels.is_empty() {
            return;
        }
        // Whole rows from the first one touched, the tail padded with zeros.
        let row = first / DATA_TEXTURE_WIDTH;
        let lead = first - row * DATA_TEXTURE_WIDTH;
        let rows = (lead + texels.len()).div_ceil(DATA_TEXTURE_WIDTH);
        let rows = rows.min(SCENE_TABLE_ROWS - row);
        let mut data = vec![Vec4::ZERO; rows * DATA_TEXTURE_WIDTH];
        let n = texels.len().min(data.len() - lead);
        data[lead..lead + n].copy_from_slice(&texels[..n]);
        queue.write_texture(
            TexelCopyTextureInfo {
                texture: &gpu.texture,
                mip_level: 0,
                origin: Origin3d {
                    x: 0,
                    y: row as u32,
                    z: 0,
                },
                aspect: TextureAspect::All,
            },
            bytemuck::cast_slice(&data),
            TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some((DATA_TEXTURE_WIDTH * 16) as u32),
                rows_per_image: None,
            },
            Extent3d {
                width: DATA_TEXTURE_WIDTH as u32,
                height: rows as u32,
                depth_or_array_layers: 1,
            },
        );
    };
    if let Some(lights) = lights
        && (fresh || lights.is_changed())
    {
        write(0, &lights.0);
    }
    if let Some(frames) = frames
        && (fresh || frames.is_changed())
    {
        write(ENTITY_FRAME_BASE, &frames.0);
    }
}
