//! Buffers: device-local ones filled through a staging copy, and host-visible
//! ones for uniforms and readback.

use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use gpu_allocator::MemoryLocation;

use super::Gpu;
use crate::error::{Error, Result, VkResultExt};

#[derive(Clone, Copy, Debug)]
pub struct BufferDesc<'a> {
    pub name: &'a str,
    pub size: u64,
    pub usage: vk::BufferUsageFlags,
    pub location: MemoryLocation,
}

/// A buffer and its memory; dropping it destroys the buffer, then gives the
/// memory back.
pub struct Buffer {
    pub buffer: vk::Buffer,
    pub size: u64,
    pub name: String,
    /// Null until bound.
    allocation: Allocation,
    gpu: Gpu,
}

impl Buffer {
    pub fn new(gpu: &Gpu, desc: &BufferDesc) -> Result<Buffer> {
        let info = vk::BufferCreateInfo::default()
            .size(desc.size.max(4))
            .usage(desc.usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE);
        gpu.creating("buffer", desc.name)?;
        // SAFETY: valid create info; destroyed by `Drop`.
        let raw = unsafe { gpu.device.create_buffer(&info, None) }.vk("vkCreateBuffer")?;
        gpu.object_made();
        // Owned from here on: an error below drops it.
        let mut buffer = Buffer {
            buffer: raw,
            size: desc.size,
            name: desc.name.to_string(),
            allocation: Allocation::default(),
            gpu: gpu.clone(),
        };
        // SAFETY: the buffer was just created on this device.
        let requirements = unsafe { gpu.device.get_buffer_memory_requirements(raw) };
        buffer.allocation = gpu.allocate(&AllocationCreateDesc {
            name: desc.name,
            requirements,
            location: desc.location,
            linear: true,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        })?;
        let allocation = &buffer.allocation;
        // SAFETY: memory from the allocator satisfies `requirements`; it
        // stays allocated while bound (`Drop` frees it after the buffer).
        unsafe { gpu.device.bind_buffer_memory(raw, allocation.memory(), allocation.offset()) }
            .vk("vkBindBufferMemory")?;
        gpu.set_name(raw, desc.name);
        Ok(buffer)
    }

    /// A device-local buffer holding `bytes`, uploaded through a staging buffer.
    pub fn with_data(gpu: &Gpu, name: &str, usage: vk::BufferUsageFlags, bytes: &[u8]) -> Result<Buffer> {
        let buffer = Buffer::new(
            gpu,
            &BufferDesc {
                name,
                size: bytes.len() as u64,
                usage: usage | vk::BufferUsageFlags::TRANSFER_DST,
                location: MemoryLocation::GpuOnly,
            },
        )?;
        let mut staging = Buffer::new(
            gpu,
            &BufferDesc {
                name: &format!("{name} staging"),
                size: bytes.len() as u64,
                usage: vk::BufferUsageFlags::TRANSFER_SRC,
                location: MemoryLocation::CpuToGpu,
            },
        )?;
        staging.write(0, bytes)?;
        super::commands::submit_once(gpu, |cmd| {
            let _label = super::labels::Label::begin(gpu, cmd, format_args!("upload: {name}"));
            let region = vk::BufferCopy { src_offset: 0, dst_offset: 0, size: bytes.len() as u64 };
            // The copy's writes are made visible to the stages that read
            // vertex, index and uniform data in later submissions.
            let barrier = vk::BufferMemoryBarrier::default()
                .src_access_mask(vk::AccessFlags::TRANSFER_WRITE)
                .dst_access_mask(
                    vk::AccessFlags::VERTEX_ATTRIBUTE_READ
                        | vk::AccessFlags::INDEX_READ
                        | vk::AccessFlags::UNIFORM_READ,
                )
                .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .buffer(buffer.buffer)
                .offset(0)
                .size(vk::WHOLE_SIZE);
            // SAFETY: both buffers are large enough and in use only by this command.
            unsafe {
                gpu.device.cmd_copy_buffer(cmd, staging.buffer, buffer.buffer, &[region]);
                gpu.device.cmd_pipeline_barrier(
                    cmd,
                    vk::PipelineStageFlags::TRANSFER,
                    vk::PipelineStageFlags::VERTEX_INPUT | vk::PipelineStageFlags::VERTEX_SHADER,
                    vk::DependencyFlags::empty(),
                    &[],
                    &[barrier],
                    &[],
                );
            }
            Ok(())
        })?;
        Ok(buffer)
    }

    /// Writes `bytes` at `offset` into a host-visible buffer.
    pub fn write(&mut self, offset: usize, bytes: &[u8]) -> Result<()> {
        let name = self.name.clone();
        let slice = self
            .allocation
            .mapped_slice_mut()
            .ok_or_else(|| Error::Unsupported(format!("buffer '{name}' is not host-visible")))?;
        let end = offset + bytes.len();
        if end > slice.len() {
            return Err(Error::InvalidParameter(format!("write of {end} bytes past the end of buffer '{name}'")));
        }
        slice[offset..end].copy_from_slice(bytes);
        Ok(())
    }

    /// The contents of a host-visible buffer.
    pub fn read(&self) -> Result<&[u8]> {
        let slice = self
            .allocation
            .mapped_slice()
            .ok_or_else(|| Error::Unsupported(format!("buffer '{}' is not host-visible", self.name)))?;
        Ok(&slice[..self.size as usize])
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        // SAFETY: made on this device by `new`, owned only here; whoever
        // submitted work that uses it has waited for that work.
        unsafe { self.gpu.device.destroy_buffer(self.buffer, None) };
        self.gpu.object_freed();
        self.gpu.free(std::mem::take(&mut self.allocation));
    }
}
