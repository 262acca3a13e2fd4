//! For the screen-space methods (`ssr`, `ssr-dbs`): the main view's opaque
//! colour and depth made readable by the water shader. The objects and the
//! sky are drawn into the main view first (its own render pass); then its
//! colour and depth are copied to images the water samples, and a second
//! render pass over the same framebuffer loads both and draws the water,
//! depth-tested against the objects as in the other methods' single pass.
//! Sampling an attachment while rendering to it would be a feedback loop;
//! the copies make it none.
//!
//! Why the depth is copied too, rather than held in
//! DEPTH_STENCIL_READ_ONLY_OPTIMAL and sampled while it is tested: a
//! render pass must then load and store it (the analysis pass after it
//! reads it), and on Vulkan 1.2 without VK_EXT_load_store_op_none a store
//! is a write, which the synchronization validation reports as a write
//! after the water shader's reads in the same subpass; a depth stored
//! DONT_CARE would be lost for the analysis pass. Copying the depth costs
//! 4 bytes a pixel more per frame (the colour's 8), for these methods only.
//!
//! The other methods draw the main view in one render pass and never pay
//! for the copies (the copy images are made with the renderer all the
//! same, so that the water's descriptors never change while a frame is in
//! flight).

use ash::vk;

use super::targets::{RenderTarget, DEPTH_FORMAT};
use crate::error::{Error, Result};
use crate::gpu::commands::{image_barrier, Use};
use crate::gpu::format::COLOUR_LAYER;
use crate::gpu::pipeline::{self, RenderPassDesc};
use crate::gpu::{Gpu, Image, ImageDesc, Owned};

/// Fields are declared in the order they are destroyed.
pub struct ScreenSpacePass {
    /// The main view's colour and depth, loaded: the water drawn over the
    /// opaque scene (with the main view's framebuffer).
    water_pass: Owned<vk::RenderPass>,
    /// The opaque scene's colour and depth as the water samples them
    /// (SHADER_READ_ONLY_OPTIMAL).
    pub opaque_colour: Image,
    pub opaque_depth: Image,
}

impl ScreenSpacePass {
    /// An error if `main_view` borrows its depth (the main view never does).
    pub fn new(gpu: &Gpu, main_view: &RenderTarget) -> Result<ScreenSpacePass> {
        if main_view.depth.is_none() {
            return Err(Error::Unsupported("the screen-space copies need a main view that owns its depth".into()));
        }
        let colour = &main_view.colour;
        let copy = |name: &str, format| {
            Image::new(
                gpu,
                &ImageDesc {
                    name,
                    extent: colour.extent,
                    format,
                    usage: vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST,
                },
            )
        };
        let opaque_colour = copy("opaque scene colour", colour.format)?;
        let opaque_depth = copy("opaque scene depth", DEPTH_FORMAT)?;
        let water_pass = pipeline::render_pass(
            gpu,
            &RenderPassDesc {
                name: "main view: water over the opaque scene",
                color_format: colour.format,
                color_final_layout: main_view.colour_layout,
                depth_format: DEPTH_FORMAT,
                load_depth: true,
                store_depth: true,
                load_colour: Some(Use::COLOUR_ATTACHMENT.layout),
            },
        )?;
        Ok(ScreenSpacePass { water_pass, opaque_colour, opaque_depth })
    }

