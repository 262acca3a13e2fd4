//! Section 4, step 3: the refraction map. What lies below the water, from
//! the main camera, clipped by the water plane the other way; alpha holds s,
//! the underwater path length along the eye ray. Where nothing lies below,
//! the map is cleared to the water's colour at the sky distance, which the
//! attenuation turns into deep water.

use ash::vk;

use super::frame::{FrameInputs, ScenePass};
use super::geometry::SceneGeometry;
use super::shared::{self, Pipelines, SharedResources};
use super::targets::{RenderTarget, RenderTargetDesc};
use crate::error::Result;
use crate::gpu::Gpu;
use crate::views::MapLayout;

/// Fields are declared in the order they are destroyed: the pipelines
/// before the render pass they were made for.
pub struct RefractionPass {
    scene_pipeline: Pipelines,
    pub target: RenderTarget,
}

impl RefractionPass {
    /// The map is `layout.refraction_size`: the output's shape at the
    /// layout's scale, or one texel when no object of the scene reaches
    /// below the water (the map cannot show anything but deep water then).
    /// The water looks it up by the main view's uv, whatever its size; its
    /// viewport and scissor follow its extent (`RenderTarget::begin`).
    pub fn new(gpu: &Gpu, layout: &MapLayout, shared: &SharedResources, with_floor: bool) -> Result<RefractionPass> {
        let extent = layout.refraction_size;
        let target = RenderTarget::new(
            gpu,
            &RenderTargetDesc {
                name: "refraction map",
                extent,
                colour_format: layout.distance_format,
                colour_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                copied_depth: false,
            },
        )?;
        let scene_pipeline = Pipelines::new(
            gpu,
            &shared::scene_pipeline(
                "refraction scene pipeline",
                ("scene_refraction.vert", "scene_distance.frag"),
                shared,
                *target.render_pass,
                vk::FrontFace::COUNTER_CLOCKWISE,
            )?,
            with_floor,
        )?;
        Ok(RefractionPass { scene_pipeline, target })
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
        let c = frame.uniforms.water_colour;
        self.target.begin(gpu, cmd, [c[0], c[1], c[2], frame.uniforms.sky_distance]);
        shared::draw_scene(gpu, cmd, self.scene_pipeline.get(floor), ScenePass::Refraction, frame, shared, geometry);
        self.target.end(gpu, cmd);
    }
}
