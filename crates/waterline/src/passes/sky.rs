//! Section 4, step 6: the sky, wherever nothing else was drawn in the main view.

use ash::vk;

use super::shared::{self, Pipelines, SharedResources};
use crate::error::Result;
use crate::gpu::Gpu;

pub struct SkyPass {
    pipeline: Pipelines,
}

impl SkyPass {
    pub fn new(gpu: &Gpu, shared: &SharedResources, render_pass: vk::RenderPass, with_floor: bool) -> Result<SkyPass> {
        let pipeline = Pipelines::new(
            gpu,
            &shared::sky_pipeline("sky pipeline", ("sky.vert", "sky_main.frag"), shared, render_pass)?,
            with_floor,
        )?;
        Ok(SkyPass { pipeline })
    }

    pub fn record(&self, gpu: &Gpu, cmd: vk::CommandBuffer, shared: &SharedResources, floor: bool) {
        shared::draw_sky(gpu, cmd, self.pipeline.get(floor), shared);
    }
}
