//! The render-world half of the curvature pass: a compute pipeline per (MSAA, AOV, radius) —
//! or, on a device without compute shaders, a fragment-shader pipeline per (MSAA, radius)
//! drawing a fullscreen triangle into the κ texture ([`CurvatureSupport::Fragment`]) — the
//! per-camera constants in one dynamic uniform buffer for all cameras (Bevy's
//! `UniformComponentPlugin`), a bind group per camera made again only when a resource it binds
//! changes, and the `Core3d` system that runs the pass between the prepass and the main pass.

use bevy::asset::{Handle, load_embedded_asset};
use bevy::core_pipeline::prepass::ViewPrepassTextures;
use bevy::math::UVec2;
use bevy::prelude::*;
use bevy::render::diagnostic::RecordDiagnostics;
use bevy::render::extract_component::{ComponentUniforms, DynamicUniformIndex};
use bevy::render::render_asset::RenderAssets;
use bevy::render::render_resource::binding_types::{
    texture_2d, texture_2d_multisampled, texture_depth_2d, texture_depth_2d_multisampled,
    texture_storage_2d, uniform_buffer,
};
use bevy::render::render_resource::*;
use bevy::render::renderer::{RenderContext, RenderDevice, ViewQuery};
use bevy::render::texture::GpuImage;
use bevy::render::view::{ExtractedView, Msaa, ViewUniform, ViewUniformOffset, ViewUniforms};
use bevy::shader::{Shader, ShaderDefVal};

use bevy::core_pipeline::FullscreenShader;

use super::fragment;
use super::need::{CURVATURE_TEXTURE, CurvatureSupport, ExtractedCurvature};
use super::settings::MAX_CURVATURE;

/// The pass's per-camera constants (`CurvatureParams` in `curvature.wgsl`), on the camera's
/// render entity.
#[derive(Component, Clone, Copy, Debug, ShaderType)]
pub struct CurvatureParams {
    /// Top-left pixel of the viewport in the target.
    origin: UVec2,
    /// Viewport size, pixels.
    size: UVec2,
    /// κ per unit of ½ div n̄ measured per pixel: settings.scale × viewport height.
    scale: f32,
    /// Relative depth jump per pixel that separates two surfaces.
    depth_threshold: f32,
    /// [`MAX_CURVATURE`].
    max_curvature: f32,
}

/// Pipeline layouts and the shader of the curvature pass.
#[derive(Resource)]
pub(crate) struct CurvaturePipeline {
    /// Indexed by `msaa as usize * 2 + aov as usize`.
    layouts: [BindGroupLayoutDescriptor; 4],
    pub(super) shader: Handle<Shader>,
    /// The fragment-shader pass (no compute): its layouts without the storage textures,
    /// indexed by `msaa as usize`, and Bevy's fullscreen vertex shader.
    pub(super) fragment: Option<([BindGroupLayoutDescriptor; 2], FullscreenShader)>,
}

impl FromWorld for CurvaturePipeline {
    fn from_world(world: &mut World) -> Self {
        let layouts = core::array::from_fn(|i| layout(i >= 2, i % 2 == 1));
        let fragment = (world.get_resource::<CurvatureSupport>()
            == Some(&CurvatureSupport::Fragment))
        .then(|| {
            (
                [fragment::layout(false), fragment::layout(true)],
                world.resource::<FullscreenShader>().clone(),
            )
        });
        Self {
            layouts,
            shader: load_embedded_asset!(world, "shaders/curvature.wgsl"),
            fragment,
        }
    }
}

impl CurvaturePipeline {
    /// The bind group layout of a pipeline of `key`.
    pub(super) fn layout_of(&self, key: CurvaturePipelineKey) -> &BindGroupLayoutDescriptor {
        match &self.fragment {
            Some((layouts, _)) => &layouts[key.msaa as usize],
            None => &self.layouts[key.msaa as usize * 2 + key.aov as usize],
        }
    }
}

/// The prepass's normal and depth textures (multisampled with MSAA), bindings 0 and 1 of both
/// passes' layouts.
pub(super) fn prepass_bindings(
    msaa: bool,
) -> (BindGroupLayoutEntryBuilder, BindGroupLayoutEntryBuilder) {
    let float = TextureSampleType::Float { filterable: false };
    if msaa {
        (
            texture_2d_multisampled(float),
            texture_depth_2d_multisampled(),
        )
    } else {
        (texture_2d(float), texture_depth_2d())
    }
}

