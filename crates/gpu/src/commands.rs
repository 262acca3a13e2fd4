//! Command recording helpers: one-shot submission, debug labels and image
//! barriers.

use std::fmt::Display;

use ash::vk;

use super::format::full_range;
pub use super::labels::Label;
use super::{Gpu, Owned};
use crate::error::{Result, VkResultExt};

/// A command buffer with its fence, reused frame after frame. Fields are
/// declared in the order they are destroyed.
pub struct CommandContext {
    pub cmd: Owned<vk::CommandBuffer>,
    pub fence: Owned<vk::Fence>,
}

impl CommandContext {
    pub fn new(gpu: &Gpu, name: &str) -> Result<CommandContext> {
        let info = vk::CommandBufferAllocateInfo::default()
            .command_pool(gpu.command_pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        // SAFETY: one new command buffer from the context's pool, which
        // `Owned` frees it to.
        let cmd = unsafe {
            Owned::create(gpu, name, "vkAllocateCommandBuffers", |device| {
                device.allocate_command_buffers(&info).map(|cmds| cmds[0])
            })
        }?;
        let fence_name = format!("{name} fence");
        // SAFETY: valid create info; the fence is new.
        let fence = unsafe {
            Owned::create(gpu, &fence_name, "vkCreateFence", |device| {
                device.create_fence(&vk::FenceCreateInfo::default(), None)
            })
        }?;
        Ok(CommandContext { cmd, fence })
    }

    pub fn begin(&self, gpu: &Gpu) -> Result<vk::CommandBuffer> {
        let info = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        gpu.labels_reset(*self.cmd);
        // SAFETY: the previous submission finished (`submit_and_wait` waits).
        unsafe {
            gpu.device
                .reset_command_buffer(*self.cmd, vk::CommandBufferResetFlags::empty())
                .vk("vkResetCommandBuffer")?;
            gpu.device.begin_command_buffer(*self.cmd, &info).vk("vkBeginCommandBuffer")?;
        }
        Ok(*self.cmd)
    }

    /// Ends and submits the commands, signalling the fence when they finish.
    pub fn submit(&self, gpu: &Gpu) -> Result<()> {
        gpu.submitting()?;
        gpu.labels_closed(*self.cmd);
        // SAFETY: the command buffer is in the recording state; the fence is
        // unsignalled (`wait` resets it).
        unsafe {
            gpu.device.end_command_buffer(*self.cmd).vk("vkEndCommandBuffer")?;
            let cmds = [*self.cmd];
            let submit = [vk::SubmitInfo::default().command_buffers(&cmds)];
            gpu.device.queue_submit(gpu.queue, &submit, *self.fence).vk("vkQueueSubmit")
        }
    }

    /// Waits for the last submission's fence and resets it.
    pub fn wait(&self, gpu: &Gpu) -> Result<()> {
        // SAFETY: the fence was passed to the last submission.
        unsafe {
            gpu.device.wait_for_fences(&[*self.fence], true, u64::MAX).vk("vkWaitForFences")?;
            gpu.device.reset_fences(&[*self.fence]).vk("vkResetFences")
        }
    }

    /// Ends, submits and waits for the fence; returns the host time from
    /// submit to fence in seconds.
    pub fn submit_and_wait(&self, gpu: &Gpu) -> Result<f64> {
        let start = std::time::Instant::now();
        self.submit(gpu)?;
        self.wait(gpu)?;
        Ok(start.elapsed().as_secs_f64())
    }
}

/// Records with `record` into a fresh command buffer, submits it and waits.
pub fn submit_once(gpu: &Gpu, record: impl FnOnce(vk::CommandBuffer) -> Result<()>) -> Result<()> {
    let context = CommandContext::new(gpu, "one-shot commands")?;
    let result = context.begin(gpu).and_then(record).and_then(|_| context.submit_and_wait(gpu).map(|_| ()));
    if result.is_err() {
        // The submission may still run; the context is freed when this returns.
        let _ = gpu.wait_idle();
    }
    result
}

/// Records what `record` records inside a debug label named `name`, which
/// a capture (RenderDoc, Nsight) shows as a group: the frame's passes are
/// labelled as the paper's section 4 names them. The label ends when
/// `record` returns, or unwinds. Without VK_EXT_debug_utils nothing is
/// recorded and `name` is not formatted: pass `format_args!` for a name
/// made of parts.
pub fn label<R>(gpu: &Gpu, cmd: vk::CommandBuffer, name: impl Display, record: impl FnOnce() -> R) -> R {
    let _label = Label::begin(gpu, cmd, name);
    record()
}

/// One side of an image barrier: the layout the image is in, and the stage
/// and access that use it there.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Use {
    pub layout: vk::ImageLayout,
    pub stage: vk::PipelineStageFlags,
    pub access: vk::AccessFlags,
}

