//! waterline's Vulkan layer: one file per object kind, each object an
//! [`Owned`] handle that keeps the device alive until it is destroyed. It
//! knows nothing of shaders' names, scenes or windows: a shader module is
//! made from the SPIR-V it is given.

pub mod accounting;
pub mod buffer;
pub mod commands;
pub mod descriptors;
pub mod device;
pub mod error;
pub mod format;
pub mod image;
pub mod labels;
pub mod mipmaps;
pub mod owned;
pub mod pipeline;
pub mod readback;
pub mod timestamps;
pub mod validation;

pub use buffer::{Buffer, BufferDesc};
pub use device::{Context, DeviceInfo, Gpu, GpuOptions};
pub use error::{Error, Result, VkResultExt};
pub use image::{Image, ImageDesc};
pub use labels::LabelStats;
pub use owned::{DeviceObject, Owned};
pub use validation::ValidationLog;