fn layout(msaa: bool, aov: bool) -> BindGroupLayoutDescriptor {
    let (normal, depth) = prepass_bindings(msaa);
    let kappa = texture_storage_2d(TextureFormat::R32Float, StorageTextureAccess::WriteOnly);
    let common = (
        normal,
        depth,
        kappa,
        uniform_buffer::<CurvatureParams>(true),
        uniform_buffer::<ViewUniform>(true),
    );
    let entries = if aov {
        BindGroupLayoutEntries::sequential(
            ShaderStages::COMPUTE,
            (
                common.0,
                common.1,
                common.2,
                common.3,
                common.4,
                kappa,
                texture_storage_2d(TextureFormat::Rgba32Float, StorageTextureAccess::WriteOnly),
            ),
        )
        .to_vec()
    } else {
        BindGroupLayoutEntries::sequential(ShaderStages::COMPUTE, common).to_vec()
    };
    BindGroupLayoutDescriptor::new(
        if aov {
            "badf_curvature_aov_layout"
        } else {
            "badf_curvature_layout"
        },
        &entries,
    )
}

/// What a curvature pipeline is specialized on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct CurvaturePipelineKey {
    msaa: bool,
    aov: bool,
    radius: u32,
}

impl CurvaturePipelineKey {
    /// The shader defs both passes share: `RADIUS`, `MULTISAMPLED`.
    pub(super) fn shader_defs(&self) -> Vec<ShaderDefVal> {
        let mut defs = vec![ShaderDefVal::Int("RADIUS".into(), self.radius as i32)];
        if self.msaa {
            defs.push("MULTISAMPLED".into());
        }
        defs
    }
}

impl SpecializedComputePipeline for CurvaturePipeline {
    type Key = CurvaturePipelineKey;

    fn specialize(&self, key: Self::Key) -> ComputePipelineDescriptor {
        let mut shader_defs = key.shader_defs();
        if key.aov {
            shader_defs.push("AOV".into());
        }
        ComputePipelineDescriptor {
            label: Some("badf_curvature_pipeline".into()),
            layout: vec![self.layout_of(key).clone()],
            shader: self.shader.clone(),
            shader_defs,
            entry_point: Some("curvature".into()),
            ..default()
        }
    }
}

/// A camera's curvature pipeline: a compute one, or a fragment one without compute.
#[derive(Clone, Copy, Debug)]
enum PipelineKind {
    Compute(CachedComputePipelineId),
    Fragment(CachedRenderPipelineId),
}

/// The pipeline of a camera's curvature pass.
#[derive(Component)]
pub struct CurvaturePipelineId(PipelineKind, CurvaturePipelineKey);

/// The bind group of a camera's curvature pass, what it was made from, and the viewport it
/// covers.
#[derive(Component)]
pub struct CurvatureBindGroup {
    pub(super) bind_group: BindGroup,
    sources: Sources,
    pub(super) origin: UVec2,
    pub(super) size: UVec2,
    /// The κ texture, the fragment pass's colour target.
    pub(super) target: TextureView,
}

/// The resources a bind group binds: when one of them changes, the bind group is made anew.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Sources {
    key: CurvaturePipelineKey,
    normal: TextureViewId,
    depth: TextureViewId,
    kappa: TextureViewId,
    aov: Option<(TextureViewId, TextureViewId)>,
    params: BufferId,
    view: BufferId,
}

/// Specializes each camera's pipeline (MSAA, AOV, radius).
pub(crate) fn prepare_curvature_pipelines(
    mut commands: Commands,
    cache: Res<PipelineCache>,
    mut pipelines: ResMut<SpecializedComputePipelines<CurvaturePipeline>>,
    mut fragment_pipelines: ResMut<SpecializedRenderPipelines<CurvaturePipeline>>,
    pipeline: Res<CurvaturePipeline>,
    views: Query<(Entity, &ExtractedCurvature, &Msaa)>,
) {
    for (entity, curvature, msaa) in &views {
        // The fragment pass writes κ only (no AOV: that needs storage textures).
        let key = CurvaturePipelineKey {
            msaa: msaa.samples() > 1,
            aov: curvature.aov.is_some() && pipeline.fragment.is_none(),
            radius: curvature.settings.radius,
        };
        let id = if pipeline.fragment.is_some() {
            PipelineKind::Fragment(fragment_pipelines.specialize(&cache, &pipeline, key))
        } else {
            PipelineKind::Compute(pipelines.specialize(&cache, &pipeline, key))
        };
        commands.entity(entity).insert(CurvaturePipelineId(id, key));
    }
}

