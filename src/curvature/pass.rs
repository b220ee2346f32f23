//! The render-world half of the curvature pass: a compute pipeline per (MSAA, AOV, radius) —
//! or, on a device without compute shaders, a fragment-shader pipeline per (MSAA, radius)
//! drawing a fullscreen triangle into the κ texture ([`CurvatureSupport::Fragment`]) — the
//! per-camera constants in one dynamic uniform buffer for all cameras (Bevy's
//! `UniformComponentPlugin`), a bind group per camera made again only when a resource it binds
//! changes, and the `Core3d` system that runs the pass between the prepass and the main pass.

use bevy::asset::{Handle, load_embedded_asset};
use bevy::math::UVec2;
use bevy::prelude::*;
use bevy::render::diagnostic::RecordDiagnostics;
use bevy::render::extract_component::DynamicUniformIndex;
use bevy::render::render_asset::RenderAssets;
use bevy::render::render_resource::binding_types::{
    texture_2d, texture_2d_multisampled, texture_depth_2d, texture_depth_2d_multisampled,
    texture_storage_2d, uniform_buffer,
};
use bevy::render::render_resource::*;
use bevy::render::renderer::{RenderContext, ViewQuery};
use bevy::render::texture::GpuImage;
use bevy::render::view::{ExtractedView, Msaa, ViewUniform, ViewUniformOffset};
use bevy::shader::{Shader, ShaderDefVal};

use bevy::core_pipeline::FullscreenShader;

pub(super) use super::bind_group::CurvatureBindGroup;
use super::fragment;
use super::need::{CURVATURE_TEXTURE, CurvatureSupport, ExtractedCurvature};
use super::settings::MAX_CURVATURE;

/// The pass's per-camera constants (`CurvatureParams` in `curvature.wgsl`), on the camera's
/// render entity.
#[derive(Component, Clone, Copy, Debug, ShaderType)]
pub struct CurvatureParams {
    /// Top-left pixel of the viewport in the target.
    pub(super) origin: UVec2,
    /// Viewport size, pixels.
    pub(super) size: UVec2,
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
    /// indexed by `msaa as usize`, Bevy's fullscreen vertex shader and the κ target's format.
    pub(super) fragment: Option<(
        [BindGroupLayoutDescriptor; 2],
        FullscreenShader,
        TextureFormat,
    )>,
}

impl FromWorld for CurvaturePipeline {
    fn from_world(world: &mut World) -> Self {
        let layouts = core::array::from_fn(|i| layout(i >= 2, i % 2 == 1));
        let support = world.get_resource::<CurvatureSupport>().copied();
        let fragment = support.filter(|s| s.is_fragment()).map(|s| {
            (
                [fragment::layout(false), fragment::layout(true)],
                world.resource::<FullscreenShader>().clone(),
                s.kappa_format(),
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
            Some((layouts, ..)) => &layouts[key.msaa as usize],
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
    pub(super) msaa: bool,
    pub(super) aov: bool,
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
pub(super) enum PipelineKind {
    Compute(CachedComputePipelineId),
    Fragment(CachedRenderPipelineId),
}

/// The pipeline of a camera's curvature pass.
#[derive(Component)]
pub struct CurvaturePipelineId(pub(super) PipelineKind, pub(super) CurvaturePipelineKey);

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
