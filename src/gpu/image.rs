//! Images and their views, allocated through gpu-allocator.

use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use gpu_allocator::MemoryLocation;

use super::commands::{ImageBarrier, Use};
use super::format::{full_range, texel_size};
use super::{Gpu, Owned};
use crate::error::{Error, Result, VkResultExt};

/// Describes a 2D image; `name` becomes its Vulkan debug name.
#[derive(Clone, Copy, Debug)]
pub struct ImageDesc<'a> {
    pub name: &'a str,
    pub extent: vk::Extent2D,
    pub format: vk::Format,
    pub usage: vk::ImageUsageFlags,
}

/// An image, its view and its memory; dropping it destroys the view, then
/// the image, then gives the memory back.
pub struct Image {
    pub image: vk::Image,
    /// Null until made.
    pub view: vk::ImageView,
    pub format: vk::Format,
    pub extent: vk::Extent2D,
    pub name: String,
    /// Null until bound.
    allocation: Allocation,
    gpu: Gpu,
}

impl Image {
    /// The barrier that moves this image from one use to the next.
    pub fn barrier(&self, from: Use, to: Use) -> ImageBarrier {
        ImageBarrier { image: self.image, format: self.format, from, to }
    }

    pub fn new(gpu: &Gpu, desc: &ImageDesc) -> Result<Image> {
        if desc.extent.width == 0
            || desc.extent.height == 0
            || desc.extent.width > gpu.info.max_image_dimension_2d
            || desc.extent.height > gpu.info.max_image_dimension_2d
        {
            return Err(Error::InvalidParameter(format!(
                "image '{}' of {}x{} is outside the device's limit of 1..{} per side",
                desc.name, desc.extent.width, desc.extent.height, gpu.info.max_image_dimension_2d
            )));
        }
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(desc.format)
            .extent(vk::Extent3D { width: desc.extent.width, height: desc.extent.height, depth: 1 })
            .mip_levels(1)
            .array_layers(1)
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(desc.usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        let device = &gpu.device;
        gpu.creating("image", desc.name)?;
        // SAFETY: valid create info; destroyed by `Drop`.
        let raw = unsafe { device.create_image(&info, None) }.vk("vkCreateImage")?;
        gpu.object_made();
        // Owned from here on: an error below drops it.
        let mut image = Image {
            image: raw,
            view: vk::ImageView::null(),
            format: desc.format,
            extent: desc.extent,
            name: desc.name.to_string(),
            allocation: Allocation::default(),
            gpu: gpu.clone(),
        };
        // SAFETY: `raw` was just created on this device.
        let requirements = unsafe { device.get_image_memory_requirements(raw) };
        image.allocation = gpu.allocate(&AllocationCreateDesc {
            name: desc.name,
            requirements,
            location: MemoryLocation::GpuOnly,
            linear: false,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        })?;
        let allocation = &image.allocation;
        // SAFETY: memory from the allocator satisfies `requirements`; it
        // stays allocated while bound (`Drop` frees it after the image).
        unsafe { device.bind_image_memory(raw, allocation.memory(), allocation.offset()) }.vk("vkBindImageMemory")?;
        gpu.set_name(raw, desc.name);
        let view_info = vk::ImageViewCreateInfo::default()
            .image(raw)
            .view_type(vk::ImageViewType::TYPE_2D)
            .format(desc.format)
            .subresource_range(full_range(desc.format));
        let view_name = format!("{} view", desc.name);
        gpu.creating("image view", &view_name)?;
        // SAFETY: the image is bound to memory.
        image.view = unsafe { device.create_image_view(&view_info, None) }.vk("vkCreateImageView")?;
        gpu.object_made();
        gpu.set_name(image.view, &view_name);
        Ok(image)
    }

    pub fn byte_size(&self) -> usize {
        self.extent.width as usize * self.extent.height as usize * texel_size(self.format)
    }
}

impl Drop for Image {
    fn drop(&mut self) {
        // SAFETY: made on this device by `new`, owned only here; whoever
        // submitted work that uses them has waited for that work.
        unsafe {
            if self.view != vk::ImageView::null() {
                self.gpu.device.destroy_image_view(self.view, None);
                self.gpu.object_freed();
            }
            self.gpu.device.destroy_image(self.image, None);
        }
        self.gpu.object_freed();
        self.gpu.free(std::mem::take(&mut self.allocation));
    }
}

/// Samplers used by the passes.
pub fn create_sampler(
    gpu: &Gpu,
    name: &str,
    filter: vk::Filter,
    address: vk::SamplerAddressMode,
) -> Result<Owned<vk::Sampler>> {
    let info = vk::SamplerCreateInfo::default()
        .mag_filter(filter)
        .min_filter(filter)
        .mipmap_mode(vk::SamplerMipmapMode::NEAREST)
        .address_mode_u(address)
        .address_mode_v(address)
        .address_mode_w(address)
        .max_lod(0.0);
    // SAFETY: valid create info; the sampler is new.
    unsafe { Owned::create(gpu, name, "vkCreateSampler", |device| device.create_sampler(&info, None)) }
}

/// A sampled RGBA8 (sRGB) texture filled from host pixels through a staging
/// buffer, left in SHADER_READ_ONLY_OPTIMAL.
pub fn upload_rgba8(gpu: &Gpu, name: &str, width: u32, height: u32, pixels: &[u8]) -> Result<Image> {
    let image = Image::new(
        gpu,
        &ImageDesc {
            name,
            extent: vk::Extent2D { width, height },
            format: vk::Format::R8G8B8A8_SRGB,
            usage: vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST,
        },
    )?;
    let mut staging = super::Buffer::new(
        gpu,
        &super::BufferDesc {
            name: &format!("{name} staging"),
            size: pixels.len() as u64,
            usage: vk::BufferUsageFlags::TRANSFER_SRC,
            location: MemoryLocation::CpuToGpu,
        },
    )?;
    staging.write(0, pixels)?;
    super::commands::submit_once(gpu, |cmd| {
        use super::commands::image_barrier;
        let _label = super::labels::Label::begin(gpu, cmd, format_args!("upload: {name}"));
        image_barrier(gpu, cmd, image.barrier(Use::NOTHING, Use::TRANSFER_WRITE));
        let region = super::format::whole_image_copy(vk::Extent2D { width, height });
        // SAFETY: the staging buffer holds width*height RGBA8 texels.
        unsafe {
            gpu.device.cmd_copy_buffer_to_image(
                cmd,
                staging.buffer,
                image.image,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &[region],
            )
        };
        image_barrier(gpu, cmd, image.barrier(Use::TRANSFER_WRITE, Use::FRAGMENT_READ));
        Ok(())
    })?;
    Ok(image)
}
