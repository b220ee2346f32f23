//! The curvature pass as a fragment shader, for devices without compute shaders
//! ([`CurvatureSupport::Fragment`](super::CurvatureSupport)): the same fit (`curvature.wgsl`
//! with `FRAGMENT`) over a fullscreen triangle drawn into the κ texture, one camera viewport at
//! a time. Its bind groups and per-camera constants are the compute pass's (`pass.rs`).

use bevy::render::render_resource::binding_types::{self, uniform_buffer};
use bevy::render::render_resource::*;
use bevy::render::view::ViewUniform;

use super::pass::{
    CurvatureBindGroup, CurvatureParams, CurvaturePipeline, CurvaturePipelineKey, prepass_bindings,
};

/// The fragment pass's layout: the prepass textures and the two uniforms at the compute
/// layout's binding numbers (no κ storage texture: κ is the colour target). The depth prepass
/// is bound as an unfilterable float texture (which WebGPU allows for depth formats): naga's
/// GLSL back end cannot `textureLoad` a depth texture.
pub(super) fn layout(msaa: bool) -> BindGroupLayoutDescriptor {
    let (normal, _) = prepass_bindings(msaa);
    let float = TextureSampleType::Float { filterable: false };
    let depth = if msaa {
        binding_types::texture_2d_multisampled(float)
    } else {
        binding_types::texture_2d(float)
    };
    let entries = BindGroupLayoutEntries::with_indices(
        ShaderStages::FRAGMENT,
        (
            (0, normal),
            (1, depth),
            (3, uniform_buffer::<CurvatureParams>(true)),
            (4, uniform_buffer::<ViewUniform>(true)),
        ),
    );
    BindGroupLayoutDescriptor::new("badf_curvature_fragment_layout", &entries)
}

impl SpecializedRenderPipeline for CurvaturePipeline {
    type Key = CurvaturePipelineKey;

    fn specialize(&self, key: Self::Key) -> RenderPipelineDescriptor {
        let mut shader_defs = key.shader_defs();
        shader_defs.push("FRAGMENT".into());
        let (vertex, format) = self
            .fragment
            .as_ref()
            .map(|(_, fullscreen, format)| (fullscreen.to_vertex_state(), *format))
            .expect("a fragment pipeline only where the pass is a fragment pass");
        RenderPipelineDescriptor {
            label: Some("badf_curvature_fragment_pipeline".into()),
            layout: vec![self.layout_of(key).clone()],
            vertex,
            fragment: Some(FragmentState {
                shader: self.shader.clone(),
                shader_defs,
                entry_point: Some("curvature_fragment".into()),
                targets: vec![Some(ColorTargetState {
                    format,
                    blend: None,
                    write_mask: ColorWrites::ALL,
                })],
            }),
            ..Default::default()
        }
    }
}

/// Draws the pass for one camera: its viewport of the κ texture, the rest kept.
pub(super) fn draw(
    encoder: &mut CommandEncoder,
    pipeline: &RenderPipeline,
    bind_group: &CurvatureBindGroup,
    offsets: &[u32],
) {
    let mut pass = encoder.begin_render_pass(&RenderPassDescriptor {
        label: Some("badf_curvature"),
        color_attachments: &[Some(RenderPassColorAttachment {
            view: &bind_group.target,
            depth_slice: None,
            resolve_target: None,
            // Other cameras' viewports keep their κ.
            ops: Operations {
                load: LoadOp::Load,
                store: StoreOp::Store,
            },
        })],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    let (o, s) = (bind_group.origin.as_vec2(), bind_group.size.as_vec2());
    pass.set_viewport(o.x, o.y, s.x, s.y, 0.0, 1.0);
    pass.set_pipeline(pipeline);
    pass.set_bind_group(0, &bind_group.bind_group, offsets);
    pass.draw(0..3, 0..1);
}
