//! Copies of GPU images back to the host, and their texels as f32.

use ash::vk;
use gpu_allocator::MemoryLocation;

use super::commands::{image_barrier, submit_once, CommandContext, Use};
use super::format::texel_size;
use super::{Buffer, BufferDesc, Gpu, Image};
use crate::error::{Error, Result};

/// Copies `image`, now in `layout`, to the host; the image is left in `layout`.
/// Waits for the copy. Each call makes its own buffer and commands; a
/// `Readback` reuses them, for an image read every frame.
pub fn read_image(gpu: &Gpu, image: &Image, layout: vk::ImageLayout) -> Result<Vec<u8>> {
    read_image_level(gpu, image, layout, 0)
}

/// As `read_image`, of mip level `level`.
pub fn read_image_level(gpu: &Gpu, image: &Image, layout: vk::ImageLayout, level: u32) -> Result<Vec<u8>> {
    if level >= image.mip_levels {
        return Err(Error::InvalidParameter(format!(
            "'{}' has {} mip levels: there is no level {level} to read",
            image.name, image.mip_levels
        )));
    }
    let buffer = readback_buffer(gpu, image)?;
    submit_once(gpu, |cmd| {
        record_copy(gpu, cmd, image, layout, level, &buffer);
        Ok(())
    })?;
    let extent = image.level_extent(level);
    let mut bytes = host_copy(image, &buffer)?;
    bytes.truncate(extent.width as usize * extent.height as usize * texel_size(image.format));
    Ok(bytes)
}

/// A buffer and commands kept for reading one image back again and again
/// (the colour of every frame of an animation), so that a long run makes
/// no object per frame.
pub struct Readback {
    buffer: Buffer,
    commands: CommandContext,
}

impl Readback {
    pub fn new(gpu: &Gpu, image: &Image) -> Result<Readback> {
        Ok(Readback {
            buffer: readback_buffer(gpu, image)?,
            commands: CommandContext::new(gpu, &format!("{} readback commands", image.name))?,
        })
    }

    /// As `read_image`, for the image this was made for.
    pub fn read(&self, gpu: &Gpu, image: &Image, layout: vk::ImageLayout) -> Result<Vec<u8>> {
        let cmd = self.commands.begin(gpu)?;
        record_copy(gpu, cmd, image, layout, 0, &self.buffer);
        self.commands.submit_and_wait(gpu)?;
        host_copy(image, &self.buffer)
    }
}

fn readback_buffer(gpu: &Gpu, image: &Image) -> Result<Buffer> {
    let size = image.byte_size();
    if size == 0 {
        return Err(Error::Unsupported(format!("readback of '{}' in format {:?}", image.name, image.format)));
    }
    Buffer::new(
        gpu,
        &BufferDesc {
            name: &format!("{} readback", image.name),
            size: size as u64,
            usage: vk::BufferUsageFlags::TRANSFER_DST,
            location: MemoryLocation::GpuToCpu,
        },
    )
}

/// Records the copy of `image`'s mip level `level` (every level in
/// `layout`, and left in it) into `buffer`.
fn record_copy(gpu: &Gpu, cmd: vk::CommandBuffer, image: &Image, layout: vk::ImageLayout, level: u32, buffer: &Buffer) {
    let _label = super::labels::Label::begin(gpu, cmd, format_args!("readback: {}", image.name));
    // Whatever wrote the image last (a render pass, a compute dispatch)
    // finished in an earlier submission; make its writes visible to the copy.
    image_barrier(
        gpu,
        cmd,
        image.barrier(
            Use::new(layout, vk::PipelineStageFlags::ALL_COMMANDS, vk::AccessFlags::MEMORY_WRITE),
            Use::TRANSFER_READ,
        ),
    );
    let mut region = super::format::whole_image_copy(image.level_extent(level));
    region.image_subresource.mip_level = level;
    // SAFETY: the buffer holds the whole image.
    unsafe {
        gpu.device.cmd_copy_image_to_buffer(
            cmd,
            image.image,
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            buffer.buffer,
            &[region],
        )
    };
    image_barrier(
        gpu,
        cmd,
        image.barrier(
            Use::new(vk::ImageLayout::TRANSFER_SRC_OPTIMAL, vk::PipelineStageFlags::TRANSFER, vk::AccessFlags::empty()),
            Use::new(layout, vk::PipelineStageFlags::ALL_COMMANDS, vk::AccessFlags::empty()),
        ),
    );
}

/// The buffer's bytes, copied to host memory that is checked for first.
fn host_copy(image: &Image, buffer: &Buffer) -> Result<Vec<u8>> {
    let bytes = buffer.read()?;
    let mut copy = Vec::new();
    copy.try_reserve_exact(bytes.len()).map_err(|_| host_memory(&image.name, bytes.len()))?;
    copy.extend_from_slice(bytes);
    Ok(copy)
}

