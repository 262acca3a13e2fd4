//! A window's surface and swapchain, and putting a rendered image on it.
//! The renderer draws into its own float targets as it does headless; after
//! each frame, `Presenter::encode` turns the finished colour target (or a
//! rectangle of it: two methods side by side are two rectangles) into 8-bit
//! sRGB exactly as the PNG output does, and `Presenter::present` blits that
//! into a swapchain image and presents it.

use ash::vk;
use raw_window_handle::{RawDisplayHandle, RawWindowHandle};

use waterline::error::{Error, Result, VkResultExt};
use waterline::gpu::commands::{image_barrier, submit_once, CommandContext, ImageBarrier, Use};
use waterline::gpu::descriptors::Resource;
use waterline::gpu::{Buffer, BufferDesc, Gpu, Image, ImageDesc, Owned};
use waterline::renderer::ColourSource;

/// How frames are paced.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PresentMode {
    /// Wait for the display's vertical blank (always available).
    Fifo,
    /// Replace the queued image, without tearing, where the device offers it
    /// (otherwise FIFO).
    Mailbox,
}

/// The barrier that moves `source`'s image from one use to another.
fn source_barrier(source: &ColourSource, from: Use, to: Use) -> ImageBarrier {
    ImageBarrier { image: source.image, format: source.format, from, to }
}

/// What `present` did.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Presented {
    /// Shown; `Some` with its pixels (RGB, 8-bit sRGB, rows top down) when asked for.
    Shown(Option<image::RgbImage>),
    /// The swapchain no longer matches the window: it was rebuilt, and
    /// nothing was shown this time.
    Rebuilt,
}

/// The surface, its swapchain, and what a present needs.
/// Fields are declared in the order they are destroyed.
pub struct Presenter {
    /// What `encode` made of the renderer's frames, what `present` shows.
    encoded: Option<Image>,
    /// Whether `encoded` was written since it was made (its layout is GENERAL).
    encoded_ready: bool,
    encode_pipeline: Owned<vk::Pipeline>,
    encode_layout: Owned<vk::PipelineLayout>,
    encode_set: vk::DescriptorSet,
    _encode_pool: Owned<vk::DescriptorPool>,
    _encode_set_layout: Owned<vk::DescriptorSetLayout>,
    sampler: Owned<vk::Sampler>,
    commands: CommandContext,
    acquired: Owned<vk::Semaphore>,
    /// One per swapchain image: a semaphore a present waits on may be used
    /// again only once that image is acquired again.
    blitted: Vec<Owned<vk::Semaphore>>,
    swapchain_loader: ash::khr::swapchain::Device,
    swapchain: vk::SwapchainKHR,
    images: Vec<vk::Image>,
    pub extent: vk::Extent2D,
    pub format: vk::Format,
    pub present_mode: vk::PresentModeKHR,
    wanted_mode: PresentMode,
    surface_loader: ash::khr::surface::Instance,
    surface: vk::SurfaceKHR,
    gpu: Gpu,
}

