//! The curvature pass (Section 3.3): a view-centred mean curvature κ per pixel, measured from
//! the normal prepass of each camera that needs it, and read by the materials whose layers
//! have shape features.
//!
//! # What κ is
//! Following Vergne et al. 2009 (Light Warping), κ is half the divergence of the view-space
//! unit normal n̄ over the image, measured in pixels and scaled to the viewport:
//!
//! ```text
//! κ = scale · H · ½ (∂n̄x/∂x + ∂n̄y/∂y)
//! ```
//!
//! with x, y in pixels (y up), H the viewport height in pixels and `scale` from
//! [`CurvatureSettings`]. Units: 1 / viewport height. Sign: convex positive (the normal turns
//! away from the centre, as on a sphere seen from outside), concave negative, a plane 0.
//!
//! Under an orthographic projection n̄ is exactly the 2D map of the surface's normal, so
//! * a sphere of on-screen radius r (as a fraction of the viewport height) has κ = scale / r
//!   everywhere on its disc (both principal curvatures 1/r);
//! * a concave spherical bowl of radius r has κ = −scale / r;
//! * a cylinder of on-screen radius r, seen side-on, has κ = scale / (2r): one principal
//!   curvature 1/r, the other 0, and κ is their mean.
//!
//! Under a perspective projection the same holds at a point with r the radius of curvature in
//! pixels at that point's depth over H: at the centre of a sphere of radius R whose centre is
//! at distance D, κ = scale · 2 tan(fov/2) (D − R)/R.
//!
//! κ is "view-centred": a shape's κ grows as it shrinks on screen, so small objects read as
//! strongly curved and detail below the kernel's size is not seen (the automatic level of
//! detail of the paper). It does not depend on the output resolution.
//!
//! # When it runs
//! Only for a 3D camera that sees (after culling and render layers) an entity marked
//! [`ReadsCurvature`] — the material plugin marks the meshes whose BADF material has shape
//! features or the curvature debug view — or that asks for the pass's output with a
//! [`CurvatureAov`]. This module knows nothing of materials. For such a camera the plugin adds
//! [`NormalPrepass`](bevy::core_pipeline::prepass::NormalPrepass) and
//! [`DepthPrepass`](bevy::core_pipeline::prepass::DepthPrepass) if it lacks them (and removes
//! them again when no longer needed) and marks it with [`CurvaturePass`]; other cameras run
//! neither prepass nor pass, and materials without shape features compile no curvature code.
//!
//! On a device without compute shaders (WebGL2-class limits) the same fit runs as a fragment
//! shader ([`CurvatureSupport::Fragment`]), into an `R16Float` κ texture where `R32Float`
//! cannot be rendered to ([`CurvatureSupport::FragmentHalf`], wgpu's GL back end); where
//! neither can, no pass runs and κ = 0 everywhere ([`CurvatureSupport::Flat`]).
//!
//! All cameras share one κ texture ([`CURVATURE_TEXTURE`]): each camera's pass rewrites its
//! viewport just before that camera's main pass. With MSAA the prepass is multisampled and the
//! pass reads sample 0 of each pixel (the material reads κ per pixel, not per sample).

mod bind_group;
mod colormap;
mod fragment;
mod need;
mod pass;
mod settings;

use bevy::asset::embedded_asset;
use bevy::camera::visibility::VisibilitySystems;
use bevy::core_pipeline::schedule::{Core3d, Core3dSystems};
use bevy::prelude::*;
use bevy::render::extract_component::{ExtractComponentPlugin, UniformComponentPlugin};
use bevy::render::render_resource::{
    SpecializedComputePipelines, SpecializedRenderPipelines, TextureFormat, TextureUsages,
};
use bevy::render::renderer::{RenderAdapter, RenderDevice};
use bevy::render::{GpuResourceAppExt, Render, RenderApp, RenderSystems};
use bevy::shader::load_shader_library;

