//! Section 4, step 6: the sky, wherever nothing else was drawn in the main view.

use ash::vk;

use super::shared::{self, Pipelines, SharedResources};
use crate::error::Result;
use crate::gpu::pipeline::{GraphicsPipelineDesc, VertexLayout};
use crate::gpu::Gpu;

pub struct SkyPass {
    pipeline: Pipelines,
}

impl SkyPass {
    pub fn new(gpu: &Gpu, shared: &SharedResources, render_pass: vk::RenderPass, with_floor: bool) -> Result<SkyPass> {
        let pipeline = Pipelines::new(
            gpu,
            &GraphicsPipelineDesc {
                name: "sky pipeline",
                vertex_shader: super::shared::shader("sky.vert")?,
                fragment_shader: super::shared::shader("sky_main.frag")?,
                vertex_layout: VertexLayout::None,
                layout: *shared.sky_layout,
                render_pass,
                cull_mode: vk::CullModeFlags::NONE,
                front_face: vk::FrontFace::COUNTER_CLOCKWISE,
                depth_write: false,
                // Drawn at the far plane (depth 0 with reverse Z): only where the depth is still clear.
                depth_compare: vk::CompareOp::GREATER_OR_EQUAL,
                fragment_constants: &[],
                additive: false,
            },
            with_floor,
        )?;
        Ok(SkyPass { pipeline })
    }

    pub fn record(&self, gpu: &Gpu, cmd: vk::CommandBuffer, shared: &SharedResources, floor: bool) {
        shared::bind(gpu, cmd, self.pipeline.get(floor));
        shared.bind_frame(gpu, cmd, *shared.sky_layout);
        shared::draw_fullscreen(gpu, cmd);
    }
}