impl Presenter {
    /// A surface for the window and a swapchain of `size` (the window's
    /// inner size in pixels).
    ///
    /// # Safety
    ///
    /// The handles are a live window's, and the window outlives the presenter.
    pub unsafe fn new(
        gpu: &Gpu,
        display: RawDisplayHandle,
        window: RawWindowHandle,
        size: [u32; 2],
        wanted_mode: PresentMode,
    ) -> Result<Presenter> {
        // SAFETY: the caller's promise on the handles; the instance has the
        // surface extensions (`GpuOptions::surface_extensions`).
        let surface = unsafe { ash_window::create_surface(&gpu.entry, &gpu.instance, display, window, None) }
            .vk("vkCreateSurfaceKHR")?;
        let surface_loader = ash::khr::surface::Instance::new(&gpu.entry, &gpu.instance);
        // SAFETY: the surface was made on this instance.
        let supported = unsafe {
            surface_loader.get_physical_device_surface_support(gpu.physical_device, gpu.queue_family, surface)
        };
        if supported != Ok(true) {
            // SAFETY: nothing uses the surface yet.
            unsafe { surface_loader.destroy_surface(surface, None) };
            return Err(Error::Unsupported(format!("device '{}' cannot present to this window", gpu.info.name)));
        }
        let swapchain_loader = ash::khr::swapchain::Device::new(&gpu.instance, &gpu.device);
        let commands = CommandContext::new(gpu, "present commands");
        let commands = commands.map_err(Error::from);
        let acquired = commands.as_ref().ok().map(|_| semaphore(gpu, "image acquired"));
        let (commands, acquired) = match (commands, acquired) {
            (Ok(c), Some(Ok(a))) => (c, a),
            (Err(e), _) | (_, Some(Err(e))) => {
                // SAFETY: nothing uses the surface yet.
                unsafe { surface_loader.destroy_surface(surface, None) };
                return Err(e);
            }
            (Ok(_), None) => unreachable!("a semaphore is made once the commands are"),
        };
        let made = encode_pass(gpu);
        let (encode_pipeline, encode_layout, encode_set, encode_pool, encode_set_layout, sampler) = match made {
            Ok(parts) => parts,
            Err(e) => {
                // SAFETY: nothing uses the surface yet.
                unsafe { surface_loader.destroy_surface(surface, None) };
                return Err(e);
            }
        };
        let mut presenter = Presenter {
            encoded: None,
            encoded_ready: false,
            encode_pipeline,
            encode_layout,
            encode_set,
            _encode_pool: encode_pool,
            _encode_set_layout: encode_set_layout,
            sampler,
            commands,
            acquired,
            blitted: Vec::new(),
            swapchain_loader,
            swapchain: vk::SwapchainKHR::null(),
            images: Vec::new(),
            extent: vk::Extent2D { width: size[0], height: size[1] },
            format: vk::Format::UNDEFINED,
            present_mode: vk::PresentModeKHR::FIFO,
            wanted_mode,
            surface_loader,
            surface,
            gpu: gpu.clone(),
        };
        presenter.rebuild(size)?;
        Ok(presenter)
    }

