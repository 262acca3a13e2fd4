//! Command recording helpers: one-shot submission and image barriers.

use ash::vk;

use super::image::full_range;
use super::Gpu;
use crate::error::{Result, VkResultExt};

/// A command buffer with its fence, reused frame after frame.
pub struct CommandContext {
    pub cmd: vk::CommandBuffer,
    pub fence: vk::Fence,
}

impl CommandContext {
    pub fn new(gpu: &Gpu, name: &str) -> Result<CommandContext> {
        let info = vk::CommandBufferAllocateInfo::default()
            .command_pool(gpu.command_pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        // SAFETY: the pool belongs to this device.
        let cmd = unsafe { gpu.device.allocate_command_buffers(&info) }.vk("vkAllocateCommandBuffers")?[0];
        // SAFETY: valid create info.
        let fence = unsafe { gpu.device.create_fence(&vk::FenceCreateInfo::default(), None) }.vk("vkCreateFence")?;
        gpu.set_name(cmd, name);
        gpu.set_name(fence, &format!("{name} fence"));
        Ok(CommandContext { cmd, fence })
    }

    pub fn begin(&self, gpu: &Gpu) -> Result<vk::CommandBuffer> {
        let info = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        // SAFETY: the previous submission finished (`submit_and_wait` waits).
        unsafe {
            gpu.device
                .reset_command_buffer(self.cmd, vk::CommandBufferResetFlags::empty())
                .vk("vkResetCommandBuffer")?;
            gpu.device.begin_command_buffer(self.cmd, &info).vk("vkBeginCommandBuffer")?;
        }
        Ok(self.cmd)
    }

    /// Ends, submits and waits for the fence; returns the host time from
    /// submit to fence in seconds.
    pub fn submit_and_wait(&self, gpu: &Gpu) -> Result<f64> {
        // SAFETY: the command buffer is in the recording state; the fence is unsignalled.
        unsafe {
            gpu.device.end_command_buffer(self.cmd).vk("vkEndCommandBuffer")?;
            let cmds = [self.cmd];
            let submit = [vk::SubmitInfo::default().command_buffers(&cmds)];
            let start = std::time::Instant::now();
            gpu.device.queue_submit(gpu.queue, &submit, self.fence).vk("vkQueueSubmit")?;
            gpu.device.wait_for_fences(&[self.fence], true, u64::MAX).vk("vkWaitForFences")?;
            let elapsed = start.elapsed().as_secs_f64();
            gpu.device.reset_fences(&[self.fence]).vk("vkResetFences")?;
            Ok(elapsed)
        }
    }

    pub fn destroy(self, gpu: &Gpu) {
        // SAFETY: not in use (every submission is waited for).
        unsafe {
            gpu.device.destroy_fence(self.fence, None);
            gpu.device.free_command_buffers(gpu.command_pool, &[self.cmd]);
        }
    }
}

/// Records with `record` into a fresh command buffer, submits it and waits.
pub fn submit_once(gpu: &Gpu, record: impl FnOnce(vk::CommandBuffer) -> Result<()>) -> Result<()> {
    let context = CommandContext::new(gpu, "one-shot commands")?;
    let result = context.begin(gpu).and_then(record).and_then(|_| context.submit_and_wait(gpu).map(|_| ()));
    if result.is_err() {
        let _ = gpu.wait_idle();
    }
    context.destroy(gpu);
    result
}

/// One image layout transition with the stages and accesses on both sides.
#[derive(Clone, Copy, Debug)]
pub struct ImageBarrier {
    pub image: vk::Image,
    pub format: vk::Format,
    pub old_layout: vk::ImageLayout,
    pub new_layout: vk::ImageLayout,
    pub src_stage: vk::PipelineStageFlags,
    pub src_access: vk::AccessFlags,
    pub dst_stage: vk::PipelineStageFlags,
    pub dst_access: vk::AccessFlags,
}

pub fn image_barrier(gpu: &Gpu, cmd: vk::CommandBuffer, b: ImageBarrier) {
    let barrier = vk::ImageMemoryBarrier::default()
        .image(b.image)
        .old_layout(b.old_layout)
        .new_layout(b.new_layout)
        .src_access_mask(b.src_access)
        .dst_access_mask(b.dst_access)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .subresource_range(full_range(b.format));
    // SAFETY: recording into a command buffer of this device.
    unsafe {
        gpu.device.cmd_pipeline_barrier(
            cmd,
            b.src_stage,
            b.dst_stage,
            vk::DependencyFlags::empty(),
            &[],
            &[],
            &[barrier],
        )
    };
}
