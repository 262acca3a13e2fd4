//! The renderer's error type, and the crates' above it. Each variant says
//! what failed: the Vulkan call, or the file (and where known the line) of
//! bad input. The Vulkan layer's and the scene's errors become the variant
//! of the same name.

use std::path::PathBuf;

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
    #[error("cannot open a window: {0} (is DISPLAY set to a running X server? `xvfb-run` provides one)")]
    NoDisplay(String),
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
    #[error("{}: {message}", path.display())]
    Input { path: PathBuf, message: String },
    #[error("{0}")]
    InvalidParameter(String),
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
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
            | Error::NoDisplay(_)
            | Error::NoValidationLayer
            | Error::DeviceLost { .. }
            | Error::Vulkan { .. }
            | Error::Unsupported(_)
            | Error::Injected(_) => 3,
            Error::Validation(..) => 4,
            Error::OutOfMemory { .. }
            | Error::Allocation { .. }
            | Error::Input { .. }
            | Error::InvalidParameter(_)
            | Error::Io { .. }
            | Error::NonFinite { .. } => 1,
        }
    }

    pub fn input(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Error::Input { path: path.into(), message: message.into() }
    }
}

pub use waterline_gpu::VkResultExt;

impl From<waterline_gpu::Error> for Error {
    fn from(e: waterline_gpu::Error) -> Self {
        use waterline_gpu::Error as Gpu;
        match e {
            Gpu::NoLoader(s) => Error::NoLoader(s),
            Gpu::NoDevice(s) => Error::NoDevice(s),
            Gpu::NoValidationLayer => Error::NoValidationLayer,
            Gpu::DeviceLost { call } => Error::DeviceLost { call },
            Gpu::OutOfMemory { call, kind } => Error::OutOfMemory { call, kind },
            Gpu::Vulkan { call, result } => Error::Vulkan { call, result },
            Gpu::Allocation { name, source } => Error::Allocation { name, source },
            Gpu::Unsupported(s) => Error::Unsupported(s),
            Gpu::Validation(count, first) => Error::Validation(count, first),
            Gpu::InvalidParameter(s) => Error::InvalidParameter(s),
            Gpu::Injected(s) => Error::Injected(s),
            Gpu::NonFinite { what, count } => Error::NonFinite { what, count },
        }
    }
}

impl From<waterline_scene::Error> for Error {
    fn from(e: waterline_scene::Error) -> Self {
        use waterline_scene::Error as Scene;
        match e {
            Scene::Input { path, message } => Error::Input { path, message },
            Scene::InvalidParameter(s) => Error::InvalidParameter(s),
            Scene::Io { path, source } => Error::Io { path, source },
        }
    }
}