    /// Makes the swapchain anew for a window of `size` (after a resize, or
    /// when the old one is out of date).
    pub fn rebuild(&mut self, size: [u32; 2]) -> Result<()> {
        let gpu = &self.gpu;
        // SAFETY: waits for all work, so that no image of the old swapchain is in use.
        unsafe { gpu.device.device_wait_idle() }.vk("vkDeviceWaitIdle")?;
        // SAFETY: queries on this instance's surface.
        let (capabilities, formats, modes) = unsafe {
            (
                self.surface_loader
                    .get_physical_device_surface_capabilities(gpu.physical_device, self.surface)
                    .vk("vkGetPhysicalDeviceSurfaceCapabilitiesKHR")?,
                self.surface_loader
                    .get_physical_device_surface_formats(gpu.physical_device, self.surface)
                    .vk("vkGetPhysicalDeviceSurfaceFormatsKHR")?,
                self.surface_loader
                    .get_physical_device_surface_present_modes(gpu.physical_device, self.surface)
                    .vk("vkGetPhysicalDeviceSurfacePresentModesKHR")?,
            )
        };
        // 8-bit UNORM on an sRGB display: `encode` has written the sRGB
        // levels, which the blit copies unchanged.
        let format = formats
            .iter()
            .find(|f| {
                matches!(f.format, vk::Format::B8G8R8A8_UNORM | vk::Format::R8G8B8A8_UNORM)
                    && f.color_space == vk::ColorSpaceKHR::SRGB_NONLINEAR
            })
            .copied()
            .ok_or_else(|| Error::Unsupported("the window's surface offers no 8-bit UNORM format".into()))?;
        let usage = vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::TRANSFER_SRC;
        if !capabilities.supported_usage_flags.contains(usage) {
            return Err(Error::Unsupported("the window's swapchain images cannot be blitted to and read".into()));
        }
        let extent = if capabilities.current_extent.width != u32::MAX {
            capabilities.current_extent
        } else {
            vk::Extent2D {
                width: size[0].clamp(capabilities.min_image_extent.width, capabilities.max_image_extent.width),
                height: size[1].clamp(capabilities.min_image_extent.height, capabilities.max_image_extent.height),
            }
        };
        let present_mode = if self.wanted_mode == PresentMode::Mailbox && modes.contains(&vk::PresentModeKHR::MAILBOX) {
            vk::PresentModeKHR::MAILBOX
        } else {
            vk::PresentModeKHR::FIFO
        };
        let mut count = capabilities.min_image_count + 1;
        if capabilities.max_image_count > 0 {
            count = count.min(capabilities.max_image_count);
        }
        let old = self.swapchain;
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(self.surface)
            .min_image_count(count)
            .image_format(format.format)
            .image_color_space(format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(usage)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(capabilities.current_transform)
            .composite_alpha(vk::CompositeAlphaFlagsKHR::OPAQUE)
            .present_mode(present_mode)
            .clipped(true)
            .old_swapchain(old);
        // SAFETY: valid create info; the old swapchain is retired by it and destroyed below.
        let swapchain = unsafe { self.swapchain_loader.create_swapchain(&info, None) }.vk("vkCreateSwapchainKHR")?;
        if old != vk::SwapchainKHR::null() {
            // SAFETY: the device is idle: nothing uses the old swapchain.
            unsafe { self.swapchain_loader.destroy_swapchain(old, None) };
        }
        self.swapchain = swapchain;
        gpu.set_name(swapchain, "window swapchain");
        // SAFETY: the swapchain was just made.
        self.images = unsafe { self.swapchain_loader.get_swapchain_images(swapchain) }.vk("vkGetSwapchainImagesKHR")?;
        for (i, &image) in self.images.iter().enumerate() {
            gpu.set_name(image, &format!("swapchain image {i}"));
        }
        self.blitted = (0..self.images.len())
            .map(|i| semaphore(gpu, &format!("swapchain image {i} blitted")))
            .collect::<Result<_>>()?;
        self.extent = extent;
        self.format = format.format;
        self.present_mode = present_mode;
        Ok(())
    }

    /// Acquires an image, blits what `encode` made into it (clearing what it
    /// leaves uncovered to black), presents it, and waits for the blit. With
    /// `capture`, also reads the image back as shown. An out-of-date or
    /// suboptimal swapchain is rebuilt for a window of `size`.
    pub fn present(&mut self, size: [u32; 2], capture: bool) -> Result<Presented> {
        let gpu = self.gpu.clone();
        // SAFETY: the semaphore is unsignalled: the last submission that
        // waited on it has finished (its fence was waited for).
        let acquired = unsafe {
            self.swapchain_loader.acquire_next_image(self.swapchain, u64::MAX, *self.acquired, vk::Fence::null())
        };
        let index = match acquired {
            Ok((index, _suboptimal)) => index,
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => {
                self.rebuild(size)?;
                return Ok(Presented::Rebuilt);
            }
            Err(e) => return Err(Error::vulkan("vkAcquireNextImageKHR", e)),
        };
        let image = self.images[index as usize];
        let readback = if capture {
            Some(Buffer::new(
                &gpu,
                &BufferDesc {
                    name: "screenshot readback",
                    size: self.extent.width as u64 * self.extent.height as u64 * 4,
                    usage: vk::BufferUsageFlags::TRANSFER_DST,
                    location: gpu_allocator::MemoryLocation::GpuToCpu,
                },
            )?)
        } else {
            None
        };
        let cmd = self.commands.begin(&gpu)?;
        waterline::gpu::commands::label(&gpu, cmd, "window: present", || self.record(cmd, image, readback.as_ref()));
        gpu.submitting()?;
        gpu.labels_closed(cmd);
        let waits = [*self.acquired];
        let stages = [vk::PipelineStageFlags::TRANSFER];
        let signals = [*self.blitted[index as usize]];
        let cmds = [*self.commands.cmd];
        let submit = [vk::SubmitInfo::default()
            .wait_semaphores(&waits)
            .wait_dst_stage_mask(&stages)
            .command_buffers(&cmds)
            .signal_semaphores(&signals)];
        // SAFETY: the command buffer was recorded above; the fence is unsignalled.
        unsafe {
            gpu.device.end_command_buffer(cmd).vk("vkEndCommandBuffer")?;
            gpu.device.queue_submit(gpu.queue, &submit, *self.commands.fence).vk("vkQueueSubmit")?;
        }
        let swapchains = [self.swapchain];
        let indices = [index];
        let present =
            vk::PresentInfoKHR::default().wait_semaphores(&signals).swapchains(&swapchains).image_indices(&indices);
        // SAFETY: the image was acquired and its blit submitted, signalling `signals`.
        let presented = unsafe { self.swapchain_loader.queue_present(gpu.queue, &present) };
        self.commands.wait(&gpu)?;
        let shown = readback.map(|buffer| self.pixels(&buffer)).transpose()?;
        match presented {
            Ok(false) => Ok(Presented::Shown(shown)),
            Ok(true) | Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => {
                // Suboptimal or out of date: shown (or not), and rebuilt for the next frame.
                self.rebuild(size)?;
                Ok(Presented::Shown(shown))
            }
            Err(e) => Err(Error::vulkan("vkQueuePresentKHR", e)),
        }
    }

    fn record(&self, cmd: vk::CommandBuffer, image: vk::Image, readback: Option<&Buffer>) {
        let gpu = &self.gpu;
        image_barrier(
            gpu,
            cmd,
            ImageBarrier {
                image,
                format: self.format,
                from: Use::new(vk::ImageLayout::UNDEFINED, vk::PipelineStageFlags::TRANSFER, vk::AccessFlags::empty()),
                to: Use::TRANSFER_WRITE,
            },
        );
        let range = waterline::gpu::format::full_range(self.format);
        // SAFETY: recording into this presenter's command buffer; the image is in TRANSFER_DST.
        unsafe {
            gpu.device.cmd_clear_color_image(
                cmd,
                image,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &vk::ClearColorValue { float32: [0.0, 0.0, 0.0, 1.0] },
                &[range],
            )
        };
        image_barrier(
            gpu,
            cmd,
            ImageBarrier { image, format: self.format, from: Use::TRANSFER_WRITE, to: Use::TRANSFER_WRITE },
        );
        let layers = waterline::gpu::format::COLOUR_LAYER;
        if let Some(encoded) = self.encoded.as_ref().filter(|_| self.encoded_ready) {
            // `encode` finished in an earlier submission the host waited for;
            // make its writes visible to the blit.
            image_barrier(
                gpu,
                cmd,
                encoded.barrier(
                    Use::COMPUTE_WRITE,
                    Use::new(
                        vk::ImageLayout::GENERAL,
                        vk::PipelineStageFlags::TRANSFER,
                        vk::AccessFlags::TRANSFER_READ,
                    ),
                ),
            );
            let (w, h) = (encoded.extent.width.min(self.extent.width), encoded.extent.height.min(self.extent.height));
            let corner = vk::Offset3D { x: w as i32, y: h as i32, z: 1 };
            let blit = vk::ImageBlit {
                src_subresource: layers,
                src_offsets: [vk::Offset3D::default(), corner],
                dst_subresource: layers,
                dst_offsets: [vk::Offset3D::default(), corner],
            };
            // SAFETY: both images are in the layouts named; the region lies within both.
            unsafe {
                gpu.device.cmd_blit_image(
                    cmd,
                    encoded.image,
                    vk::ImageLayout::GENERAL,
                    image,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    &[blit],
                    vk::Filter::NEAREST,
                )
            };
        }
        let mut layout = vk::ImageLayout::TRANSFER_DST_OPTIMAL;
        if let Some(buffer) = readback {
            image_barrier(
                gpu,
                cmd,
                ImageBarrier {
                    image,
                    format: self.format,
                    from: Use::new(layout, vk::PipelineStageFlags::TRANSFER, vk::AccessFlags::TRANSFER_WRITE),
                    to: Use::TRANSFER_READ,
                },
            );
            layout = vk::ImageLayout::TRANSFER_SRC_OPTIMAL;
            let region = vk::BufferImageCopy::default().image_subresource(layers).image_extent(vk::Extent3D {
                width: self.extent.width,
                height: self.extent.height,
                depth: 1,
            });
            // SAFETY: the buffer holds the whole image at 4 bytes a texel.
            unsafe { gpu.device.cmd_copy_image_to_buffer(cmd, image, layout, buffer.buffer, &[region]) };
        }
        image_barrier(
            gpu,
            cmd,
            ImageBarrier {
                image,
                format: self.format,
                from: Use::new(
                    layout,
                    vk::PipelineStageFlags::TRANSFER,
                    vk::AccessFlags::TRANSFER_WRITE | vk::AccessFlags::TRANSFER_READ,
                ),
                to: Use::new(
                    vk::ImageLayout::PRESENT_SRC_KHR,
                    vk::PipelineStageFlags::BOTTOM_OF_PIPE,
                    vk::AccessFlags::empty(),
                ),
            },
        );
    }

    /// Encodes `source.rect` of a finished frame to 8-bit sRGB through
    /// `picture`'s exposure and tone mapping, into the same rectangle of
    /// what the next `present` shows (an image of the frame's size, made
    /// anew when the size changes), and waits for it.
    pub fn encode(&mut self, source: &ColourSource, picture: &waterline::picture::Picture) -> Result<()> {
        let gpu = self.gpu.clone();
        if self.encoded.as_ref().is_none_or(|e| e.extent != source.extent) {
            self.encoded = None;
            self.encoded_ready = false;
            self.encoded = Some(Image::new(
                &gpu,
                &ImageDesc {
                    name: "window picture",
                    extent: source.extent,
                    format: vk::Format::R8G8B8A8_UNORM,
                    usage: vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC,
                },
            )?);
        }
        let encoded = self.encoded.as_ref().expect("made above");
        waterline::gpu::descriptors::write(
            &gpu,
            self.encode_set,
            &[
                (0, Resource::Sampled(source.view, *self.sampler, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL)),
                (1, Resource::Storage(encoded.view)),
            ],
        );
        let (image, format) = (encoded.image, encoded.format);
        let first = !self.encoded_ready;
        let [x, y, w, h] = source.rect;
        let push = EncodePush {
            rect: [x as i32, y as i32, w as i32, h as i32],
            picture: [picture.scale(), picture.tone_mapping.index() as f32, 0.0, 0.0],
        };
        submit_once(&gpu, |cmd| {
            let _label = waterline::gpu::labels::Label::begin(&gpu, cmd, "window: sRGB encode");
            // The frame finished in a submission the host waited for.
            image_barrier(
                &gpu,
                cmd,
                source_barrier(
                    source,
                    Use::new(source.layout, vk::PipelineStageFlags::ALL_COMMANDS, vk::AccessFlags::MEMORY_WRITE),
                    Use::new(
                        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                        vk::PipelineStageFlags::COMPUTE_SHADER,
                        vk::AccessFlags::SHADER_READ,
                    ),
                ),
            );
            // The last present's blit read it (and was waited for).
            image_barrier(
                &gpu,
                cmd,
                ImageBarrier {
                    image,
                    format,
                    from: Use::new(
                        if first { vk::ImageLayout::UNDEFINED } else { vk::ImageLayout::GENERAL },
                        vk::PipelineStageFlags::TRANSFER,
                        vk::AccessFlags::TRANSFER_READ,
                    ),
                    to: Use::COMPUTE_WRITE,
                },
            );
            let groups = [w.div_ceil(8), h.div_ceil(8), 1];
            waterline::gpu::pipeline::dispatch(
                &gpu,
                cmd,
                *self.encode_pipeline,
                *self.encode_layout,
                self.encode_set,
                bytemuck::bytes_of(&push),
                groups,
            );
            // Back to where the renderer leaves it, for its readbacks.
            image_barrier(
                &gpu,
                cmd,
                source_barrier(
                    source,
                    Use::new(
                        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                        vk::PipelineStageFlags::COMPUTE_SHADER,
                        vk::AccessFlags::SHADER_READ,
                    ),
                    Use::new(source.layout, vk::PipelineStageFlags::TRANSFER, vk::AccessFlags::TRANSFER_READ),
                ),
            );
            Ok(())
        })?;
        self.encoded_ready = true;
        Ok(())
    }

    /// The read-back swapchain image as RGB.
    fn pixels(&self, buffer: &Buffer) -> Result<image::RgbImage> {
        let bytes = buffer.read()?;
        let bgra = self.format == vk::Format::B8G8R8A8_UNORM;
        let rgb: Vec<u8> =
            bytes.chunks_exact(4).flat_map(|t| if bgra { [t[2], t[1], t[0]] } else { [t[0], t[1], t[2]] }).collect();
        image::RgbImage::from_raw(self.extent.width, self.extent.height, rgb)
            .ok_or_else(|| Error::Unsupported("a screenshot of the wrong size".into()))
    }
}

impl Drop for Presenter {
    fn drop(&mut self) {
        // SAFETY: waits for the device, then destroys what this presenter
        // made, swapchain before surface; the semaphores and the command
        // buffer drop after (they are fields, and the device is idle).
        unsafe {
            let _ = self.gpu.device.device_wait_idle();
            if self.swapchain != vk::SwapchainKHR::null() {
                self.swapchain_loader.destroy_swapchain(self.swapchain, None);
            }
            self.surface_loader.destroy_surface(self.surface, None);
        }
    }
}

/// `Encode`, present_encode.comp's push constants: the rectangle, then the
/// exposure's multiplier and the tone mapping's index.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct EncodePush {
    rect: [i32; 4],
    picture: [f32; 4],
}

