//! Section 4, step 6: the rest of the scene, lit by the sun, in the main view.

use ash::vk;

use super::frame::{FrameInputs, ScenePass};
use super::geometry::SceneGeometry;
use super::shared::{self, Pipelines, SharedResources};
use crate::error::Result;
use crate::gpu::pipeline::{GraphicsPipelineDesc, VertexLayout};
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
            &GraphicsPipelineDesc {
                name: "scene objects pipeline",
                vertex_shader: super::shared::shader("scene_main.vert")?,
                fragment_shader: super::shared::shader("scene_lit.frag")?,
                vertex_layout: VertexLayout::Mesh,
                layout: *shared.scene_layout,
                render_pass,
                cull_mode: vk::CullModeFlags::BACK,
                front_face: vk::FrontFace::COUNTER_CLOCKWISE,
                depth_write: true,
                depth_compare: vk::CompareOp::GREATER,
                fragment_constants: &[],
                additive: false,
            },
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
        let draws = frame.draws(ScenePass::Main);
        if draws.is_empty() {
            return;
        }
        shared::bind(gpu, cmd, self.pipeline.get(floor));
        shared.bind_frame(gpu, cmd, *shared.scene_layout);
        geometry.draw_objects(gpu, cmd, *shared.scene_layout, frame, draws);
    }
}
