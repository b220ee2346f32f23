//! A camera's curvature-pass bind group: made in `RenderSystems::PrepareBindGroups` from the
//! prepass textures, the shared κ texture and the constants, and kept while the resources it
//! binds stay the same.

use bevy::core_pipeline::prepass::ViewPrepassTextures;
use bevy::math::UVec2;
use bevy::prelude::*;
use bevy::render::extract_component::ComponentUniforms;
use bevy::render::render_asset::RenderAssets;
use bevy::render::render_resource::*;
use bevy::render::renderer::RenderDevice;
use bevy::render::texture::GpuImage;
use bevy::render::view::ViewDepthTexture;
use bevy::render::view::ViewUniforms;

use super::need::{CURVATURE_TEXTURE, ExtractedCurvature};
use super::pass::{CurvatureParams, CurvaturePipeline, CurvaturePipelineId, CurvaturePipelineKey};

/// The bind group of a camera's curvature pass, what it was made from, and the viewport it
/// covers.
#[derive(Component)]
pub struct CurvatureBindGroup {
    pub(super) bind_group: BindGroup,
    pub(super) sources: Sources,
    pub(super) origin: UVec2,
    pub(super) size: UVec2,
    /// The κ texture, the fragment pass's colour target.
    pub(super) target: TextureView,
}

/// The resources a bind group binds: when one of them changes, the bind group is made anew.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Sources {
    key: CurvaturePipelineKey,
    normal: TextureViewId,
    depth: TextureViewId,
    kappa: TextureViewId,
    aov: Option<(TextureViewId, TextureViewId)>,
    params: BufferId,
    view: BufferId,
}

/// The bindings shared by every camera: the view uniforms, the cameras' constants, the κ
/// texture.
struct Shared<'a> {
    view: (BindingResource<'a>, BufferId),
    params: (BindingResource<'a>, BufferId),
    kappa: &'a GpuImage,
}

/// A uniform buffer's binding and the buffer's id, once it exists.
fn binding<'a>(
    resource: Option<BindingResource<'a>>,
    buffer: Option<&Buffer>,
) -> Option<(BindingResource<'a>, BufferId)> {
    Some((resource?, buffer?.id()))
}

/// Makes each camera's bind group, or keeps last frame's when it binds the same resources.
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
pub(crate) fn prepare_curvature_bind_groups(
    mut commands: Commands,
    device: Res<RenderDevice>,
    cache: Res<PipelineCache>,
    pipeline: Res<CurvaturePipeline>,
    view_uniforms: Res<ViewUniforms>,
    params: Res<ComponentUniforms<CurvatureParams>>,
    images: Res<RenderAssets<GpuImage>>,
    views: Query<(
        Entity,
        &ExtractedCurvature,
        &CurvaturePipelineId,
        &ViewPrepassTextures,
        Option<&ViewDepthTexture>,
        &CurvatureParams,
        Option<&CurvatureBindGroup>,
    )>,
) {
    let (Some(view), Some(params), Some(kappa)) = (
        binding(
            view_uniforms.uniforms.binding(),
            view_uniforms.uniforms.buffer(),
        ),
        binding(params.uniforms().binding(), params.uniforms().buffer()),
        images.get(&CURVATURE_TEXTURE),
    ) else {
        return;
    };
    let shared = Shared {
        view,
        params,
        kappa,
    };
    for (entity, curvature, id, prepass, view_depth, camera_params, existing) in &views {
        let aov = curvature
            .aov
            .filter(|_| id.1.aov)
            .map(|(k, n)| images.get(k).zip(images.get(n)));
        // The fragment pass (no MSAA) reads the camera's depth texture, which holds the depth
        // prepass until the main pass: Bevy's copy of it into the prepass texture
        // (`copy_texture_to_texture`) leaves zeros on wgpu's GL back end (bevy#9710).
        let depth = match view_depth {
            Some(d) if pipeline.fragment.is_some() && !id.1.msaa => Some(d.view()),
            _ => prepass.depth_view(),
        };
        let (Some(normal), Some(depth), None | Some(Some(_))) = (prepass.normal_view(), depth, aov)
        else {
            commands.entity(entity).remove::<CurvatureBindGroup>();
            continue;
        };
        let aov = aov.flatten();
        let sources = Sources {
            key: id.1,
            normal: normal.id(),
            depth: depth.id(),
            kappa: kappa.texture_view.id(),
            aov: aov.map(|(k, n)| (k.texture_view.id(), n.texture_view.id())),
            params: shared.params.1,
            view: shared.view.1,
        };
        if existing.is_some_and(|b| {
            b.sources == sources && b.size == camera_params.size && b.origin == camera_params.origin
        }) {
            continue;
        }
        let layout = cache.get_bind_group_layout(pipeline.layout_of(id.1));
        let bind_group = if pipeline.fragment.is_some() {
            fragment_bind_group(&device, &layout, &shared, normal, depth)
        } else {
            make_bind_group(&device, &layout, &shared, normal, depth, aov)
        };
        commands.entity(entity).insert(CurvatureBindGroup {
            bind_group,
            sources,
            origin: camera_params.origin,
            size: camera_params.size,
            target: shared.kappa.texture_view.clone(),
        });
    }
}

/// The fragment pass's bind group: the prepass textures and the constants (κ is its target).
fn fragment_bind_group(
    device: &RenderDevice,
    layout: &BindGroupLayout,
    shared: &Shared,
    normal: &TextureView,
    depth: &TextureView,
) -> BindGroup {
    device.create_bind_group(
        "badf_curvature_fragment_bind_group",
        layout,
        &BindGroupEntries::with_indices((
            (0, normal),
            (1, depth),
            (3, shared.params.0.clone()),
            (4, shared.view.0.clone()),
        )),
    )
}

/// The compute pass's bind group: the prepass textures, κ, the constants and the AOV targets.
fn make_bind_group(
    device: &RenderDevice,
    layout: &BindGroupLayout,
    shared: &Shared,
    normal: &TextureView,
    depth: &TextureView,
    aov: Option<(&GpuImage, &GpuImage)>,
) -> BindGroup {
    let base = (
        normal,
        depth,
        &shared.kappa.texture_view,
        shared.params.0.clone(),
        shared.view.0.clone(),
    );
    match aov {
        Some((k, n)) => device.create_bind_group(
            "badf_curvature_aov_bind_group",
            layout,
            &BindGroupEntries::sequential((
                base.0,
                base.1,
                base.2,
                base.3,
                base.4,
                &k.texture_view,
                &n.texture_view,
            )),
        ),
        None => device.create_bind_group(
            "badf_curvature_bind_group",
            layout,
            &BindGroupEntries::sequential(base),
        ),
    }
}
