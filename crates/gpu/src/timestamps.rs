//! GPU timestamps around the passes of a frame.

use ash::vk;

use super::{Gpu, Owned};
use crate::error::{Result, VkResultExt};

pub struct Timestamps {
    pool: Owned<vk::QueryPool>,
    count: u32,
    /// Nanoseconds per tick (`timestampPeriod`).
    period_ns: f64,
    /// Mask of the valid bits (`timestampValidBits`).
    mask: u64,
}

impl Timestamps {
    pub fn new(gpu: &Gpu, name: &str, count: u32) -> Result<Timestamps> {
        let info = vk::QueryPoolCreateInfo::default().query_type(vk::QueryType::TIMESTAMP).query_count(count);
        // SAFETY: valid create info; the pool is new.
        let pool =
            unsafe { Owned::create(gpu, name, "vkCreateQueryPool", |device| device.create_query_pool(&info, None)) }?;
        let bits = gpu.info.timestamp_valid_bits;
        let mask = if bits >= 64 { u64::MAX } else { (1u64 << bits) - 1 };
        Ok(Timestamps { pool, count, period_ns: gpu.info.timestamp_period_ns as f64, mask })
    }

    /// Resets every query; recorded at the start of a frame.
    pub fn reset(&self, gpu: &Gpu, cmd: vk::CommandBuffer) {
        // SAFETY: recording outside a render pass.
        unsafe { gpu.device.cmd_reset_query_pool(cmd, *self.pool, 0, self.count) };
    }

    /// Writes timestamp `index` once all earlier commands have finished.
    pub fn write(&self, gpu: &Gpu, cmd: vk::CommandBuffer, index: u32) {
        // SAFETY: `index` < count; the query was reset in this command buffer.
        unsafe { gpu.device.cmd_write_timestamp(cmd, vk::PipelineStageFlags::BOTTOM_OF_PIPE, *self.pool, index) };
    }

    /// Reads all timestamps (waiting for them), in milliseconds from the first.
    pub fn read_ms(&self, gpu: &Gpu) -> Result<Vec<f64>> {
        let mut ticks = vec![0u64; self.count as usize];
        // SAFETY: the frame that wrote them was submitted; WAIT blocks until available.
        unsafe {
            gpu.device.get_query_pool_results(
                *self.pool,
                0,
                &mut ticks,
                vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
            )
        }
        .vk("vkGetQueryPoolResults")?;
        let first = ticks[0] & self.mask;
        Ok(ticks
            .iter()
            .map(|&t| ((t & self.mask).wrapping_sub(first) & self.mask) as f64 * self.period_ns * 1e-6)
            .collect())
    }
}
