//! Ownership of Vulkan objects: an `Owned` handle destroys its object when
//! dropped and keeps the context (and so the device) alive until then.

use std::ops::Deref;

use ash::prelude::VkResult;
use ash::vk;

use super::device::Context;
use super::Gpu;
use crate::error::{Result, VkResultExt};

/// A Vulkan handle type that `Owned` can destroy.
pub trait DeviceObject: vk::Handle + Copy {
    /// What the object is, for messages ("sampler", "pipeline").
    const KIND: &'static str;

    /// Destroys the object.
    ///
    /// # Safety
    ///
    /// `self` was made on `context`'s device, the GPU no longer uses it, and
    /// it is destroyed only this once.
    unsafe fn destroy(self, context: &Context);
}

macro_rules! device_object {
    ($handle:ty, $kind:literal, $destroy:ident) => {
        impl DeviceObject for $handle {
            const KIND: &'static str = $kind;

            unsafe fn destroy(self, context: &Context) {
                // SAFETY: as the trait requires of the caller.
                unsafe { context.device.$destroy(self, None) }
            }
        }
    };
}

device_object!(vk::Sampler, "sampler", destroy_sampler);
device_object!(vk::ImageView, "image view", destroy_image_view);
device_object!(vk::DescriptorSetLayout, "descriptor set layout", destroy_descriptor_set_layout);
device_object!(vk::DescriptorPool, "descriptor pool", destroy_descriptor_pool);
device_object!(vk::PipelineLayout, "pipeline layout", destroy_pipeline_layout);
device_object!(vk::Pipeline, "pipeline", destroy_pipeline);
device_object!(vk::RenderPass, "render pass", destroy_render_pass);
device_object!(vk::Framebuffer, "framebuffer", destroy_framebuffer);
device_object!(vk::ShaderModule, "shader module", destroy_shader_module);
device_object!(vk::Fence, "fence", destroy_fence);
device_object!(vk::Semaphore, "semaphore", destroy_semaphore);
device_object!(vk::QueryPool, "query pool", destroy_query_pool);

impl DeviceObject for vk::CommandBuffer {
    const KIND: &'static str = "command buffer";

    unsafe fn destroy(self, context: &Context) {
        // SAFETY: as the trait requires; command buffers of the gpu layer
        // come from the context's pool.
        unsafe { context.device.free_command_buffers(context.command_pool, &[self]) }
    }
}

/// One Vulkan object, destroyed when this is dropped (without waiting: the
/// owner of work in flight waits for it first).
pub struct Owned<H: DeviceObject> {
    raw: H,
    gpu: Gpu,
}

impl<H: DeviceObject> Owned<H> {
    /// Makes an object with `create` (the Vulkan call `call`), after the
    /// context's creation check (`Context::creating`), names it `name` and
    /// takes ownership of it.
    ///
    /// # Safety
    ///
    /// `create` returns a new object made on the device it is given, which
    /// nothing else destroys.
    pub unsafe fn create(
        gpu: &Gpu,
        name: &str,
        call: &'static str,
        create: impl FnOnce(&ash::Device) -> VkResult<H>,
    ) -> Result<Owned<H>> {
        gpu.creating(H::KIND, name)?;
        let raw = create(&gpu.device).vk(call)?;
        gpu.set_name(raw, name);
        gpu.object_made();
        Ok(Owned { raw, gpu: gpu.clone() })
    }

    /// The handle, valid while `self` lives.
    pub fn raw(&self) -> H {
        self.raw
    }
}

impl<H: DeviceObject> Deref for Owned<H> {
    type Target = H;

    fn deref(&self) -> &H {
        &self.raw
    }
}

impl<H: DeviceObject> Drop for Owned<H> {
    fn drop(&mut self) {
        // SAFETY: made on this context's device by `create`, owned only here;
        // whoever submitted work that uses it has waited for that work.
        unsafe { self.raw.destroy(&self.gpu) };
        self.gpu.object_freed();
    }
}

impl<H: DeviceObject + std::fmt::Debug> std::fmt::Debug for Owned<H> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Owned<{}>({:?})", H::KIND, self.raw)
    }
}