    /// After the main view's first render pass (objects and sky) has ended:
    /// copies its colour and depth to `opaque_colour` and `opaque_depth`,
    /// and gives both back to the second render pass (`main_view` owns its
    /// depth: `new` checked).
    ///
    /// The barriers, reasoned one by one (the validator is not leaned on):
    /// - The main view's render pass left its colour in TRANSFER_SRC_OPTIMAL
    ///   and its depth in DEPTH_STENCIL_ATTACHMENT_OPTIMAL, and its external
    ///   dependency makes both's writes available and visible to transfer
    ///   reads: the colour may be copied as it is; the depth moves to
    ///   TRANSFER_SRC_OPTIMAL, after the late fragment tests' writes.
    /// - The copies' old contents are discarded (UNDEFINED), but the
    ///   previous frame's water (and analysis) may still be sampling them:
    ///   the copies' writes wait for fragment shading before them (write
    ///   after read: an execution dependency, no access to make available).
    /// - After the copies: their writes are made visible to the fragment
    ///   shader, the images moving to SHADER_READ_ONLY_OPTIMAL; the colour
    ///   and depth go back to attachment layouts once the copies have read
    ///   them (write after read), with the first pass's writes, available
    ///   already, made visible to the loads, tests and writes of the second.
    pub fn record_copy(&self, gpu: &Gpu, cmd: vk::CommandBuffer, main_view: &RenderTarget) {
        let colour = &main_view.colour;
        let Some(depth) = &main_view.depth else { return };
        let previous_reads =
            Use::new(vk::ImageLayout::UNDEFINED, vk::PipelineStageFlags::FRAGMENT_SHADER, vk::AccessFlags::empty());
        image_barrier(gpu, cmd, self.opaque_colour.barrier(previous_reads, Use::TRANSFER_WRITE));
        image_barrier(gpu, cmd, self.opaque_depth.barrier(previous_reads, Use::TRANSFER_WRITE));
        image_barrier(gpu, cmd, depth.barrier(Use::DEPTH_ATTACHMENT, Use::TRANSFER_READ));
        let depth_layer = vk::ImageSubresourceLayers { aspect_mask: vk::ImageAspectFlags::DEPTH, ..COLOUR_LAYER };
        let extent = vk::Extent3D { width: colour.extent.width, height: colour.extent.height, depth: 1 };
        for (from, to, layer) in [(colour, &self.opaque_colour, COLOUR_LAYER), (depth, &self.opaque_depth, depth_layer)]
        {
            let region = vk::ImageCopy {
                src_subresource: layer,
                src_offset: vk::Offset3D::default(),
                dst_subresource: layer,
                dst_offset: vk::Offset3D::default(),
                extent,
            };
            // SAFETY: each pair has one extent and format, in the layouts the
            // barriers above left them in.
            unsafe {
                gpu.device.cmd_copy_image(
                    cmd,
                    from.image,
                    vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                    to.image,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    &[region],
                )
            };
        }
        image_barrier(gpu, cmd, self.opaque_colour.barrier(Use::TRANSFER_WRITE, Use::FRAGMENT_READ));
        image_barrier(gpu, cmd, self.opaque_depth.barrier(Use::TRANSFER_WRITE, Use::FRAGMENT_READ));
        let copied =
            Use::new(vk::ImageLayout::TRANSFER_SRC_OPTIMAL, vk::PipelineStageFlags::TRANSFER, vk::AccessFlags::empty());
        image_barrier(gpu, cmd, colour.barrier(copied, Use::COLOUR_ATTACHMENT));
        image_barrier(gpu, cmd, depth.barrier(copied, Use::DEPTH_ATTACHMENT));
    }

    /// For the methods that sample no opaque copy: the first pass's colour
    /// and depth handed to the second, its writes made visible to the
    /// second's loads, tests and writes (the colour leaves the first pass in
    /// its final layout, the depth as an attachment).
    pub fn record_handoff(&self, gpu: &Gpu, cmd: vk::CommandBuffer, main_view: &RenderTarget) {
        let colour = &main_view.colour;
        let Some(depth) = &main_view.depth else { return };
        let written = Use::new(
            main_view.colour_layout,
            vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT,
            vk::AccessFlags::COLOR_ATTACHMENT_WRITE,
        );
        image_barrier(gpu, cmd, colour.barrier(written, Use::COLOUR_ATTACHMENT));
        image_barrier(gpu, cmd, depth.barrier(Use::DEPTH_ATTACHMENT, Use::DEPTH_ATTACHMENT));
    }

    /// Begins the second render pass of the main view: the water over the
    /// opaque colour and depth (after `record_copy` or `record_handoff`).
    pub fn begin_water(&self, gpu: &Gpu, cmd: vk::CommandBuffer, main_view: &RenderTarget) {
        main_view.begin_in(gpu, cmd, *self.water_pass, [0.0; 4]);
    }
}
