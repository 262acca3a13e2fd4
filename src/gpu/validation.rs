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

pub(super) unsafe extern "system" fn debug_callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    _types: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user_data: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: the layer passes valid callback data; user_data is the
    // `ValidationLog` that the context keeps alive until the messenger is destroyed.
    let (message, log) = unsafe {
        let message = if data.is_null() || (*data).p_message.is_null() {
            String::from("(no message)")
        } else {
            CStr::from_ptr((*data).p_message).to_string_lossy().into_owned()
        };
        (message, &*(user_data as *const ValidationLog))
    };
    if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
        eprintln!("validation error: {message}");
        if let Ok(mut errors) = log.errors.lock() {
            errors.push(message);
        }
    } else if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING) {
        eprintln!("validation warning: {message}");
    }
    vk::FALSE
}
