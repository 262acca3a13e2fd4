//! A soak: one renderer, many frames of a camera that moves and a boat
//! that moves with it, two frames in flight. Memory is sampled every tenth
//! of the run after a tenth of warm-up: Rust's heap, counted exactly, and
//! the gpu layer's objects stay as they were, and the resident set does not
//! grow past 4 % (`assert_flat`). CI runs 300 frames with validation on.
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

/// The bytes Rust holds on the heap, counted exactly: every Rust allocation
/// of this test binary, the renderer's included, goes through `Counting`
/// (the driver's and the validation layer's C allocations do not).
static HEAP_BYTES: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

struct Counting;

// SAFETY: each call goes to the system allocator unchanged; the counter
// only adds and subtracts the sizes it is given.
unsafe impl std::alloc::GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        let p = unsafe { std::alloc::System.alloc(layout) };
        if !p.is_null() {
            HEAP_BYTES.fetch_add(layout.size(), std::sync::atomic::Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        unsafe { std::alloc::System.dealloc(ptr, layout) };
        HEAP_BYTES.fetch_sub(layout.size(), std::sync::atomic::Ordering::Relaxed);
    }
    unsafe fn alloc_zeroed(&self, layout: std::alloc::Layout) -> *mut u8 {
        let p = unsafe { std::alloc::System.alloc_zeroed(layout) };
        if !p.is_null() {
            HEAP_BYTES.fetch_add(layout.size(), std::sync::atomic::Ordering::Relaxed);
        }
        p
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: std::alloc::Layout, new_size: usize) -> *mut u8 {
        let p = unsafe { std::alloc::System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            HEAP_BYTES.fetch_add(new_size, std::sync::atomic::Ordering::Relaxed);
            HEAP_BYTES.fetch_sub(layout.size(), std::sync::atomic::Ordering::Relaxed);
        }
        p
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

#[cfg(target_env = "gnu")]
unsafe extern "C" {
    /// glibc's: gives the heap's free pages back to the system.
    fn malloc_trim(pad: usize) -> i32;
}

/// One sample: `(frame, resident bytes, Rust heap bytes, gpu objects, gpu
/// allocations)`. The C heap's free pages are given back first, so that
/// the resident set counts what is held, not what glibc keeps for later.
fn sample(frame: usize, gpu: &waterline::gpu::Gpu) -> Sample {
    // SAFETY: malloc_trim only releases free memory; nothing points into it.
    #[cfg(target_env = "gnu")]
    unsafe {
        malloc_trim(0)
    };
    (
        frame,
        resident_bytes(),
        HEAP_BYTES.load(std::sync::atomic::Ordering::Relaxed),
        gpu.live_objects(),
        gpu.live_allocations(),
    )
}

type Sample = (usize, u64, usize, usize, usize);

/// The resident set of this process, bytes (Linux).
fn resident_bytes() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("read /proc/self/statm");
    let pages: u64 = statm.split_whitespace().nth(1).expect("resident pages").parse().expect("a number");
    pages * 4096
}

/// What Rust's heap may gain over a run: 2 KiB. Along these paths it holds
/// to the byte (the samples' own list is made beforehand); the slack is for
/// the test harness's messages on its own thread. A leak of 9 bytes a
/// frame fails it over the 240 sampled frames of CI's run.
const HEAP_SLACK: usize = 2 * 1024;

/// Prints the samples and checks them flat:
/// - Rust's heap, counted exactly, no more than `HEAP_SLACK` above the first
///   sample after the warm-up at any later sample;
/// - the gpu layer's objects and allocations the same at every sample;
/// - the resident set, which also counts the driver's and the validation
///   layer's C heaps: the median of the second half of the samples no more
///   than 4 % above the first sample (falling is fine), no single sample
///   more than 8 % above it. It moves without a trend: before the C heap
///   was trimmed at each sample, one clean-clone CI run of the animation
///   soak rose 2.2 % over its second half, and a 1000-frame run here
///   wandered within 2.6 % up and down. A leak in the driver of the size
///   once found (llvmpipe, 0.3 MiB a frame) passes 4 % within 20 frames.
fn assert_flat(samples: &[Sample]) {
    for (i, rss, heap, objects, allocations) in samples {
        println!(
            "frame {i}: resident {:.2} MiB, Rust heap {heap} bytes, {objects} objects, {allocations} allocations",
            *rss as f64 / 1048576.0
        );
    }
    let first_heap = samples[0].2;
    for (i, _, heap, _, _) in samples {
        assert!(*heap <= first_heap + HEAP_SLACK, "frame {i}: Rust's heap grew from {first_heap} to {heap} bytes");
    }
    assert!(samples.windows(2).all(|w| w[0].3 == w[1].3 && w[0].4 == w[1].4), "the gpu layer's objects changed");
    let first = samples[0].1 as f64;
    for (i, rss, _, _, _) in samples {
        assert!(*rss as f64 <= first * 1.08, "frame {i}: resident memory rose from {first} to {rss} bytes");
    }
    let mut later: Vec<u64> = samples[samples.len() / 2..].iter().map(|s| s.1).collect();
    later.sort();
    let median = later[later.len() / 2] as f64;
    assert!(
        median <= first * 1.04,
        "resident memory grew from {first} to a median of {median} bytes over the run's second half"
    );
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
    // Room for every sample beforehand: their growth would count as Rust's.
    let mut samples = Vec::with_capacity(frames / step + 2);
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
            samples.push(sample(i, &gpu));
        }
    }
    renderer.finish(&gpu).expect("frames finished");
    assert_flat(&samples);
    drop(renderer);
    assert_eq!((gpu.live_objects(), gpu.live_allocations()), (0, 0), "objects left after the renderer");
    common::finish(&gpu);
}

/// The animation output over marina's path, frame PNGs and the animated PNG
/// streamed to disk, sampled after a tenth of the run: flat as
/// `assert_flat` has it. `WATERLINE_SOAK_FRAMES` sets the length here too.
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
    // Room for every sample beforehand: their growth would count as Rust's.
    let mut samples = Vec::with_capacity(frames / step + 2);
    let mut staged = waterline::output::Staged::protecting(&scene.inputs());
    waterline::animation::render(&gpu, &scene, &options, &dir, &mut staged, &mut |done, _| {
        if done > step && done % step == 0 {
            samples.push(sample(done, &gpu));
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
