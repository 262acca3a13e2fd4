//! What the gpu layer knows of image formats: a format's aspect, its texel
//! size, and the subresources of a whole single-level colour image.

use ash::vk;

pub fn aspect_of(format: vk::Format) -> vk::ImageAspectFlags {
    match format {
        vk::Format::D32_SFLOAT | vk::Format::D16_UNORM => vk::ImageAspectFlags::DEPTH,
        _ => vk::ImageAspectFlags::COLOR,
    }
}

/// Bytes per texel of the formats waterline uses.
pub fn texel_size(format: vk::Format) -> usize {
    match format {
        vk::Format::R32G32B32A32_SFLOAT => 16,
        vk::Format::R16G16B16A16_SFLOAT => 8,
        vk::Format::R32G32_SFLOAT => 8,
        vk::Format::R32_SFLOAT | vk::Format::D32_SFLOAT | vk::Format::R8G8B8A8_UNORM | vk::Format::R8G8B8A8_SRGB => 4,
        vk::Format::R16G16_SFLOAT => 4,
        _ => 0,
    }
}

pub fn full_range(format: vk::Format) -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange {
        aspect_mask: aspect_of(format),
        base_mip_level: 0,
        // Every level: a view or barrier of the whole image sees its mip chain.
        level_count: vk::REMAINING_MIP_LEVELS,
        base_array_layer: 0,
        layer_count: 1,
    }
}

/// The one layer of a single-level colour image, for copies and blits.
pub const COLOUR_LAYER: vk::ImageSubresourceLayers = vk::ImageSubresourceLayers {
    aspect_mask: vk::ImageAspectFlags::COLOR,
    mip_level: 0,
    base_array_layer: 0,
    layer_count: 1,
};

/// A copy between a tightly packed buffer and a whole colour image of `extent`.
pub fn whole_image_copy(extent: vk::Extent2D) -> vk::BufferImageCopy {
    vk::BufferImageCopy::default().image_subresource(COLOUR_LAYER).image_extent(vk::Extent3D {
        width: extent.width,
        height: extent.height,
        depth: 1,
    })
}
