//! Section 4, step 6: the sky, wherever nothing else was drawn in the main view.

use ash::vk;

use super::shared::{self, SharedResources};
use crate::error::Result;
use crate::gpu::pipeline::{self, GraphicsPipelineDesc, VertexLayout};
use crate::gpu::Gpu;

pub struct SkyPass {
    pipeline: vk::Pipeline,
}

impl SkyPass {
    pub fn new(
        gpu: &Gpu,
        shared: &SharedResources,
        render_pass: vk::RenderPass,
    ) -> Result<SkyPass> {
        let pipeline = pipeline::graphics_pipeline(
            gpu,
            &GraphicsPipelineDesc {
                name: "sky pipeline",
                vertex_shader: "sky.vert",
                fragment_shader: "sky_main.frag",
                vertex_layout: VertexLayout::None,
                layout: shared.sky_layout,
                render_pass,
                cull_mode: vk::CullModeFlags::NONE,
                front_face: vk::FrontFace::COUNTER_CLOCKWISE,
                depth_write: false,
                // Drawn at the far plane (depth 0 with reverse Z): only where the depth is still clear.
                depth_compare: vk::CompareOp::GREATER_OR_EQUAL,
            },
        )?;
        Ok(SkyPass { pipeline })
    }

    pub fn record(&self, gpu: &Gpu, cmd: vk::CommandBuffer, shared: &SharedResources) {
        shared::bind(gpu, cmd, self.pipeline);
        shared.bind_frame(gpu, cmd, shared.sky_layout);
        shared::draw_fullscreen(gpu, cmd);
    }

    pub fn destroy(self, gpu: &Gpu) {
        // SAFETY: the GPU is idle.
        unsafe { gpu.device.destroy_pipeline(self.pipeline, None) };
    }
}
