//! Only when needed: which cameras run the curvature pass (those that see an entity marked
//! [`ReadsCurvature`], or ask for the pass's output), the prepasses it needs, and the shared κ
//! texture. Main-world systems in `PostUpdate`.

use std::any::TypeId;

use bevy::asset::{RenderAssetUsages, uuid_handle};
use bevy::camera::visibility::VisibleEntities;
use bevy::core_pipeline::prepass::{DepthPrepass, NormalPrepass};
use bevy::prelude::*;
use bevy::render::extract_component::ExtractComponent;
use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat, TextureUsages};
use bevy::render::sync_component::SyncComponent;

use super::pass::{CurvatureBindGroup, CurvatureParams, CurvaturePipelineId};
use super::settings::{CurvatureAov, CurvatureSettings};

/// The κ texture every material with shape features binds (`R32Float`). The pass of each
/// camera rewrites the camera's viewport of it just before that camera's main pass; it is
/// created when some camera first needs κ and removed when none does. Whoever binds it rebinds
/// when [`CurvatureTexture::generation`] changes.
pub const CURVATURE_TEXTURE: Handle<Image> = uuid_handle!("0f5c8e0e-5d7a-4c38-9f57-6c2b1d3e8a41");

/// The κ texture grows in steps of this many pixels (so resizing a window does not recreate
/// it every frame).
const SIZE_STEP: u32 = 256;

/// On a mesh entity whose material reads κ (for BADF materials the material plugin keeps it
/// up to date): every active 3D camera that sees such an entity (after culling and render
/// layers) runs the curvature pass.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ReadsCurvature;

/// On a camera that sees an entity reading κ: the pass runs for it, with these settings
/// (the camera's [`CurvatureSettings`], or the last valid ones if an edit is invalid).
/// Inserted and removed by the plugin; read it to see whether the pass runs.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct CurvaturePass {
    /// The settings in effect.
    pub settings: CurvatureSettings,
}

/// On a camera: the prepass components the plugin added to it for the pass, so that it removes
/// only those when the pass is no longer needed.
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct ManagedPrepass {
    normal: bool,
    depth: bool,
}

/// The render world's copy of a camera's [`CurvaturePass`] and [`CurvatureAov`].
#[derive(Component, Clone, Debug)]
pub struct ExtractedCurvature {
    /// The settings in effect.
    pub settings: CurvatureSettings,
    /// Output images (κ, normal), if the camera asked for them.
    pub aov: Option<(AssetId<Image>, AssetId<Image>)>,
}

impl SyncComponent for CurvaturePass {
    type Target = (
        ExtractedCurvature,
        CurvaturePipelineId,
        CurvatureBindGroup,
        CurvatureParams,
        bevy::render::extract_component::DynamicUniformIndex<CurvatureParams>,
    );
}

impl ExtractComponent for CurvaturePass {
    type QueryData = (&'static CurvaturePass, Option<&'static CurvatureAov>);
    type QueryFilter = ();
    type Out = ExtractedCurvature;

    fn extract_component(
        (pass, aov): bevy::ecs::query::QueryItem<'_, '_, Self::QueryData>,
    ) -> Option<Self::Out> {
        Some(ExtractedCurvature {
            settings: pass.settings,
            aov: aov.map(|a| (a.curvature.id(), a.normal.id())),
        })
    }
}

/// State of the shared κ texture.
#[derive(Resource, Default, Debug)]
pub struct CurvatureTexture {
    /// Its size (zero while it does not exist).
    pub size: UVec2,
    /// Counts the times it was (re)created.
    generation: u64,
}

impl CurvatureTexture {
    /// How many times the texture was (re)created: a binding made before the last change is
    /// stale. It changes in [`super::CurvatureSystems::UpdatePasses`]; a binder that runs
    /// before that set sees it one frame later, when the new texture is on the GPU.
    pub fn generation(&self) -> u64 {
        self.generation
    }
}

