//! Section 4, step 6: the rest of the scene, lit by the sun, in the main view.

use ash::vk;

use super::frame::{FrameInputs, ScenePass};
use super::geometry::SceneGeometry;
use super::shared::{self, Pipelines, SharedResources};
use crate::error::Result;
use crate::gpu::Gpu;

pub struct ObjectsPass {
    pipeline: Pipelines,
}

impl ObjectsPass {
    pub fn new(
        gpu: &Gpu,
        shared: &SharedResources,
        render_pass: vk::RenderPass,
        with_floor: bool,
    ) -> Result<ObjectsPass> {
        let pipeline = Pipelines::new(
            gpu,
            &shared::scene_pipeline(
                "scene objects pipeline",
                ("scene_main.vert", "scene_lit.frag"),
                shared,
                render_pass,
                vk::FrontFace::COUNTER_CLOCKWISE,
            )?,
            with_floor,
        )?;
        Ok(ObjectsPass { pipeline })
    }

    pub fn record(
        &self,
        gpu: &Gpu,
        cmd: vk::CommandBuffer,
        frame: &FrameInputs,
        shared: &SharedResources,
        geometry: &SceneGeometry,
        floor: bool,
    ) {
        shared::draw_scene(gpu, cmd, self.pipeline.get(floor), ScenePass::Main, frame, shared, geometry);
    }
}
