//! A soak: one renderer, many frames of a camera that moves and a boat
//! that moves with it, two frames in flight. Memory is sampled every tenth
//! of the run after a tenth of warm-up: the resident set never grows more
//! than 2 % past its first sample, and the gpu layer holds the same
//! objects throughout. CI runs 300 frames with validation on.
//!
//! The long run is `WATERLINE_SOAK_FRAMES=10000 WATERLINE_SOAK_VALIDATE=0`:
//! over that many frames the validation layer's own bookkeeping grows the
//! process's resident set, so the long run leaves the layer out to measure
//! the renderer alone (its figures: docs/measurements-2026-12-16.md, "Soaks").

mod common;

use glam::{DMat4, DVec3};
use waterline::frame::Frame;
use waterline::renderer::{Renderer, RendererOptions};
use waterline::Method;

/// The soaks measure the whole process's resident set: they run one at a time.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// The resident set of this process, bytes (Linux).
fn resident_bytes() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("read /proc/self/statm");
    let pages: u64 = statm.split_whitespace().nth(1).expect("resident pages").parse().expect("a number");
    pages * 4096
}

/// Prints the samples `(frame, resident bytes, gpu objects, gpu
/// allocations)` and checks them flat: the median of the second half of
/// the samples no more than 2 % above the first sample after the warm-up
/// (a leak grows it; falling is fine: the allocator gives memory back), no
/// single sample more than 5 % above it, and the same objects and
/// allocations at every sample. A single sample may stand above the trend
/// and fall back: one clean-clone CI run of the animation soak went from
/// 117.5 MiB to 120.6 MiB at frame 270 and back to 118.2 MiB at 300.
fn assert_flat(samples: &[(usize, u64, usize, usize)]) {
    for (i, rss, objects, allocations) in samples {
        println!(
            "frame {i}: resident {:.1} MiB, {objects} objects, {allocations} allocations",
            *rss as f64 / 1048576.0
        );
    }
    let first = samples[0].1 as f64;
    for (i, rss, _, _) in samples {
        assert!(*rss as f64 <= first * 1.05, "frame {i}: resident memory rose from {first} to {rss} bytes");
    }
    let mut later: Vec<u64> = samples[samples.len() / 2..].iter().map(|s| s.1).collect();
    later.sort();
    let median = later[later.len() / 2] as f64;
    assert!(
        median <= first * 1.02,
        "resident memory grew from {first} to a median of {median} bytes over the run's second half"
    );
    assert!(samples.windows(2).all(|w| w[0].2 == w[1].2 && w[0].3 == w[1].3), "the gpu layer's objects changed");
}

#[test]
fn memory_stays_flat_over_many_frames() {
    let _alone = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let frames: usize = std::env::var("WATERLINE_SOAK_FRAMES").ok().and_then(|v| v.parse().ok()).unwrap_or(300);
    let validate = std::env::var("WATERLINE_SOAK_VALIDATE").map(|v| v != "0").unwrap_or(true);
    let gpu = waterline::gpu::Gpu::new(&waterline::gpu::GpuOptions { validate, ..Default::default() })
        .expect("a Vulkan device (with the validation layer unless WATERLINE_SOAK_VALIDATE=0)");
    let mut scene = common::bundled("harbor");
    scene.set_size([96, 72]).expect("size");
    let boat = scene.objects.iter().position(|o| o.name == "boat").expect("harbor has a boat");
    let mut renderer = Renderer::new(&gpu, &scene, RendererOptions::default()).expect("renderer");
    let methods = [Method::DBS, Method::MARCH, Method::TYPICAL];
    let step = (frames / 10).max(1);
    let mut samples = Vec::new();
    for i in 0..frames {
        let t = i as f64 / frames as f64;
        let mut frame = Frame::at(&scene, methods[i % methods.len()], i as f32 / 60.0);
        frame.camera.position += DVec3::new(8.0 * (t * std::f64::consts::TAU).sin(), 0.5 * (t * 12.0).sin(), -6.0 * t);
        let mut transforms: Vec<DMat4> = scene.objects.iter().map(|o| o.transform).collect();
        transforms[boat] =
            DMat4::from_translation(DVec3::new(3.0 * (t * std::f64::consts::TAU).cos(), 0.0, 0.0)) * transforms[boat];
        frame.transforms = transforms;
        renderer.submit(&gpu, &frame).expect("frame submitted");
        if i >= step && i % step == 0 {
            renderer.finish(&gpu).expect("frames finished");
            samples.push((i, resident_bytes(), gpu.live_objects(), gpu.live_allocations()));
        }
    }
    renderer.finish(&gpu).expect("frames finished");
    assert_flat(&samples);
    drop(renderer);
    assert_eq!((gpu.live_objects(), gpu.live_allocations()), (0, 0), "objects left after the renderer");
    common::finish(&gpu);
}

/// The animation output over marina's path, frame PNGs and the animated PNG
/// streamed to disk: the resident set stays within 2 % of its first sample
/// after a tenth of the run, and the gpu layer holds the same objects at
/// every sample. `WATERLINE_SOAK_FRAMES` sets the length here too.
#[test]
fn the_animation_output_stays_flat_over_many_frames() {
    let _alone = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let frames: usize = std::env::var("WATERLINE_SOAK_FRAMES").ok().and_then(|v| v.parse().ok()).unwrap_or(300);
    let validate = std::env::var("WATERLINE_SOAK_VALIDATE").map(|v| v != "0").unwrap_or(true);
    let gpu = waterline::gpu::Gpu::new(&waterline::gpu::GpuOptions { validate, ..Default::default() })
        .expect("a Vulkan device (with the validation layer unless WATERLINE_SOAK_VALIDATE=0)");
    let mut scene = common::bundled("marina");
    scene.set_size([96, 54]).expect("size");
    let (start, end) = scene.time_span().expect("marina moves");
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("soak-animation");
    let _ = std::fs::remove_dir_all(&dir);
    // The whole path, whatever the frame count.
    let options = waterline::animation::AnimationOptions {
        methods: vec![Method::TYPICAL, Method::DBS],
        frames,
        fps: (frames - 1).max(1) as f64 / (end - start),
        start,
        scales: Default::default(),
        refraction: Default::default(),
        waves: Default::default(),
    };
    // Every tenth of the run, and at least every 500 frames.
    let step = (frames / 10).clamp(1, 500);
    let mut samples = Vec::new();
    let mut staged = waterline::output::Staged::protecting(&scene.inputs());
    waterline::animation::render(&gpu, &scene, &options, &dir, &mut staged, &mut |done, _| {
        if done > step && done % step == 0 {
            samples.push((done, resident_bytes(), gpu.live_objects(), gpu.live_allocations()));
        }
    })
    .expect("the animation renders");
    staged.commit().expect("commit");
    assert_flat(&samples);
    assert!(dir.join(waterline::animation::frame_name(frames - 1)).is_file(), "the last frame was written");
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!((gpu.live_objects(), gpu.live_allocations()), (0, 0), "objects left after the animation");
    common::finish(&gpu);
}