/// An image read back as RGBA f32 texels, row by row from the top.
/// The error for a readback the host has no memory for.
fn host_memory(name: &str, bytes: usize) -> Error {
    Error::InvalidParameter(format!(
        "reading '{name}' back needs {:.1} GiB of host memory, which could not be had",
        bytes as f64 / (1u64 << 30) as f64
    ))
}

#[derive(Clone, Debug)]
pub struct FloatImage {
    pub name: String,
    pub width: u32,
    pub height: u32,
    pub texels: Vec<[f32; 4]>,
}

impl FloatImage {
    /// The rgb of every texel, row by row from the top.
    pub fn rgb(&self) -> Vec<glam::Vec3> {
        self.texels.iter().map(|t| glam::Vec3::new(t[0], t[1], t[2])).collect()
    }

    pub fn from_bytes(name: &str, width: u32, height: u32, format: vk::Format, bytes: &[u8]) -> Result<FloatImage> {
        let n = width as usize * height as usize;
        let stride = texel_size(format);
        if stride == 0 || bytes.len() < n * stride {
            return Err(Error::Unsupported(format!("cannot decode '{name}' in format {format:?}")));
        }
        let mut texels = Vec::new();
        texels.try_reserve_exact(n).map_err(|_| host_memory(name, n * 16))?;
        texels.extend((0..n).map(|i| {
            let t = &bytes[i * stride..(i + 1) * stride];
            let f32_at = |k: usize| f32::from_le_bytes([t[4 * k], t[4 * k + 1], t[4 * k + 2], t[4 * k + 3]]);
            let f16_at = |k: usize| half::f16::from_le_bytes([t[2 * k], t[2 * k + 1]]).to_f32();
            match format {
                vk::Format::R32G32B32A32_SFLOAT => [f32_at(0), f32_at(1), f32_at(2), f32_at(3)],
                vk::Format::R16G16B16A16_SFLOAT => [f16_at(0), f16_at(1), f16_at(2), f16_at(3)],
                vk::Format::R32_SFLOAT => [f32_at(0), 0.0, 0.0, 1.0],
                _ => [0.0; 4],
            }
        }));
        Ok(FloatImage { name: name.to_string(), width, height, texels })
    }

    pub fn at(&self, x: u32, y: u32) -> [f32; 4] {
        self.texels[(y * self.width + x) as usize]
    }

    /// Bilinear read at uv (texel centres at (i + 0.5) / size), repeating
    /// or clamping at the edges, as the GPU's linear sampler reads it.
    pub fn bilinear(&self, uv: glam::Vec2, repeat: bool) -> glam::Vec4 {
        let (w, h) = (self.width as i64, self.height as i64);
        let x = uv.x as f64 * w as f64 - 0.5;
        let y = uv.y as f64 * h as f64 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = ((x - x0) as f32, (y - y0) as f32);
        let texel = |i: i64, j: i64| {
            let (i, j) =
                if repeat { (i.rem_euclid(w), j.rem_euclid(h)) } else { (i.clamp(0, w - 1), j.clamp(0, h - 1)) };
            glam::Vec4::from(self.at(i as u32, j as u32))
        };
        let (i, j) = (x0 as i64, y0 as i64);
        let top = texel(i, j).lerp(texel(i + 1, j), fx);
        let bottom = texel(i, j + 1).lerp(texel(i + 1, j + 1), fx);
        top.lerp(bottom, fy)
    }

    /// Nearest read at uv, clamped, as a nearest sampler reads it.
    pub fn nearest(&self, uv: glam::Vec2) -> glam::Vec4 {
        let i = ((uv.x * self.width as f32).floor() as i64).clamp(0, self.width as i64 - 1);
        let j = ((uv.y * self.height as f32).floor() as i64).clamp(0, self.height as i64 - 1);
        glam::Vec4::from(self.at(i as u32, j as u32))
    }

    /// How many texel components are NaN or infinite.
    pub fn non_finite_count(&self) -> usize {
        self.texels.iter().flatten().filter(|v| !v.is_finite()).count()
    }

    /// Fails if any texel is NaN or infinite.
    pub fn check_finite(&self) -> Result<()> {
        match self.non_finite_count() {
            0 => Ok(()),
            count => Err(Error::NonFinite { what: self.name.clone(), count }),
        }
    }
}

/// Reads an image back as f32 texels.
pub fn read_float_image(gpu: &Gpu, image: &Image, layout: vk::ImageLayout) -> Result<FloatImage> {
    read_float_image_level(gpu, image, layout, 0)
}

/// As `read_float_image`, of mip level `level` (named for it beyond 0).
pub fn read_float_image_level(gpu: &Gpu, image: &Image, layout: vk::ImageLayout, level: u32) -> Result<FloatImage> {
    let bytes = read_image_level(gpu, image, layout, level)?;
    let extent = image.level_extent(level);
    let name = if level == 0 { image.name.clone() } else { format!("{} level {level}", image.name) };
    FloatImage::from_bytes(&name, extent.width, extent.height, image.format, &bytes)
}
