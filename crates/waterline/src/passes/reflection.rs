//! Section 4, step 2: the reflection map. The scene mirrored in the water
//! plane (M), clipped to what stands above the water, seen through the wider
//! reflection projection; alpha holds d, and where nothing is hit, the sky
//! with alpha d_sky. For the filtered waves that blur the reflection
//! (`lean`, `lean-aniso`), its colour is also blitted into an image with a
//! mip chain (`record_mips`).

use ash::vk;

use super::frame::{FrameInputs, ScenePass};
use super::geometry::SceneGeometry;
use super::shared::{self, Pipelines, SharedResources};
use super::targets::{RenderTarget, RenderTargetDesc};
use crate::error::Result;
use crate::gpu::commands::{image_barrier, Use};
use crate::gpu::format::COLOUR_LAYER;
use crate::gpu::{mipmaps, Gpu, Image, ImageDesc};
use crate::views::MapLayout;

/// Fields are declared in the order they are destroyed: the pipelines
/// before the render pass they were made for.
pub struct ReflectionPass {
    scene_pipeline: Pipelines,
    sky_pipeline: Pipelines,
    pub target: RenderTarget,
    /// The map's colour with a full mip chain (half floats: it is read for
    /// colour alone, never for d).
    pub mips: Image,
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
        let mips = Image::with_mips(
            gpu,
            &ImageDesc {
                name: "reflection mips",
                extent: layout.reflection_size,
                format: vk::Format::R16G16B16A16_SFLOAT,
                usage: vk::ImageUsageFlags::SAMPLED
                    | vk::ImageUsageFlags::TRANSFER_SRC
                    | vk::ImageUsageFlags::TRANSFER_DST,
            },
            Image::full_chain(layout.reflection_size),
        )?;
        let scene_pipeline = Pipelines::new(
            gpu,
            &shared::scene_pipeline(
                "reflection scene pipeline",
                ("scene_reflection.vert", "scene_distance.frag"),
                shared,
                *target.render_pass,
                // Mirroring flips the winding of every triangle.
                vk::FrontFace::CLOCKWISE,
            )?,
            with_floor,
        )?;
        let sky_pipeline = Pipelines::new(
            gpu,
            &shared::sky_pipeline(
                "reflection sky pipeline",
                ("sky_reflection.vert", "sky_reflection.frag"),
                shared,
                *target.render_pass,
            )?,
            with_floor,
        )?;
        Ok(ReflectionPass { scene_pipeline, sky_pipeline, target, mips })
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
        shared::draw_scene(gpu, cmd, self.scene_pipeline.get(floor), ScenePass::Reflection, frame, shared, geometry);
        shared::draw_sky(gpu, cmd, self.sky_pipeline.get(floor), shared);
        self.target.end(gpu, cmd);
    }
}

impl ReflectionPass {
    /// Records the map's colour into `mips` and its mip chain, after
    /// `record`: the map's writes made visible to the blit, the map handed
    /// back to the water's reads, and every level of `mips` left for them
    /// (an earlier frame's water may still read the levels being remade).
    pub fn record_mips(&self, gpu: &Gpu, cmd: vk::CommandBuffer) {
        let map = &self.target.colour;
        let written = Use::new(
            self.target.colour_layout,
            vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT,
            vk::AccessFlags::COLOR_ATTACHMENT_WRITE,
        );
        image_barrier(gpu, cmd, map.barrier(written, Use::TRANSFER_READ));
        let discarded =
            Use::new(vk::ImageLayout::UNDEFINED, vk::PipelineStageFlags::FRAGMENT_SHADER, vk::AccessFlags::empty());
        image_barrier(gpu, cmd, self.mips.barrier(discarded, Use::TRANSFER_WRITE));
        let corner = vk::Offset3D { x: map.extent.width as i32, y: map.extent.height as i32, z: 1 };
        let blit = vk::ImageBlit::default()
            .src_subresource(COLOUR_LAYER)
            .src_offsets([vk::Offset3D::default(), corner])
            .dst_subresource(COLOUR_LAYER)
            .dst_offsets([vk::Offset3D::default(), corner]);
        // SAFETY: the same extent on both sides, in the layouts the barriers
        // above left them in; a blit converts the map's format to the mips'.
        unsafe {
            gpu.device.cmd_blit_image(
                cmd,
                map.image,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                self.mips.image,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &[blit],
                vk::Filter::NEAREST,
            )
        };
        let copied =
            Use::new(vk::ImageLayout::TRANSFER_SRC_OPTIMAL, vk::PipelineStageFlags::TRANSFER, vk::AccessFlags::empty());
        image_barrier(gpu, cmd, map.barrier(copied, Use::FRAGMENT_READ));
        // The barrier above has waited for the earlier frame's reads of
        // every level and left them for the transfer: the chain's own
        // barriers come after it.
        mipmaps::record_mip_chain(
            gpu,
            cmd,
            &self.mips,
            Use::TRANSFER_WRITE,
            vk::PipelineStageFlags::TRANSFER,
            Use::FRAGMENT_READ,
        );
    }
}