pub use colormap::{CONCAVE, CONVEX, debug_color};
pub use need::{
    CURVATURE_TEXTURE, CurvaturePass, CurvatureSupport, CurvatureTexture, ReadsCurvature,
    update_curvature_passes,
};
pub(crate) use pass::CurvatureParams;
pub use settings::{CurvatureAov, CurvatureSettings, MAX_CURVATURE, MAX_RADIUS, aov_image};

/// The curvature plugin's main-world systems (in `PostUpdate`).
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CurvatureSystems {
    /// Which cameras run the pass (after visibility), and the κ texture's size. Whatever marks
    /// entities with [`ReadsCurvature`] runs before it.
    UpdatePasses,
}

/// Adds the curvature pass; part of [`BadfPlugin`](crate::BadfPlugin).
pub struct CurvaturePlugin;

impl Plugin for CurvaturePlugin {
    fn build(&self, app: &mut App) {
        embedded_asset!(app, "shaders/curvature.wgsl");
        load_shader_library!(app, "shaders/colormap.wgsl");
        app.register_type::<CurvatureSettings>()
            .init_resource::<CurvatureTexture>()
            .init_resource::<CurvatureSupport>()
            .add_plugins((
                ExtractComponentPlugin::<CurvaturePass>::default(),
                UniformComponentPlugin::<CurvatureParams>::default(),
            ))
            .configure_sets(
                PostUpdate,
                CurvatureSystems::UpdatePasses.after(VisibilitySystems::CheckVisibility),
            )
            .add_systems(
                PostUpdate,
                update_curvature_passes.in_set(CurvatureSystems::UpdatePasses),
            );
    }

    fn finish(&self, app: &mut App) {
        let Some(render_app) = app.get_sub_app_mut(RenderApp) else {
            return;
        };
        let support = match render_app.world().get_resource::<RenderDevice>() {
            None => CurvatureSupport::Pass,
            Some(device) => {
                let limits = device.limits();
                let adapter = render_app.world().get_resource::<RenderAdapter>();
                let renderable = |format| {
                    adapter.is_some_and(|a| {
                        a.get_texture_format_features(format)
                            .allowed_usages
                            .contains(TextureUsages::RENDER_ATTACHMENT)
                    })
                };
                if limits.max_compute_workgroups_per_dimension > 0
                    && limits.max_storage_textures_per_shader_stage >= 3
                {
                    CurvatureSupport::Pass
                } else if renderable(TextureFormat::R32Float) {
                    CurvatureSupport::Fragment
                } else if renderable(TextureFormat::R16Float) {
                    CurvatureSupport::FragmentHalf
                } else {
                    CurvatureSupport::Flat
                }
            }
        };
        render_app.insert_resource(support);
        app.insert_resource(support);
        if support == CurvatureSupport::Flat {
            app.world_mut()
                .resource_mut::<Assets<Image>>()
                .insert(&CURVATURE_TEXTURE, need::flat_texture())
                .expect("a uuid handle can always be inserted");
            return;
        }
        let render_app = app.sub_app_mut(RenderApp);
        render_app
            .init_gpu_resource::<pass::CurvaturePipeline>()
            .init_gpu_resource::<SpecializedComputePipelines<pass::CurvaturePipeline>>()
            .init_gpu_resource::<SpecializedRenderPipelines<pass::CurvaturePipeline>>()
            .add_systems(
                Render,
                (
                    pass::prepare_curvature_pipelines.in_set(RenderSystems::Prepare),
                    pass::prepare_curvature_params
                        .in_set(RenderSystems::Prepare)
                        .before(RenderSystems::PrepareResources),
                    bind_group::prepare_curvature_bind_groups
                        .in_set(RenderSystems::PrepareBindGroups),
                ),
            )
            .add_systems(
                Core3d,
                pass::curvature_pass
                    .after(Core3dSystems::Prepass)
                    .before(Core3dSystems::MainPass),
            );
    }
}
