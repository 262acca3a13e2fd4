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

pub struct Buffer {
    pub buffer: vk::Buffer,
    pub size: u64,
    pub name: String,
    allocation: Allocation,
}

impl Buffer {
    pub fn new(gpu: &Gpu, desc: &BufferDesc) -> Result<Buffer> {
        let info = vk::BufferCreateInfo::default()
            .size(desc.size.max(4))
            .usage(desc.usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: valid create info; destroyed in `destroy`.
        let buffer = unsafe { gpu.device.create_buffer(&info, None) }.vk("vkCreateBuffer")?;
        // SAFETY: the buffer was just created on this device.
        let requirements = unsafe { gpu.device.get_buffer_memory_requirements(buffer) };
        let allocation = gpu
            .allocator
            .lock()
            .map_err(|_| Error::Unsupported("allocator lock poisoned".into()))?
            .allocate(&AllocationCreateDesc {
                name: desc.name,
                requirements,
                location: desc.location,
                linear: true,
                allocation_scheme: AllocationScheme::GpuAllocatorManaged,
            })
            .map_err(|source| Error::Allocation { name: desc.name.into(), source });
        let allocation = match allocation {
            Ok(a) => a,
            Err(e) => {
                // SAFETY: unbound buffer, not in use.
                unsafe { gpu.device.destroy_buffer(buffer, None) };
                return Err(e);
            }
        };
        // SAFETY: memory from the allocator satisfies `requirements`.
        unsafe { gpu.device.bind_buffer_memory(buffer, allocation.memory(), allocation.offset()) }
            .vk("vkBindBufferMemory")?;
        gpu.set_name(buffer, desc.name);
        Ok(Buffer { buffer, size: desc.size, name: desc.name.to_string(), allocation })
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
        let result = super::commands::submit_once(gpu, |cmd| {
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
        });
        staging.destroy(gpu);
        result?;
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

    pub fn destroy(self, gpu: &Gpu) {
        // SAFETY: the caller guarantees the GPU no longer uses the buffer.
        unsafe { gpu.device.destroy_buffer(self.buffer, None) };
        if let Ok(mut allocator) = gpu.allocator.lock() {
            let _ = allocator.free(self.allocation);
        }
    }
}