/// Whether this app's device runs the curvature pass (a resource, set when the renderer
/// starts).
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CurvatureSupport {
    /// The pass runs as a compute shader (compute and at least 3 storage textures per stage).
    #[default]
    Pass,
    /// No compute shaders or storage textures (WebGL2-class limits), but `R32Float` is
    /// renderable: the same fit runs as a fragment shader over each camera's viewport, drawn
    /// into the κ texture. The same κ (`tests/gpu_webgl2.rs`); no [`CurvatureAov`] output
    /// (it needs storage textures; warned once).
    Fragment,
    /// As [`Fragment`](Self::Fragment), where `R32Float` is not renderable but `R16Float` is
    /// (wgpu's GL back end on Mesa): κ is drawn as a half float, whose 11-bit significand
    /// keeps it within one step of a half, 2⁻¹⁰ |κ| (9.8 × 10⁻⁴ relative), of the `f32` pass
    /// (a driver may truncate rather than round).
    FragmentHalf,
    /// Neither: no pass runs, and every material reads κ = 0 (flat) from a 1×1 zero texture —
    /// shape features show their flat look (λ = ½: colours halfway between concave and
    /// convex, no warp). Warned once, when the first mesh that reads κ appears.
    Flat,
}

impl CurvatureSupport {
    /// Whether the pass runs as a fragment shader ([`Fragment`](Self::Fragment) or
    /// [`FragmentHalf`](Self::FragmentHalf)).
    pub fn is_fragment(self) -> bool {
        matches!(self, Self::Fragment | Self::FragmentHalf)
    }

    /// The κ texture's format: `R16Float` for [`FragmentHalf`](Self::FragmentHalf), else
    /// `R32Float`.
    pub fn kappa_format(self) -> TextureFormat {
        match self {
            Self::FragmentHalf => TextureFormat::R16Float,
            _ => TextureFormat::R32Float,
        }
    }
}

/// The κ texture of [`CurvatureSupport::Flat`]: 1×1, zero.
pub(crate) fn flat_texture() -> Image {
    let mut image = Image::new(
        Extent3d {
            width: 1,
            height: 1,
            depth_or_array_layers: 1,
        },
        TextureDimension::D2,
        0f32.to_le_bytes().to_vec(),
        TextureFormat::R32Float,
        RenderAssetUsages::RENDER_WORLD,
    );
    image.texture_descriptor.usage = TextureUsages::TEXTURE_BINDING | TextureUsages::COPY_DST;
    image
}

/// Inserts or removes [`CurvaturePass`] (and the normal and depth prepasses it needs) on
/// every 3D camera, from what the camera sees (or whether it asks for a [`CurvatureAov`]);
/// sizes the shared κ texture. A [`CurvaturePlugin`](super::CurvaturePlugin) system in
/// [`CurvatureSystems::UpdatePasses`](super::CurvatureSystems), public for custom schedules.
#[allow(clippy::type_complexity)]
pub fn update_curvature_passes(
    mut commands: Commands,
    cameras: Query<(
        Entity,
        &Camera,
        &VisibleEntities,
        Option<Ref<CurvatureSettings>>,
        Option<&CurvaturePass>,
        Option<&ManagedPrepass>,
        Has<NormalPrepass>,
        Has<DepthPrepass>,
        Has<CurvatureAov>,
        &Camera3d,
    )>,
    readers: Query<(), With<ReadsCurvature>>,
    mut images: ResMut<Assets<Image>>,
    mut texture: ResMut<CurvatureTexture>,
    support: Option<Res<CurvatureSupport>>,
    mut warned: Local<bool>,
) {
    let support = support.map_or(CurvatureSupport::Pass, |s| *s);
    if support == CurvatureSupport::Flat {
        if !*warned && !readers.is_empty() {
            *warned = true;
            warn!(
                "this device has no compute shaders or storage textures and cannot render to R32Float or R16Float, so the curvature pass cannot run: shape features see a flat surface (κ = 0)"
            );
        }
        return;
    }
    let mut needed_size = UVec2::ZERO;
    for (camera, cam, visible, settings, pass, managed, has_normal, has_depth, aov, camera_3d) in
        &cameras
    {
        let sees_shape = !readers.is_empty()
            && visible
                .get(TypeId::of::<Mesh3d>())
                .iter()
                .any(|e| readers.contains(*e));
        let needed = cam.is_active && (sees_shape || aov);
        if !needed {
            if pass.is_some() {
                stop_pass(&mut commands.entity(camera), managed);
            }
            continue;
        }
        if let Some(size) = cam.physical_target_size() {
            needed_size = needed_size.max(size);
        }
        if aov && support.is_fragment() && !*warned {
            *warned = true;
            warn!(
                "camera {camera}: CurvatureAov is not written on this device (no storage textures: the curvature pass runs as a fragment shader and writes κ only)"
            );
        }
        let effective = effective_settings(camera, settings, pass);
        if pass.is_none_or(|p| p.settings != effective) {
            commands.entity(camera).insert(CurvaturePass {
                settings: effective,
            });
        }
        if managed.is_none() && (!has_normal || !has_depth) {
            add_prepasses(&mut commands.entity(camera), has_normal, has_depth);
        }
        // The fragment pass reads the camera's own depth texture (see `bind_group.rs`), as
        // Bevy's occlusion culling does: it must be bindable.
        let usages = TextureUsages::from(camera_3d.depth_texture_usages);
        if support.is_fragment() && !usages.contains(TextureUsages::TEXTURE_BINDING) {
            commands.entity(camera).insert(Camera3d {
                depth_texture_usages: (usages | TextureUsages::TEXTURE_BINDING).into(),
                ..camera_3d.clone()
            });
        }
    }
    resize_texture(needed_size, &mut images, &mut texture, support);
}

