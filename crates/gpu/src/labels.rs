//! Debug labels (VK_EXT_debug_utils) around the passes a command buffer
//! records, so that a capture (RenderDoc, Nsight) shows a frame as the
//! paper's section 4 lists it; and what the context counts of them and of
//! the names it gives objects, which tests read. Without the extension a
//! label costs one branch: its name is not even formatted.

use std::collections::{BTreeSet, HashMap};
use std::ffi::CString;
use std::fmt::Display;
use std::sync::atomic::Ordering;
use std::sync::MutexGuard;

use ash::vk;

use super::device::Context;

/// The labels recorded so far: those open in each command buffer, and
/// counts over the context's life.
#[derive(Default)]
pub(super) struct LabelLog {
    /// Per command buffer being recorded, the names of its open labels,
    /// outermost first.
    open: HashMap<vk::CommandBuffer, Vec<String>>,
    begun: usize,
    ended: usize,
    /// Submissions of a command buffer with a label still open.
    left_open: usize,
    /// Every label name recorded, once (the first `MAX_NAMES`).
    names: BTreeSet<String>,
}

/// The most label names kept for `LabelStats::names`: the labels' names
/// are a fixed few (none holds a frame number), and this bounds what a
/// long run keeps if one ever does.
const MAX_NAMES: usize = 1024;

/// What the context has recorded of debug labels (all zero without
/// VK_EXT_debug_utils, when no label is recorded).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LabelStats {
    pub begun: usize,
    pub ended: usize,
    /// Labels open now, over every command buffer being recorded.
    pub open: usize,
    /// Command buffers submitted with a label still open.
    pub left_open: usize,
    /// Every label name recorded, once each, sorted (at most 1024).
    pub names: Vec<String>,
}

/// An open label, ended when this drops (`commands::label`).
#[must_use = "the label ends when this is dropped"]
pub struct Label<'a> {
    context: &'a Context,
    cmd: vk::CommandBuffer,
    open: bool,
}

impl<'a> Label<'a> {
    /// Opens a label named `name` in `cmd` (a command buffer being recorded),
    /// if the context has VK_EXT_debug_utils; otherwise nothing.
    pub fn begin(context: &'a Context, cmd: vk::CommandBuffer, name: impl Display) -> Label<'a> {
        let open = context.begin_label(cmd, name);
        Label { context, cmd, open }
    }
}

impl Drop for Label<'_> {
    fn drop(&mut self) {
        if self.open {
            self.context.end_label(self.cmd);
        }
    }
}

impl Context {
    fn labels(&self) -> MutexGuard<'_, LabelLog> {
        // A panic while the lock was held leaves counts, nothing that breaks.
        self.labels.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// Begins a label; whether one was begun (with the extension).
    fn begin_label(&self, cmd: vk::CommandBuffer, name: impl Display) -> bool {
        let Some(utils) = self.debug_utils_device() else { return false };
        let name = name.to_string();
        let text = CString::new(name.replace('\0', " ")).unwrap_or_default();
        let info = vk::DebugUtilsLabelEXT::default().label_name(&text);
        // SAFETY: `cmd` is a command buffer of this device in the recording state.
        unsafe { utils.cmd_begin_debug_utils_label(cmd, &info) };
        let mut labels = self.labels();
        labels.begun += 1;
        if labels.names.len() < MAX_NAMES && !labels.names.contains(&name) {
            labels.names.insert(name.clone());
        }
        labels.open.entry(cmd).or_default().push(name);
        true
    }

    fn end_label(&self, cmd: vk::CommandBuffer) {
        let Some(utils) = self.debug_utils_device() else { return };
        // SAFETY: the label begun by `begin_label` in `cmd` is still open
        // (labels end in the reverse order they begin: they are guards).
        unsafe { utils.cmd_end_debug_utils_label(cmd) };
        let mut labels = self.labels();
        labels.ended += 1;
        if let Some(open) = labels.open.get_mut(&cmd) {
            open.pop();
        }
    }

    /// Forgets the labels open in `cmd`, which is about to be recorded anew.
    pub(crate) fn labels_reset(&self, cmd: vk::CommandBuffer) {
        if self.debug_utils_device().is_some() {
            self.labels().open.remove(&cmd);
        }
    }

    /// Checks that `cmd`, about to be submitted, left no label open: one left
    /// open is counted (`label_stats().left_open`) and logged as an error.
    pub fn labels_closed(&self, cmd: vk::CommandBuffer) {
        if self.debug_utils_device().is_none() {
            return;
        }
        let mut labels = self.labels();
        let open = labels.open.remove(&cmd).unwrap_or_default();
        if !open.is_empty() {
            labels.left_open += 1;
            log::error!("a command buffer was submitted with debug labels left open: {}", open.join(" > "));
        }
    }

    /// The debug labels recorded since the context was made.
    pub fn label_stats(&self) -> LabelStats {
        let labels = self.labels();
        LabelStats {
            begun: labels.begun,
            ended: labels.ended,
            open: labels.open.values().map(Vec::len).sum(),
            left_open: labels.left_open,
            names: labels.names.iter().cloned().collect(),
        }
    }

    /// Objects made through the gpu layer (allocations aside) and names
    /// given to objects, since the context was made: every object made is
    /// named (`set_name`), so over any stretch of work the two grow alike.
    #[doc(hidden)]
    pub fn naming_counts(&self) -> (usize, usize) {
        (self.objects_created.load(Ordering::Relaxed), self.objects_named.load(Ordering::Relaxed))
    }
}
