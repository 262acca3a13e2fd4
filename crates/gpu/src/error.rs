//! The Vulkan layer's errors: each says which call failed and how. The
//! renderer's error (`waterline::Error`) takes each of them as the variant
//! of the same name.

use ash::vk;

pub type Result<T, E = Error> = std::result::Result<T, E>;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(
        "no Vulkan loader found ({0}); install the Vulkan loader (Debian: apt-get install libvulkan1 mesa-vulkan-drivers, or run scripts/setup.sh)"
    )]
    NoLoader(String),
    #[error("no Vulkan device found{0}; on a machine without a GPU install lavapipe (Debian: apt-get install mesa-vulkan-drivers)")]
    NoDevice(String),
    #[error("the Khronos validation layer was asked for but is not installed (Debian: apt-get install vulkan-validationlayers)")]
    NoValidationLayer,
    #[error("Vulkan device lost in {call}")]
    DeviceLost { call: &'static str },
    #[error("out of {kind} memory in {call}")]
    OutOfMemory { call: &'static str, kind: &'static str },
    #[error("{call} failed: {result}")]
    Vulkan { call: &'static str, result: vk::Result },
    #[error("GPU memory allocation for '{name}' failed: {source}")]
    Allocation {
        name: String,
        #[source]
        source: gpu_allocator::AllocationError,
    },
    #[error("{0}")]
    Unsupported(String),
    #[error("validation layer reported {0} error(s); the first: {1}")]
    Validation(usize, String),
    #[error("{0}")]
    InvalidParameter(String),
    #[error("injected failure creating {0}")]
    Injected(String),
    #[error("{what} holds a non-finite value ({count} of them): the frame is not written")]
    NonFinite { what: String, count: usize },
}

impl Error {
    /// Maps a `vk::Result` from a named call, keeping device loss and memory
    /// exhaustion distinct from other failures.
    pub fn vulkan(call: &'static str, result: vk::Result) -> Self {
        match result {
            vk::Result::ERROR_DEVICE_LOST => Error::DeviceLost { call },
            vk::Result::ERROR_OUT_OF_HOST_MEMORY => Error::OutOfMemory { call, kind: "host" },
            vk::Result::ERROR_OUT_OF_DEVICE_MEMORY => Error::OutOfMemory { call, kind: "device" },
            result => Error::Vulkan { call, result },
        }
    }

    /// The command's exit status for this error (docs/commands.md, "Exit status"):
    /// 1 bad input or a request too large, 3 no usable device or a device
    /// lost, 4 a validation error. (2, a malformed command line, is the
    /// argument parser's.)
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::NoLoader(_)
            | Error::NoDevice(_)
            | Error::NoValidationLayer
            | Error::DeviceLost { .. }
            | Error::Vulkan { .. }
            | Error::Unsupported(_)
            | Error::Injected(_) => 3,
            Error::Validation(..) => 4,
            Error::OutOfMemory { .. }
            | Error::Allocation { .. }
            | Error::InvalidParameter(_)
            | Error::NonFinite { .. } => 1,
        }
    }
}

/// `.vk("vkCall")` on a `VkResult` turns it into this layer's error.
pub trait VkResultExt<T> {
    fn vk(self, call: &'static str) -> Result<T>;
}

impl<T> VkResultExt<T> for std::result::Result<T, vk::Result> {
    fn vk(self, call: &'static str) -> Result<T> {
        self.map_err(|result| Error::vulkan(call, result))
    }
}