/// The settings a camera's pass runs with: its `CurvatureSettings` (or the default) when
/// valid; else the pass's last valid ones, with an error when they were just changed.
fn effective_settings(
    camera: Entity,
    settings: Option<Ref<CurvatureSettings>>,
    pass: Option<&CurvaturePass>,
) -> CurvatureSettings {
    let wanted = settings.as_deref().copied().unwrap_or_default();
    match wanted.validate() {
        Ok(()) => wanted,
        Err(err) => {
            if settings.as_ref().is_some_and(|s| s.is_changed()) {
                error!(
                    "CurvatureSettings of camera {camera}: {err}; keeping the last valid settings"
                );
            }
            pass.map_or_else(CurvatureSettings::default, |p| p.settings)
        }
    }
}

/// Adds the prepasses the curvature pass reads that the camera lacks, remembering which
/// (`ManagedPrepass`) so that they are removed with the pass.
fn add_prepasses(e: &mut EntityCommands, has_normal: bool, has_depth: bool) {
    e.insert(ManagedPrepass {
        normal: !has_normal,
        depth: !has_depth,
    });
    if !has_normal {
        e.insert(NormalPrepass);
    }
    if !has_depth {
        e.insert(DepthPrepass);
    }
}

/// Removes a camera's curvature pass and the prepasses it added.
fn stop_pass(e: &mut EntityCommands, managed: Option<&ManagedPrepass>) {
    e.remove::<CurvaturePass>();
    if let Some(m) = managed {
        if m.normal {
            e.remove::<NormalPrepass>();
        }
        if m.depth {
            e.remove::<DepthPrepass>();
        }
        e.remove::<ManagedPrepass>();
    }
}

/// Creates, grows or removes the shared κ texture for the largest target that needs it.
fn resize_texture(
    needed: UVec2,
    images: &mut Assets<Image>,
    texture: &mut CurvatureTexture,
    support: CurvatureSupport,
) {
    if needed == UVec2::ZERO {
        if texture.size != UVec2::ZERO {
            images.remove(&CURVATURE_TEXTURE);
            texture.size = UVec2::ZERO;
        }
        return;
    }
    if needed.x <= texture.size.x && needed.y <= texture.size.y {
        return;
    }
    let size = needed
        .max(texture.size)
        .map(|x| x.div_ceil(SIZE_STEP) * SIZE_STEP);
    let mut image = Image::new_uninit(
        Extent3d {
            width: size.x,
            height: size.y,
            depth_or_array_layers: 1,
        },
        TextureDimension::D2,
        support.kappa_format(),
        RenderAssetUsages::RENDER_WORLD,
    );
    // Written by the compute pass (storage) or drawn into by the fragment pass; copied out by
    // tests and tools (`Headless::read_f32`).
    image.texture_descriptor.usage = TextureUsages::TEXTURE_BINDING
        | TextureUsages::COPY_SRC
        | if support.is_fragment() {
            TextureUsages::RENDER_ATTACHMENT
        } else {
            TextureUsages::STORAGE_BINDING
        };
    images
        .insert(&CURVATURE_TEXTURE, image)
        .expect("a uuid handle can always be inserted");
    texture.size = size;
    texture.generation += 1;
}
