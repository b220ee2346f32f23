//! The scene table: one data texture, [`SCENE_TABLE`], that every BADF material binds at
//! `@binding(4)`, holding what the scene gives every draw that is not in the material:
//!
//! - row 0: the scene lights (which of Bevy's lights are the sun and the channels' lights,
//!   E_ref, and the point and spot channel lights' indices among Bevy's clustered lights, which
//!   the render world fills), written by [`crate::lights`];
//! - from texel [`ENTITY_FRAME_BASE`] on (row 1 on): the per-entity illumination frames,
//!   [`ENTITY_FRAME_TEXELS`] texels per frame source, written by [`crate::frame`];
//! - from texel [`OVERRIDE_BASE`] on: the per-entity layer overrides, [`OVERRIDE_TEXELS`]
//!   texels per distinct set, written by [`crate::overrides`].
//!
//! A draw finds its entity's slots by its `MeshTag`, which one system composes from both
//! ([`DrawSlots`], `tags.rs`; the layout at [`DRAW_TAG`]).
//!
//! The main world publishes the texels in three resources ([`SceneLightTexels`],
//! [`EntityFrameTexels`], [`LayerOverrideTexels`]) when they change; the render world writes
//! the part that changed into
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
use bevy::transform::TransformSystems;

use crate::data_texture::{DATA_TEXTURE_WIDTH, data_image};
use crate::model::MAX_LAYERS;

mod shared_slots;
mod tags;

pub(crate) use shared_slots::SharedSlots;

pub use tags::{
    DRAW_TAG, DrawSlots, DrawTagSystems, FRAME_SLOT_BITS, FRAME_SLOT_MASK, OVERRIDE_SLOT_MASK,
    draw_tag,
};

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

/// The most distinct sets of layer overrides at once (each a slot, shared by every entity
/// with the same overrides); past it, an entity with a new set draws its material's layers
/// (one warning names it).
pub const OVERRIDE_CAPACITY: usize = 4096;

/// Texels per override slot: per layer i, texel i is (colour multiplier rgb, alpha scale),
/// then texel `MAX_LAYERS + i / 4`, component `i % 4`, is its offset shift (rad).
pub const OVERRIDE_TEXELS: usize = MAX_LAYERS + MAX_LAYERS / 4;

/// The first texel of the layer overrides, after the entity frames.
pub(crate) const OVERRIDE_BASE: usize =
    ENTITY_FRAME_BASE + ENTITY_FRAME_CAPACITY * ENTITY_FRAME_TEXELS;

// The shaders index the table with the width as a constant (`SCENE_TABLE_WIDTH`): it must be
// the texture's width, and a power of two for the index to be a shift and a mask.
const _: () = assert!(DATA_TEXTURE_WIDTH.is_power_of_two());

/// Rows of the scene table: row 0 the scene lights, then the entity frames, then the layer
/// overrides.
pub(crate) const SCENE_TABLE_ROWS: usize =
    (OVERRIDE_BASE + OVERRIDE_CAPACITY * OVERRIDE_TEXELS).div_ceil(DATA_TEXTURE_WIDTH);

/// The scene lights' texels (row 0; `lights::SceneLightsUniform::texels`), published by
/// [`crate::lights`] when they change.
#[derive(Resource, ExtractResource, Clone, Debug, Default, PartialEq)]
pub struct SceneLightTexels(pub Vec<Vec4>);

/// The entity frames' texels, slot after slot ([`ENTITY_FRAME_TEXELS`] each, at most
/// [`ENTITY_FRAME_CAPACITY`] slots), published by [`crate::frame`] when they change.
#[derive(Resource, ExtractResource, Clone, Debug, Default, PartialEq)]
pub struct EntityFrameTexels(pub Vec<Vec4>);

/// The layer overrides' texels, slot after slot ([`OVERRIDE_TEXELS`] each, at most
/// [`OVERRIDE_CAPACITY`] slots), published by [`crate::overrides`] when they change.
#[derive(Resource, ExtractResource, Clone, Debug, Default, PartialEq)]
pub struct LayerOverrideTexels(pub Vec<Vec4>);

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
            .init_resource::<LayerOverrideTexels>()
            .init_resource::<DrawSlots>()
            .configure_sets(
                PostUpdate,
                DrawTagSystems.after(TransformSystems::Propagate),
            )
            .add_systems(PostUpdate, tags::write_draw_tags.in_set(DrawTagSystems))
            .add_plugins((
                ExtractResourcePlugin::<SceneLightTexels>::default(),
                ExtractResourcePlugin::<EntityFrameTexels>::default(),
                ExtractResourcePlugin::<LayerOverrideTexels>::default(),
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
/// [`EntityFrameTexels`] or [`LayerOverrideTexels`] runs before it.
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
    overrides: Option<Res<LayerOverrideTexels>>,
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
    if let Some(overrides) = overrides
        && (fresh || overrides.is_changed())
    {
        write(OVERRIDE_BASE, &overrides.0);
    }
}
