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
    /// The extent of level 0.
    pub extent: vk::Extent2D,
    /// Mip levels, 1 but for `Image::with_mips`'s.
    pub mip_levels: u32,
    /// A view of level 0 alone, for writing it as a storage image; the
    /// same as `view` for a single-level image, and not destroyed twice.
    pub level_zero_view: vk::ImageView,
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
        Image::with_mips(gpu, desc, 1)
    }

    /// The levels of a full mip chain of `extent`, down to 1x1.
    pub fn full_chain(extent: vk::Extent2D) -> u32 {
        32 - extent.width.max(extent.height).max(1).leading_zeros()
    }

    /// An image of `levels` mip levels (1 to `full_chain`); `view` sees
    /// every level, `level_zero_view` the first alone.
    pub fn with_mips(gpu: &Gpu, desc: &ImageDesc, levels: u32) -> Result<Image> {
        if levels == 0 || levels > Image::full_chain(desc.extent) {
            return Err(Error::InvalidParameter(format!(
                "image '{}' of {}x{} cannot have {levels} mip levels",
                desc.name, desc.extent.width, desc.extent.height
            )));
        }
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
            .mip_levels(levels)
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
            mip_levels: levels,
            level_zero_view: vk::ImageView::null(),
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
        image.level_zero_view = image.view;
        if levels > 1 {
            let mut range = full_range(desc.format);
            range.level_count = 1;
            let view_info = view_info.subresource_range(range);
            let view_name = format!("{} level 0 view", desc.name);
            gpu.creating("image view", &view_name)?;
            // Set to null first: `Drop` destroys it only when it differs from `view`.
            image.level_zero_view = vk::ImageView::null();
            // SAFETY: the image is bound to memory.
            image.level_zero_view = unsafe { device.create_image_view(&view_info, None) }.vk("vkCreateImageView")?;
            gpu.object_made();
            gpu.set_name(image.level_zero_view, &view_name);
        }
        Ok(image)
    }

    pub fn byte_size(&self) -> usize {
        self.extent.width as usize * self.extent.height as usize * texel_size(self.format)
    }

    /// The extent of mip level `level`.
    pub fn level_extent(&self, level: u32) -> vk::Extent2D {
        vk::Extent2D { width: (self.extent.width >> level).max(1), height: (self.extent.height >> level).max(1) }
    }
}

impl Drop for Image {
    fn drop(&mut self) {
        // SAFETY: made on this device by `new`, owned only here; whoever
        // submitted work that uses them has waited for that work.
        unsafe {
            if self.level_zero_view != self.view && self.level_zero_view != vk::ImageView::null() {
                self.gpu.device.destroy_image_view(self.level_zero_view, None);
                self.gpu.object_freed();
            }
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

/// A linear sampler that filters between the levels of a mip chain
/// (trilinear), for the maps that have one; with `anisotropy` above 1 (at
/// most the device's `max_anisotropy`), anisotropic.
pub fn create_mip_sampler(
    gpu: &Gpu,
    name: &str,
    address: vk::SamplerAddressMode,
    anisotropy: f32,
) -> Result<Owned<vk::Sampler>> {
    let anisotropy = anisotropy.clamp(1.0, gpu.info.max_anisotropy);
    let info = vk::SamplerCreateInfo::default()
        .anisotropy_enable(anisotropy > 1.0)
        .max_anisotropy(anisotropy)
        .mag_filter(vk::Filter::LINEAR)
        .min_filter(vk::Filter::LINEAR)
        .mipmap_mode(vk::SamplerMipmapMode::LINEAR)
        .address_mode_u(address)
        .address_mode_v(address)
        .address_mode_w(address)
        .max_lod(vk::LOD_CLAMP_NONE);
    // SAFETY: valid create info; the sampler is new.
    unsafe { Owned::create(gpu, name, "vkCreateSampler", |device| device.create_sampler(&info, None)) }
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
