//! A colour target and a depth target with the render pass and framebuffer
//! that draw into them: the reflection map, the refraction map, the main view.

use ash::vk;

use crate::error::Result;
use crate::gpu::pipeline::{self, RenderPassDesc};
use crate::gpu::{Gpu, Image, ImageDesc, Owned};

pub const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

/// Fields are declared in the order they are destroyed: the framebuffer
/// before the pass and the images it was made with.
pub struct RenderTarget {
    pub framebuffer: Owned<vk::Framebuffer>,
    pub render_pass: Owned<vk::RenderPass>,
    pub colour: Image,
    /// The depth target, unless it is borrowed from another target (which
    /// must then outlive this one).
    pub depth: Option<Image>,
    /// The layout the colour target is left in after the pass.
    pub colour_layout: vk::ImageLayout,
}

#[derive(Clone, Copy, Debug)]
pub struct RenderTargetDesc<'a> {
    pub name: &'a str,
    pub extent: vk::Extent2D,
    pub colour_format: vk::Format,
    /// SHADER_READ_ONLY_OPTIMAL for maps the water samples, TRANSFER_SRC_OPTIMAL
    /// for images read back.
    pub colour_layout: vk::ImageLayout,
    /// Whether the depth is copied out (the main view's, which the
    /// screen-space methods sample a copy of).
    pub copied_depth: bool,
}

impl RenderTarget {
    pub fn new(gpu: &Gpu, desc: &RenderTargetDesc) -> Result<RenderTarget> {
        let depth = Image::new(
            gpu,
            &ImageDesc {
                name: &format!("{} depth", desc.name),
                extent: desc.extent,
                format: DEPTH_FORMAT,
                usage: if desc.copied_depth {
                    vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC
                } else {
                    vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT
                },
            },
        )?;
        let view = depth.view;
        Self::with_depth(gpu, desc, Some(depth), view)
    }

    /// A colour target drawn over the depth that `other`'s pass left (loaded,
    /// not cleared); `other` keeps owning the depth image, so drop this
    /// target first.
    pub fn with_shared_depth(gpu: &Gpu, desc: &RenderTargetDesc, other: &RenderTarget) -> Result<RenderTarget> {
        let depth_view = match &other.depth {
            Some(d) => d.view,
            None => return Err(crate::error::Error::Unsupported("a shared depth target must own its depth".into())),
        };
        Self::with_depth(gpu, desc, None, depth_view)
    }

    /// The colour image, render pass and framebuffer over `depth_view`; the
    /// depth is cleared when this target owns it (`depth`), loaded otherwise.
    fn with_depth(
        gpu: &Gpu,
        desc: &RenderTargetDesc,
        depth: Option<Image>,
        depth_view: vk::ImageView,
    ) -> Result<RenderTarget> {
        let colour = Image::new(
            gpu,
            &ImageDesc {
                name: &format!("{} colour", desc.name),
                extent: desc.extent,
                format: desc.colour_format,
                usage: vk::ImageUsageFlags::COLOR_ATTACHMENT
                    | vk::ImageUsageFlags::SAMPLED
                    | vk::ImageUsageFlags::TRANSFER_SRC,
            },
        )?;
        let render_pass = pipeline::render_pass(
            gpu,
            &RenderPassDesc {
                name: desc.name,
                color_format: desc.colour_format,
                color_final_layout: desc.colour_layout,
                depth_format: DEPTH_FORMAT,
                load_depth: depth.is_none(),
                store_depth: true,
                load_colour: None,
            },
        )?;
        let framebuffer = pipeline::framebuffer(
            gpu,
            &format!("{} framebuffer", desc.name),
            *render_pass,
            &[colour.view, depth_view],
            desc.extent,
        )?;
        Ok(RenderTarget { framebuffer, render_pass, colour, depth, colour_layout: desc.colour_layout })
    }

    /// Begins the render pass, clearing colour to `clear` and depth to 0 (the
    /// far plane with reverse Z), and sets the viewport.
    pub fn begin(&self, gpu: &Gpu, cmd: vk::CommandBuffer, clear: [f32; 4]) {
        self.begin_in(gpu, cmd, *self.render_pass, clear);
    }

    /// As `begin`, with another render pass compatible with this target's
    /// (the same formats: it may load where this one clears), over this
    /// target's framebuffer.
    pub fn begin_in(&self, gpu: &Gpu, cmd: vk::CommandBuffer, render_pass: vk::RenderPass, clear: [f32; 4]) {
        let clears = [
            vk::ClearValue { color: vk::ClearColorValue { float32: clear } },
            vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: 0.0, stencil: 0 } },
        ];
        let info = vk::RenderPassBeginInfo::default()
            .render_pass(render_pass)
            .framebuffer(*self.framebuffer)
            .render_area(vk::Rect2D { offset: vk::Offset2D { x: 0, y: 0 }, extent: self.colour.extent })
            .clear_values(&clears);
        // SAFETY: recording outside any render pass.
        unsafe { gpu.device.cmd_begin_render_pass(cmd, &info, vk::SubpassContents::INLINE) };
        pipeline::set_viewport(gpu, cmd, self.colour.extent);
    }

    pub fn end(&self, gpu: &Gpu, cmd: vk::CommandBuffer) {
        // SAFETY: inside the render pass begun by `begin`.
        unsafe { gpu.device.cmd_end_render_pass(cmd) };
    }
}
