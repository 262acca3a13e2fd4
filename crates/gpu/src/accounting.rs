//! What the gpu layer counts of the objects it makes (creations, those still
//! alive), and the faults tests inject into it: a creation that fails, the
//! device running out of memory, the device lost at a submission.

use std::sync::atomic::Ordering;

use super::device::Context;
use crate::error::{Error, Result};

impl Context {
    /// Every creation through the gpu layer passes here before calling
    /// Vulkan: it counts the creation, or fails it when a fault is injected.
    pub(crate) fn creating(&self, kind: &'static str, name: &str) -> Result<()> {
        if self.fail_countdown.load(Ordering::Relaxed) != 0 {
            let left = self.fail_countdown.fetch_update(Ordering::Relaxed, Ordering::Relaxed, |n| n.checked_sub(1));
            if left == Ok(1) {
                if self.fail_as_out_of_memory.load(Ordering::Relaxed) {
                    return Err(Error::OutOfMemory { call: "an allocation (injected)", kind: "device" });
                }
                return Err(Error::Injected(format!("{kind} '{name}'")));
            }
        }
        self.creations.fetch_add(1, Ordering::Relaxed);
        if kind != "allocation" {
            // Named once made (`set_name`): `naming_counts` compares the two.
            self.objects_created.fetch_add(1, Ordering::Relaxed);
        }
        Ok(())
    }

    /// Counts an object or allocation made (after `creating` and a successful call).
    pub(crate) fn object_made(&self) {
        self.live.fetch_add(1, Ordering::Relaxed);
    }

    /// Counts an object or allocation freed.
    pub(crate) fn object_freed(&self) {
        self.live.fetch_sub(1, Ordering::Relaxed);
    }

    /// Vulkan objects and allocations made through the gpu layer that are
    /// still alive (descriptor sets, freed with their pool, are not counted).
    pub fn live_objects(&self) -> usize {
        self.live.load(Ordering::Relaxed)
    }

    /// Creations through the gpu layer since the context was made.
    #[doc(hidden)]
    pub fn creations(&self) -> usize {
        self.creations.load(Ordering::Relaxed)
    }

    /// Test hook: after `n` more creations through the gpu layer, the next
    /// one fails with `Error::Injected` (once; later ones succeed). `None`
    /// turns it off.
    #[doc(hidden)]
    pub fn fail_after(&self, n: Option<usize>) {
        self.fail_as_out_of_memory.store(false, Ordering::Relaxed);
        self.fail_countdown.store(n.map_or(0, |n| n.saturating_add(1)), Ordering::Relaxed);
    }

    /// Test hook: as `fail_after`, but the failure is the device running
    /// out of memory (`Error::OutOfMemory`).
    #[doc(hidden)]
    pub fn out_of_memory_after(&self, n: Option<usize>) {
        self.fail_after(n);
        self.fail_as_out_of_memory.store(n.is_some(), Ordering::Relaxed);
    }

    /// Test hook: after `n` more queue submissions, the next one finds the
    /// device lost (`Error::DeviceLost`); `None` turns it off.
    #[doc(hidden)]
    pub fn lose_device_after(&self, n: Option<usize>) {
        self.lose_countdown.store(n.map_or(0, |n| n.saturating_add(1)), Ordering::Relaxed);
    }

    /// The check every queue submission makes first (`lose_device_after`).
    pub fn submitting(&self) -> Result<()> {
        if self.lose_countdown.load(Ordering::Relaxed) != 0 {
            let left = self.lose_countdown.fetch_update(Ordering::Relaxed, Ordering::Relaxed, |n| n.checked_sub(1));
            if left == Ok(1) {
                return Err(Error::DeviceLost { call: "vkQueueSubmit (injected)" });
            }
        }
        Ok(())
    }

    /// Arms the fault hooks from `WATERLINE_FAULT` (for tests of the
    /// command line): `device-lost-after:N` submissions or
    /// `out-of-memory-after:N` creations.
    pub fn arm_faults_from_env(&self) {
        let Ok(fault) = std::env::var("WATERLINE_FAULT") else { return };
        let Some((kind, n)) = fault.split_once(':') else { return };
        let Ok(n) = n.parse::<usize>() else { return };
        match kind {
            "device-lost-after" => self.lose_device_after(Some(n)),
            "out-of-memory-after" => self.out_of_memory_after(Some(n)),
            _ => {}
        }
    }
}
