//! Section 4, step 2: the reflection map. The scene mirrored in the water
//! plane (M), clipped to what stands above the water, seen through the wider
//! reflection projection; alpha holds d, and where nothing is hit, the sky
//! with alpha d_sky.

use ash::vk;

use super::frame::{FrameInputs, ScenePass};
use super::geometry::SceneGeometry;
use super::shared::{self, Pipelines, SharedResources};
use super::targets::{RenderTarget, RenderTargetDesc};
use crate::error::Result;
use crate::gpu::pipeline::{GraphicsPipelineDesc, VertexLayout};
use crate::gpu::Gpu;
use crate::views::MapLayout;

/// Fields are declared in the order they are destroyed: the pipelines
/// before the render pass they were made for.
pub struct ReflectionPass {
    scene_pipeline: Pipelines,
    sky_pipeline: Pipelines,
    pub target: RenderTarget,
}

impl ReflectionPass {
    pub fn new(gpu: &Gpu, layout: &MapLayout, shared: &SharedResources, with_floor: bool) -> Result<ReflectionPass> {
        let target = RenderTarget::new(
            gpu,
            &RenderTargetDesc {
                name: "reflection map",
                extent: layout.reflection_size,
                colour_format: layout.distance_format,
                colour_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                copied_depth: false,
            },
        )?;
        let scene_pipeline = Pipelines::new(
            gpu,
            &GraphicsPipelineDesc {
                name: "reflection scene pipeline",
                vertex_shader: "scene_reflection.vert",
                fragment_shader: "scene_distance.frag",
                vertex_layout: VertexLayout::Mesh,
                layout: *shared.scene_layout,
                render_pass: *target.render_pass,
                cull_mode: vk::CullModeFlags::BACK,
                // Mirroring flips the winding of every triangle.
                front_face: vk::FrontFace::CLOCKWISE,
                depth_write: true,
                depth_compare: vk::CompareOp::GREATER,
                fragment_constants: &[],
            },
            with_floor,
        )?;
        let sky_pipeline = Pipelines::new(
            gpu,
            &GraphicsPipelineDesc {
                name: "reflection sky pipeline",
                vertex_shader: "sky_reflection.vert",
                fragment_shader: "sky_reflection.frag",
                vertex_layout: VertexLayout::None,
                layout: *shared.sky_layout,
                render_pass: *target.render_pass,
                cull_mode: vk::CullModeFlags::NONE,
                front_face: vk::FrontFace::COUNTER_CLOCKWISE,
                depth_write: false,
                depth_compare: vk::CompareOp::GREATER_OR_EQUAL,
                fragment_constants: &[],
            },
            with_floor,
        )?;
        Ok(ReflectionPass { scene_pipeline, sky_pipeline, target })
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
        // Cleared to d_sky: the water shader reads it as "sky".
        self.target.begin(gpu, cmd, [0.0, 0.0, 0.0, frame.uniforms.sky_distance]);
        let draws = frame.draws(ScenePass::Reflection);
        if !draws.is_empty() {
            shared::bind(gpu, cmd, self.scene_pipeline.get(floor));
            shared.bind_frame(gpu, cmd, *shared.scene_layout);
            geometry.draw_objects(gpu, cmd, *shared.scene_layout, frame, draws);
        }
        shared::bind(gpu, cmd, self.sky_pipeline.get(floor));
        shared.bind_frame(gpu, cmd, *shared.sky_layout);
        shared::draw_fullscreen(gpu, cmd);
        self.target.end(gpu, cmd);
    }
}