impl Use {
    pub const fn new(layout: vk::ImageLayout, stage: vk::PipelineStageFlags, access: vk::AccessFlags) -> Use {
        Use { layout, stage, access }
    }

    /// Before anything: the contents are discarded.
    pub const NOTHING: Use =
        Use::new(vk::ImageLayout::UNDEFINED, vk::PipelineStageFlags::TOP_OF_PIPE, vk::AccessFlags::empty());
    pub const TRANSFER_WRITE: Use = Use::new(
        vk::ImageLayout::TRANSFER_DST_OPTIMAL,
        vk::PipelineStageFlags::TRANSFER,
        vk::AccessFlags::TRANSFER_WRITE,
    );
    pub const TRANSFER_READ: Use = Use::new(
        vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
        vk::PipelineStageFlags::TRANSFER,
        vk::AccessFlags::TRANSFER_READ,
    );
    /// Sampled by a fragment shader.
    pub const FRAGMENT_READ: Use = Use::new(
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        vk::PipelineStageFlags::FRAGMENT_SHADER,
        vk::AccessFlags::SHADER_READ,
    );
    /// A colour attachment loaded and written by a render pass.
    pub const COLOUR_ATTACHMENT: Use = Use::new(
        vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
        vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT,
        vk::AccessFlags::from_raw(
            vk::AccessFlags::COLOR_ATTACHMENT_READ.as_raw() | vk::AccessFlags::COLOR_ATTACHMENT_WRITE.as_raw(),
        ),
    );
    /// A depth attachment tested and written by a render pass.
    pub const DEPTH_ATTACHMENT: Use = Use::new(
        vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
        vk::PipelineStageFlags::from_raw(
            vk::PipelineStageFlags::EARLY_FRAGMENT_TESTS.as_raw()
                | vk::PipelineStageFlags::LATE_FRAGMENT_TESTS.as_raw(),
        ),
        vk::AccessFlags::from_raw(
            vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_READ.as_raw()
                | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE.as_raw(),
        ),
    );
    /// Written as a storage image by a compute shader.
    pub const COMPUTE_WRITE: Use =
        Use::new(vk::ImageLayout::GENERAL, vk::PipelineStageFlags::COMPUTE_SHADER, vk::AccessFlags::SHADER_WRITE);
    /// Read as a storage image by a compute shader.
    pub const COMPUTE_READ: Use =
        Use::new(vk::ImageLayout::GENERAL, vk::PipelineStageFlags::COMPUTE_SHADER, vk::AccessFlags::SHADER_READ);
}

/// One image layout transition, from one use to the next.
#[derive(Clone, Copy, Debug)]
pub struct ImageBarrier {
    pub image: vk::Image,
    pub format: vk::Format,
    pub from: Use,
    pub to: Use,
}

pub fn image_barrier(gpu: &Gpu, cmd: vk::CommandBuffer, b: ImageBarrier) {
    barrier_over(gpu, cmd, b, full_range(b.format));
}

/// The same transition for mip level `level` of the image alone.
pub fn image_level_barrier(gpu: &Gpu, cmd: vk::CommandBuffer, b: ImageBarrier, level: u32) {
    let range = vk::ImageSubresourceRange { base_mip_level: level, level_count: 1, ..full_range(b.format) };
    barrier_over(gpu, cmd, b, range);
}

fn barrier_over(gpu: &Gpu, cmd: vk::CommandBuffer, b: ImageBarrier, range: vk::ImageSubresourceRange) {
    let barrier = vk::ImageMemoryBarrier::default()
        .image(b.image)
        .old_layout(b.from.layout)
        .new_layout(b.to.layout)
        .src_access_mask(b.from.access)
        .dst_access_mask(b.to.access)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .subresource_range(range);
    // SAFETY: recording into a command buffer of this device.
    unsafe {
        gpu.device.cmd_pipeline_barrier(
            cmd,
            b.from.stage,
            b.to.stage,
            vk::DependencyFlags::empty(),
            &[],
            &[],
            &[barrier],
        )
    };
}
