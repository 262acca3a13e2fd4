//! Whether a renderer fits: its targets against the device's memory, the
//! host copies of a readback against the host's.

use crate::error::{Error, Result};
use crate::gpu::format::texel_size;
use crate::gpu::Gpu;
use crate::scene::Scene;
use crate::views::MapLayout;

use super::RendererOptions;

/// Refuses a renderer whose targets, and the host copies of reading one of
/// them back, would not fit: the device's largest device-local heap for the
/// targets, the host's available memory for the copies (for a CPU device,
/// whose memory is the host's, both from the host's). The estimate counts
/// the targets' texels; the budget keeps a tenth spare.
pub(super) fn check_memory(gpu: &Gpu, scene: &Scene, layout: &MapLayout, options: &RendererOptions) -> Result<()> {
    let output = layout.output_size.width as u64 * layout.output_size.height as u64;
    let reflection = layout.reflection_size.width as u64 * layout.reflection_size.height as u64;
    let refraction = layout.refraction_size.width as u64 * layout.refraction_size.height as u64;
    let distance = texel_size(layout.distance_format) as u64;
    let depth = 4;
    // Main view (RGBA16F) and its depth, the analysis view, the reflection
    // and refraction maps with their depths.
    // The scene's meshes and textures, uploaded once.
    let meshes: u64 = scene
        .meshes
        .iter()
        .map(|m| (m.vertices.len() * std::mem::size_of::<crate::scene::MeshVertex>() + m.indices.len() * 4) as u64)
        .sum();
    let textures: u64 = {
        // Each shared texture once, as the geometry uploads it.
        let mut seen = std::collections::HashSet::new();
        scene
            .objects
            .iter()
            .filter_map(|o| o.texture.as_ref())
            .filter(|t| seen.insert(std::sync::Arc::as_ptr(t)))
            .map(|t| t.width() as u64 * t.height() as u64 * 4)
            .sum()
    };
    // The reflection map's colour with its mip chain (half floats, a third
    // more for the levels below), for the filtered waves.
    let reflection_mips = reflection * 8 * 4 / 3;
    // The main view's colour and depth, their copies for the screen-space
    // methods.
    let device = output * (2 * (8 + depth) + if options.analysis { 16 } else { 0 })
        + (reflection + refraction) * (distance + depth)
        + reflection_mips
        + meshes
        + textures;
    // A readback: its buffer, the host copy, the float image and an RGB8 image.
    let largest_texel = if options.analysis { 16 } else { distance.max(8) };
    let host = output.max(reflection).max(refraction) * (2 * largest_texel + 16 + 3);
    let available = host_available_bytes();
    let gib = |b: u64| b as f64 / (1u64 << 30) as f64;
    let size = format!("{}x{}", layout.output_size.width, layout.output_size.height);
    if gpu.info.is_cpu {
        if let Some(available) = available {
            if (device + host) as f64 > 0.9 * available as f64 {
                return Err(Error::InvalidParameter(format!(
                    "rendering at {size} needs about {:.1} GiB of memory (targets and scene {:.1}, readback {:.1}); \
                     this machine has {:.1} GiB available",
                    gib(device + host),
                    gib(device),
                    gib(host),
                    gib(available)
                )));
            }
        }
        return Ok(());
    }
    if device as f64 > 0.9 * gpu.info.device_local_bytes as f64 {
        return Err(Error::InvalidParameter(format!(
            "the targets at {size} and the scene's meshes and textures need about {:.1} GiB of device memory; \
             '{}' has {:.1} GiB",
            gib(device),
            gpu.info.name,
            gib(gpu.info.device_local_bytes)
        )));
    }
    if let Some(available) = available {
        if host as f64 > 0.9 * available as f64 {
            return Err(Error::InvalidParameter(format!(
                "reading a frame back at {size} needs about {:.1} GiB of host memory; {:.1} GiB is available",
                gib(host),
                gib(available)
            )));
        }
    }
    Ok(())
}

/// The host memory available now (Linux's MemAvailable), if known;
/// `WATERLINE_HOST_MEMORY_BYTES` stands in for it (a test hook).
fn host_available_bytes() -> Option<u64> {
    if let Some(bytes) = std::env::var("WATERLINE_HOST_MEMORY_BYTES").ok().and_then(|v| v.parse().ok()) {
        return Some(bytes);
    }
    let meminfo = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = meminfo.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}
