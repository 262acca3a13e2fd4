//! What the Khronos validation layer says: the debug messenger's callback,
//! and the log it writes, which tests read and which outlives the context.

use std::ffi::{c_void, CStr};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

use ash::vk;

/// What the validation layer said, shared with the debug messenger callback.
/// It can outlive the context, to read what the layer said while the device
/// was destroyed.
#[derive(Default)]
pub struct ValidationLog {
    errors: Mutex<Vec<String>>,
    pub(super) closed: AtomicBool,
}

impl ValidationLog {
    /// The errors reported so far.
    pub fn errors(&self) -> Vec<String> {
        self.errors.lock().map(|e| e.clone()).unwrap_or_default()
    }

    /// Whether the context that writes this log is gone (device and
    /// messenger destroyed), so that nothing more will be added.
    pub fn closed(&self) -> bool {
        self.closed.load(Ordering::Acquire)
    }
}

/// The message severities the messenger asks for: errors and warnings
/// always; info and verbose only when `log` would print them (at debug and
/// trace), so that a normal run does not pay for messages nobody reads.
pub(super) fn severities() -> vk::DebugUtilsMessageSeverityFlagsEXT {
    let mut severity = vk::DebugUtilsMessageSeverityFlagsEXT::ERROR | vk::DebugUtilsMessageSeverityFlagsEXT::WARNING;
    if log::log_enabled!(log::Level::Debug) {
        severity |= vk::DebugUtilsMessageSeverityFlagsEXT::INFO;
    }
    if log::log_enabled!(log::Level::Trace) {
        severity |= vk::DebugUtilsMessageSeverityFlagsEXT::VERBOSE;
    }
    severity
}

/// The message types the messenger asks for: general and validation
/// messages; performance hints (such as a vertex output a fragment shader
/// does not read), which are not correctness problems, only when they
/// would be logged (at debug).
pub(super) fn message_types() -> vk::DebugUtilsMessageTypeFlagsEXT {
    let mut types = vk::DebugUtilsMessageTypeFlagsEXT::GENERAL | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION;
    if log::log_enabled!(log::Level::Debug) {
        types |= vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE;
    }
    types
}

/// The debug messenger's callback: every message goes to `log` (errors at
/// error, warnings at warn, info at debug, verbose at trace; performance
/// hints at debug whatever their severity), and errors are also kept in the
/// `ValidationLog`, which tests and `check_validation` read.
pub(super) unsafe extern "system" fn debug_callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    types: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user_data: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: the layer passes valid callback data; user_data is the
    // `ValidationLog` that the context keeps alive until the messenger is destroyed.
    let (message, validation_log) = unsafe {
        let message = if data.is_null() || (*data).p_message.is_null() {
            String::from("(no message)")
        } else {
            CStr::from_ptr((*data).p_message).to_string_lossy().into_owned()
        };
        (message, &*(user_data as *const ValidationLog))
    };
    let performance = types == vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE;
    if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) && !performance {
        log::error!("validation error: {message}");
        if let Ok(mut errors) = validation_log.errors.lock() {
            errors.push(message);
        }
    } else if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING) && !performance {
        log::warn!("validation warning: {message}");
    } else if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::VERBOSE) {
        log::trace!("validation: {message}");
    } else {
        log::debug!("validation{}: {message}", if performance { " (performance)" } else { "" });
    }
    vk::FALSE
}