/// Writes each camera's [`CurvatureParams`] (its viewport within the κ texture), before
/// `UniformComponentPlugin` uploads them.
pub(crate) fn prepare_curvature_params(
    mut commands: Commands,
    images: Res<RenderAssets<GpuImage>>,
    views: Query<(Entity, &ExtractedView, &ExtractedCurvature)>,
) {
    let Some(kappa) = images.get(&CURVATURE_TEXTURE) else {
        return;
    };
    for (entity, view, curvature) in &views {
        let vp = view.viewport;
        commands.entity(entity).insert(CurvatureParams {
            origin: vp.xy(),
            size: vp.zw().min(kappa.size_2d().saturating_sub(vp.xy())),
            scale: curvature.settings.scale * vp.w as f32,
            depth_threshold: curvature.settings.depth_threshold,
            max_curvature: MAX_CURVATURE,
        });
    }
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
    for (entity, curvature, id, prepass, camera_params, existing) in &views {
        let aov = curvature
            .aov
            .filter(|_| id.1.aov)
            .map(|(k, n)| images.get(k).zip(images.get(n)));
        let (Some(normal), Some(depth), None | Some(Some(_))) =
            (prepass.normal_view(), prepass.depth_view(), aov)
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
            device.create_bind_group(
                "badf_curvature_fragment_bind_group",
                &layout,
                &BindGroupEntries::with_indices((
                    (0, normal),
                    (1, depth),
                    (3, shared.params.0.clone()),
                    (4, shared.view.0.clone()),
                )),
            )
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

/// The pass, between the prepass and the main pass: one compute thread per viewport pixel, or
/// one fragment per viewport pixel of a fullscreen triangle drawn into the κ texture.
pub(crate) fn curvature_pass(
    view: ViewQuery<(
        &CurvaturePipelineId,
        &CurvatureBindGroup,
        &DynamicUniformIndex<CurvatureParams>,
        &ViewUniformOffset,
    )>,
    cache: Res<PipelineCache>,
    mut ctx: RenderContext,
) {
    let (id, bind_group, params, offset) = view.into_inner();
    // Dynamic offsets in binding order: the constants (3), then the view (4).
    let offsets = [params.index(), offset.offset];
    let ready = match id.0 {
        PipelineKind::Compute(p) => cache.get_compute_pipeline(p).is_some(),
        PipelineKind::Fragment(p) => {
            cache.get_render_pipeline(p).is_some() && bind_group.size.min_element() > 0
        }
    };
    if !ready {
        return;
    }
    // GPU and CPU time as `render/badf_curvature/elapsed_{gpu,cpu}` with Bevy's
    // RenderDiagnosticsPlugin (nothing without it).
    let diagnostics = ctx.diagnostic_recorder();
    let diagnostics = diagnostics.as_deref();
    let time_span = diagnostics.time_span(ctx.command_encoder(), "badf_curvature");
    match id.0 {
        PipelineKind::Compute(p) => {
            let mut pass = ctx
                .command_encoder()
                .begin_compute_pass(&ComputePassDescriptor {
                    label: Some("badf_curvature"),
                    timestamp_writes: None,
                });
            pass.set_pipeline(cache.get_compute_pipeline(p).expect("checked above"));
            pass.set_bind_group(0, &bind_group.bind_group, &offsets);
            pass.dispatch_workgroups(
                bind_group.size.x.div_ceil(8),
                bind_group.size.y.div_ceil(8),
                1,
            );
        }
        PipelineKind::Fragment(p) => fragment::draw(
            ctx.command_encoder(),
            cache.get_render_pipeline(p).expect("checked above"),
            bind_group,
            &offsets,
        ),
    }
    time_span.end(ctx.command_encoder());
}
