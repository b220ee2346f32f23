//! The scene table: one data texture, [`SCENE_TABLE`], that every BADF material binds at
//! `@binding(4)`, holding what the scene gives every draw that is not in the material:
//!
//! - row 0: the scene lights (which of Bevy's lights are the sun and the channels' lights,
//!   E_ref, and the point and spot channel lights' indices among Bevy's clustered lights, which
//!   the render world fills), written by [`crate::lights`];
//! - from texel [`ENTITY_FRAME_BASE`] on (row 1 on): the per-entity illumination frames,
//!   [`ENTITY_FRAME_TEXELS`] texels per frame source, written by [`crate::frame`];
//! - from texel [`OVERRIDE_BASE`] on: the per-entity layer overrides, [`OVERRIDE_TEXELS`]
//!   texels per distinct set, written by [`crate::overrides`];
//! - from texel [`DRAW_ROW_BASE`] on: the draw rows, one texel per distinct set of an
//!   entity's slots (frame, overrides, keyed layers), written by `tags.rs`;
//! - from texel [`KEYED_BASE`] on: the keyed layers of each entity with per-draw keys, once
//!   per view ([`KEYED_TEXELS`] texels per entity), written by [`crate::keys`].
//!
//! A draw finds its entity's slots by its `MeshTag`, which points at its draw row
//! ([`DrawSlots`], `tags.rs`; the layout at [`DRAW_TAG`]).
//!
//! The main world publishes the texels in resources ([`SceneLightTexels`],
//! [`EntityFrameTexels`], [`LayerOverrideTexels`], [`DrawRowTexels`], [`KeyedDrawTexels`])
//! when they change; the render world writes the part that changed into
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

mod gate;
mod shared_slots;
mod tags;

pub(crate) use gate::{gate_library, insert_library};
pub(crate) use shared_slots::SharedSlots;

pub use tags::{DRAW_ROW_MASK, DRAW_TAG, DrawSlots, DrawTagSystems, EntitySlots, draw_tag};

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

/// The most distinct sets of an entity's slots (its draw rows) at once; past it, an entity
/// whose slots change keeps its last row (one warning).
pub const DRAW_ROW_CAPACITY: usize = 8192;

/// The first texel of the draw rows, after the layer overrides.
pub(crate) const DRAW_ROW_BASE: usize = OVERRIDE_BASE + OVERRIDE_CAPACITY * OVERRIDE_TEXELS;

/// The most entities with per-draw keys at once (each a slot of its own); past it, an entity
/// draws its material's base layers (one warning names it).
pub const KEYED_CAPACITY: usize = 1024;

/// The most views (cameras) an entity's keyed layers are found for each frame; a further view
/// draws its base layers (one warning).
pub const KEYED_VIEWS: usize = 4;

/// Texels of one view's entry in a keyed slot: the view's rotation (its up and back axes,
/// `world_from_view` columns 1 and 2, bit for bit as the view uniform holds them; w = 1 in a
/// written entry), then per layer [`KEYED_LAYER_TEXELS`] texels.
pub const KEYED_ENTRY_TEXELS: usize = 2 + KEYED_LAYER_TEXELS * MAX_LAYERS;

/// Texels of one layer in a keyed entry: its light, profile constants (γ < 0 for the hard
/// step), convex colour, concave colour and shape, as the material's uniform holds them.
pub const KEYED_LAYER_TEXELS: usize = 5;

/// Texels per keyed slot: a header (the number of entries written, 0, 0, 0), then
/// [`KEYED_VIEWS`] entries.
pub const KEYED_TEXELS: usize = 1 + KEYED_VIEWS * KEYED_ENTRY_TEXELS;

/// The first texel of the keyed slots, after the draw rows.
pub(crate) const KEYED_BASE: usize = DRAW_ROW_BASE + DRAW_ROW_CAPACITY;

// The shaders index the table with the width as a constant (`SCENE_TABLE_WIDTH`): it must be
// the texture's width, and a power of two for the index to be a shift and a mask.
const _: () = assert!(DATA_TEXTURE_WIDTH.is_power_of_two());

