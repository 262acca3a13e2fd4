//! The Vulkan layer: one file per object kind.

pub mod accounting;
pub mod buffer;
pub mod commands;
pub mod descriptors;
pub mod device;
pub mod format;
pub mod image;
pub mod labels;
pub mod mipmaps;
pub mod owned;
pub mod pipeline;
pub mod readback;
pub mod shaders;
pub mod swapchain;
pub mod timestamps;
pub mod validation;

pub use buffer::{Buffer, BufferDesc};
pub use device::{Context, DeviceInfo, Gpu, GpuOptions};
pub use image::{Image, ImageDesc};
pub use labels::LabelStats;
pub use owned::{DeviceObject, Owned};
pub use validation::ValidationLog;
