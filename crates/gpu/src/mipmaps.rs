//! A mip chain made on the GPU: each level from the one above by a linear
//! blit at half the size (rounded down). Where a side is even, a blit's
//! linear filter at a texel centre of the half-size level reads the four
//! texels around it with equal weights: the 2x2 box average (the slope
//! moments' 256 x 256). Where it is odd (a reflection map's), the texels
//! are resampled with bilinear weights and the last row or column weighs
//! less.

use ash::vk;

use super::commands::{image_level_barrier, Use};
use super::format::COLOUR_LAYER;
use super::{Gpu, Image};

/// Records the levels 1.. of `image` from its level 0, which `level_zero`
/// last wrote (its contents are kept); the levels below are discarded and
/// remade, once the stages of `readers` (an earlier frame's) are done with
/// them. Every level is left for `then`.
pub fn record_mip_chain(
    gpu: &Gpu,
    cmd: vk::CommandBuffer,
    image: &Image,
    level_zero: Use,
    readers: vk::PipelineStageFlags,
    then: Use,
) {
    image_level_barrier(gpu, cmd, image.barrier(level_zero, Use::TRANSFER_READ), 0);
    let discarded = Use::new(vk::ImageLayout::UNDEFINED, readers, vk::AccessFlags::empty());
    for level in 1..image.mip_levels {
        image_level_barrier(gpu, cmd, image.barrier(discarded, Use::TRANSFER_WRITE), level);
        let corner = |extent: vk::Extent2D| vk::Offset3D { x: extent.width as i32, y: extent.height as i32, z: 1 };
        let blit = vk::ImageBlit::default()
            .src_subresource(vk::ImageSubresourceLayers { mip_level: level - 1, ..COLOUR_LAYER })
            .src_offsets([vk::Offset3D::default(), corner(image.level_extent(level - 1))])
            .dst_subresource(vk::ImageSubresourceLayers { mip_level: level, ..COLOUR_LAYER })
            .dst_offsets([vk::Offset3D::default(), corner(image.level_extent(level))]);
        // SAFETY: both levels exist and are in the layouts named.
        unsafe {
            gpu.device.cmd_blit_image(
                cmd,
                image.image,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                image.image,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &[blit],
                vk::Filter::LINEAR,
            )
        };
        image_level_barrier(gpu, cmd, image.barrier(Use::TRANSFER_WRITE, Use::TRANSFER_READ), level);
    }
    super::commands::image_barrier(gpu, cmd, image.barrier(Use::TRANSFER_READ, then));
}
