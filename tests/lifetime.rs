//! GPU objects free themselves: a renderer whose construction fails at any
//! step leaves nothing behind, one that is dropped frees everything, and the
//! device outlives whatever was made from it. On lavapipe with validation:
//! the layer's object tracker also reports, at vkDestroyDevice, any object
//! still alive then.

mod common;

use waterline::error::Error;
use waterline::frame::Frame;
use waterline::gpu::Gpu;
use waterline::renderer::{Renderer, RendererOptions};
use waterline::scene::Scene;
use waterline::Method;

/// Every optional part, and two water pipelines made at construction, so
/// that every kind of construction step is tried.
fn options() -> RendererOptions {
    RendererOptions { analysis: true, floor: true, methods: vec![Method::MARCH, Method::DBS], ..Default::default() }
}

/// Renderers built in all: one per construction step, then whole ones.
const BUILDS: usize = 50;

fn harbor() -> Scene {
    let mut scene = common::bundled("harbor");
    scene.set_size([96, 72]).expect("a small size");
    scene
}

/// What the gpu layer holds: (live objects, live allocations).
fn held(gpu: &Gpu) -> (usize, usize) {
    (gpu.live_objects(), gpu.live_allocations())
}

/// Drops the last handle to the context and fails on anything the
/// validation layer said, in the device's destruction included.
fn close(gpu: Gpu) {
    assert_eq!(gpu.handle_count(), 1, "GPU objects still hold the context");
    let log = gpu.validation_log();
    drop(gpu);
    assert!(log.closed(), "the context was not destroyed");
    let errors = log.errors();
    assert!(errors.is_empty(), "{} validation error(s), the first: {}", errors.len(), errors[0]);
}

#[test]
fn a_renderer_frees_everything_whichever_construction_step_fails() {
    let gpu = common::gpu();
    let scene = harbor();
    let empty = held(&gpu);
    assert_eq!(empty, (0, 0), "nothing is made before the renderer");

    // A whole construction, counting its steps (creations through the gpu layer).
    let first = gpu.creations();
    let mut renderer = Renderer::new(&gpu, &scene, options()).expect("renderer builds");
    let steps = gpu.creations() - first;
    assert!(held(&gpu).0 > 0 && held(&gpu).1 > 0, "a renderer holds objects and memory");
    renderer.render(&gpu, &Frame::at(&scene, Method::MARCH, 1.0)).expect("frame renders");
    drop(renderer);
    assert_eq!(held(&gpu), empty, "a dropped renderer freed everything");
    println!("the renderer is built in {steps} steps");
    let mut builds = 1;

    for k in 0..steps {
        gpu.fail_after(Some(k));
        let result = Renderer::new(&gpu, &scene, options());
        gpu.fail_after(None);
        let what = match result {
            Err(Error::Injected(what)) => what,
            Err(e) => panic!("step {k}: failed with {e}, not the injected failure"),
            Ok(_) => panic!("step {k}: built although creation {k} was to fail"),
        };
        assert_eq!(held(&gpu), empty, "step {k} ({what}) failed: (objects, allocations) left behind");
        assert_eq!(gpu.handle_count(), 1, "step {k} ({what}) failed: something still holds the context");
        builds += 1;
    }
    // Nothing is left armed: whole constructions and their frames succeed
    // (at least one, and as many as make BUILDS in all).
    for _ in 0..BUILDS.saturating_sub(builds).max(1) {
        let mut renderer = Renderer::new(&gpu, &scene, options()).expect("renderer builds");
        renderer.render(&gpu, &Frame::at(&scene, Method::DBS, builds as f32)).expect("frame renders");
        renderer.read_colour(&gpu).expect("colour reads back");
        drop(renderer);
        assert_eq!(held(&gpu), empty, "build {builds}: a dropped renderer freed everything");
        builds += 1;
    }
    assert!(builds >= BUILDS);
    close(gpu);
}

/// A pipeline made on a frame's first use of a method can fail too: the
/// frame is refused, nothing is left behind, and the renderer goes on.
#[test]
fn a_pipeline_that_fails_on_first_use_leaves_the_renderer_usable() {
    let gpu = common::gpu();
    let scene = harbor();
    let mut renderer = Renderer::new(&gpu, &scene, RendererOptions::default()).expect("renderer builds");
    renderer.render(&gpu, &Frame::at(&scene, Method::DBS, 1.0)).expect("frame renders");
    assert_eq!(renderer.prepared_methods(), [Method::DBS], "only the method used is built");
    let before = held(&gpu);
    for k in 0..3 {
        gpu.fail_after(Some(k));
        let result = renderer.render(&gpu, &Frame::at(&scene, Method::MARCH, 1.0));
        gpu.fail_after(None);
        assert!(matches!(result, Err(Error::Injected(_))), "step {k}: {:?}", result.map(|s| s.id));
        assert_eq!(held(&gpu), before, "step {k}: a failed pipeline left something behind");
    }
    renderer.render(&gpu, &Frame::at(&scene, Method::MARCH, 1.0)).expect("the method builds once it can");
    assert_eq!(renderer.prepared_methods(), [Method::DBS, Method::MARCH]);
    renderer.render(&gpu, &Frame::at(&scene, Method::DBS, 2.0)).expect("and the first still renders");
    drop(renderer);
    close(gpu);
}

#[test]
fn the_device_outlives_the_objects_made_from_it() {
    let gpu = common::gpu();
    let log = gpu.validation_log();
    let scene = harbor();
    let mut renderer = Renderer::new(&gpu, &scene, RendererOptions::default()).expect("renderer builds");
    renderer.render(&gpu, &Frame::at(&scene, Method::DBS, 1.0)).expect("frame renders");
    let colour = renderer.read_colour(&gpu).expect("colour reads back");
    common::assert_finite(&colour);
    // The context is dropped first; the renderer keeps it alive.
    drop(gpu);
    assert!(!log.closed(), "the context was destroyed under the renderer");
    drop(renderer);
    assert!(log.closed(), "the last object took the context with it");
    let errors = log.errors();
    assert!(errors.is_empty(), "{} validation error(s), the first: {}", errors.len(), errors[0]);
}