// Each part starts a row: a part is written in whole rows (the last one padded with zeros).
const _: () = assert!(
    ENTITY_FRAME_BASE.is_multiple_of(DATA_TEXTURE_WIDTH)
        && OVERRIDE_BASE.is_multiple_of(DATA_TEXTURE_WIDTH)
        && DRAW_ROW_BASE.is_multiple_of(DATA_TEXTURE_WIDTH)
        && KEYED_BASE.is_multiple_of(DATA_TEXTURE_WIDTH)
);

/// Rows of the scene table: row 0 the scene lights, then the entity frames, the layer
/// overrides, the draw rows and the keyed slots.
pub(crate) const SCENE_TABLE_ROWS: usize =
    (KEYED_BASE + KEYED_CAPACITY * KEYED_TEXELS).div_ceil(DATA_TEXTURE_WIDTH);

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

/// The draw rows' texels ([`EntitySlots::texel`], one per row, at most
/// [`DRAW_ROW_CAPACITY`]), published by [`write_draw_tags`](tags::write_draw_tags) when a row
/// is written.
#[derive(Resource, ExtractResource, Clone, Debug, Default, PartialEq)]
pub struct DrawRowTexels(pub Vec<Vec4>);

/// The keyed slots' texels, slot after slot ([`KEYED_TEXELS`] each, at most
/// [`KEYED_CAPACITY`] slots), published by [`crate::keys`] when they change.
#[derive(Resource, ExtractResource, Clone, Debug, Default, PartialEq)]
pub struct KeyedDrawTexels(pub Vec<Vec4>);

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
            .init_resource::<DrawRowTexels>()
            .init_resource::<KeyedDrawTexels>()
            .init_resource::<DrawSlots>()
            .configure_sets(
                PostUpdate,
                (
                    KeyedDrawSystems
                        .after(TransformSystems::Propagate)
                        .before(DrawTagSystems),
                    DrawTagSystems.after(TransformSystems::Propagate),
                ),
            )
            .add_systems(PostUpdate, tags::write_draw_tags.in_set(DrawTagSystems))
            .add_plugins((
                ExtractResourcePlugin::<SceneLightTexels>::default(),
                ExtractResourcePlugin::<EntityFrameTexels>::default(),
                ExtractResourcePlugin::<LayerOverrideTexels>::default(),
                ExtractResourcePlugin::<DrawRowTexels>::default(),
                ExtractResourcePlugin::<KeyedDrawTexels>::default(),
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

/// The system set of the keyed draws' system (`PostUpdate`, after transform propagation and
/// the entity frames, before the draw tags): it reads the entity frames' slots.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct KeyedDrawSystems;

/// The render-world system that writes the scene table's texture (in
/// `RenderSystems::PrepareResources`): what changes the render world's texel resources runs before it.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SceneTableSystems;

/// What the render world last wrote: the texture it wrote into.
#[derive(Default)]
struct Written(Option<bevy::render::render_resource::TextureId>);

/// Writes the scene table's changed parts into its texture; everything again when the texture
/// is new (its first frame on the GPU).
#[allow(clippy::too_many_arguments)]
fn write_scene_table(
    lights: Option<Res<SceneLightTexels>>,
    frames: Option<Res<EntityFrameTexels>>,
    overrides: Option<Res<LayerOverrideTexels>>,
    rows: Option<Res<DrawRowTexels>>,
    keyed: Option<Res<KeyedDrawTexels>>,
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
    // Each region where it starts, when it changed (all of them into a new texture).
    let regions = [
        (0, lights.as_ref().map(|r| (r.is_changed(), &r.0))),
        (
            ENTITY_FRAME_BASE,
            frames.as_ref().map(|r| (r.is_changed(), &r.0)),
        ),
        (
            OVERRIDE_BASE,
            overrides.as_ref().map(|r| (r.is_changed(), &r.0)),
        ),
        (DRAW_ROW_BASE, rows.as_ref().map(|r| (r.is_changed(), &r.0))),
        (KEYED_BASE, keyed.as_ref().map(|r| (r.is_changed(), &r.0))),
    ];
    for (first, region) in regions {
        if let Some((changed, texels)) = region
            && (fresh || changed)
        {
            write(first, texels);
        }
    }
}