/// The encode pass's pipeline, its layout, one descriptor set with its pool
/// and layout, and the sampler it reads the frame through.
#[allow(clippy::type_complexity)]
fn encode_pass(
    gpu: &Gpu,
) -> Result<(
    Owned<vk::Pipeline>,
    Owned<vk::PipelineLayout>,
    vk::DescriptorSet,
    Owned<vk::DescriptorPool>,
    Owned<vk::DescriptorSetLayout>,
    Owned<vk::Sampler>,
)> {
    let stage = vk::ShaderStageFlags::COMPUTE;
    let bindings =
        [(0, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, stage), (1, vk::DescriptorType::STORAGE_IMAGE, stage)];
    let set_layout = waterline::gpu::descriptors::set_layout(gpu, "window picture set layout", &bindings)?;
    let pool = waterline::gpu::descriptors::pool(gpu, "window picture descriptor pool", 1, &bindings)?;
    let set = waterline::gpu::descriptors::allocate(gpu, *pool, *set_layout, "window picture set")?;
    let layout = waterline::gpu::pipeline::pipeline_layout(
        gpu,
        "window picture layout",
        &[*set_layout],
        std::mem::size_of::<EncodePush>() as u32,
        stage,
    )?;
    let pipeline = waterline::gpu::pipeline::compute_pipeline(
        gpu,
        "window picture pipeline",
        waterline::passes::shared::shader("present_encode.comp")?,
        *layout,
    )?;
    let sampler = waterline::gpu::image::create_sampler(
        gpu,
        "window picture sampler",
        vk::Filter::NEAREST,
        vk::SamplerAddressMode::CLAMP_TO_EDGE,
    )?;
    Ok((pipeline, layout, set, pool, set_layout, sampler))
}

fn semaphore(gpu: &Gpu, name: &str) -> Result<Owned<vk::Semaphore>> {
    // SAFETY: valid create info; the semaphore is new.
    unsafe {
        Ok(Owned::create(gpu, name, "vkCreateSemaphore", |device| {
            device.create_semaphore(&vk::SemaphoreCreateInfo::default(), None)
        })?)
    }
}
