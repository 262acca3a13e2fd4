//! `waterline view` (a window to fly over the water) and `waterline info`.

use std::path::{Path, PathBuf};

use waterline::gpu::GpuOptions;
use waterline::{Error, Method, Result};

use super::{load_scene, one_line, open_gpu, GpuArgs};

#[allow(clippy::too_many_arguments)]
pub fn view(
    scene_path: &Path,
    method: Method,
    compare: Vec<Method>,
    size: Option<[u32; 2]>,
    mailbox: bool,
    frames: Option<usize>,
    screenshot_at: Vec<String>,
    script: Option<&Path>,
    gpu_args: &GpuArgs,
) -> Result<()> {
    use waterline_view::ViewOptions;
    let compare_pair = match compare.as_slice() {
        [] => [Method::TYPICAL, if method == Method::TYPICAL { Method::DBS } else { method }],
        [a, b] => [*a, *b],
        _ => {
            return Err(Error::InvalidParameter(format!(
                "--compare takes two methods (left,right); {} given",
                compare.len()
            )))
        }
    };
    if frames == Some(0) {
        return Err(Error::InvalidParameter("--frames 0: give at least 1 frame".into()));
    }
    let screenshot_at = match screenshot_at.as_slice() {
        [] => None,
        [k, file] => {
            let k: usize = k
                .parse()
                .map_err(|_| Error::InvalidParameter(format!("--screenshot-at {k} {file}: K is a frame number")))?;
            if !file.to_ascii_lowercase().ends_with(".png") {
                return Err(Error::InvalidParameter(format!("--screenshot-at {k} {file}: the file must be a .png")));
            }
            if frames.is_some_and(|n| k >= n) {
                return Err(Error::InvalidParameter(format!(
                    "--screenshot-at {k}: the run has {} frames (0..{})",
                    frames.unwrap_or(0),
                    frames.unwrap_or(1) - 1
                )));
            }
            Some((k, PathBuf::from(file)))
        }
        _ => unreachable!("clap takes two values"),
    };
    let script = match script {
        Some(path) => {
            let bytes = waterline::scene::read_bounded(path, "script", 1 << 20)?;
            let text = String::from_utf8(bytes).map_err(|_| Error::input(path, "the script is not UTF-8 text"))?;
            waterline_view::parse_script(path, &text)?
        }
        None => Vec::new(),
    };
    let (mut scene, _) = load_scene(scene_path, size, None)?;
    if let Some(size) = size {
        scene.set_size(size)?;
    }
    let options = ViewOptions {
        method,
        compare: compare_pair,
        comparing: !compare.is_empty(),
        present_mode: if mailbox {
            waterline_view::swapchain::PresentMode::Mailbox
        } else {
            waterline_view::swapchain::PresentMode::Fifo
        },
        gpu: GpuOptions::from_env(gpu_args.validate, gpu_args.device.clone()),
        frames,
        screenshot_at,
        script,
    };
    let report = waterline_view::run(scene, options, &mut |line| eprintln!("waterline: {}", one_line(line)))?;
    let c = report.camera.position;
    eprintln!(
        "waterline: viewed {} frames on {}: median {:.2} ms GPU a frame, {:.2} ms from frame to frame ({:.1} fps); ended with {} at ({:.3}, {:.3}, {:.3})",
        report.frames,
        report.device,
        report.gpu_ms,
        report.frame_ms,
        1000.0 / report.frame_ms,
        report.method,
        c.x,
        c.y,
        c.z
    );
    Ok(())
}

pub fn info(args: &GpuArgs) -> Result<()> {
    let gpu = open_gpu(args)?;
    let i = &gpu.info;
    println!("device:               {} ({})", i.name, i.kind);
    println!("driver:               {}", i.driver);
    println!("Vulkan API:           {}", i.api_version);
    println!("max image size:       {}", i.max_image_dimension_2d);
    println!("max push constants:   {} bytes", i.max_push_constants_size);
    println!("max colour targets:   {}", i.max_color_attachments);
    println!("sampler anisotropy:   {}", i.max_anisotropy);
    println!("timestamp period:     {} ns ({} valid bits)", i.timestamp_period_ns, i.timestamp_valid_bits);
    println!("validation:           {}", if i.validation { "on (with synchronization validation)" } else { "off" });
    if let Ok(threads) = std::env::var("LP_NUM_THREADS") {
        println!("LP_NUM_THREADS:       {threads}");
    }
    Ok(gpu.check_validation()?)
}
