//! What a capture (RenderDoc, Nsight) shows of a frame: every pass inside a
//! debug label named as the paper's section 4 names it, the labels balanced
//! in every command buffer, and every object the frame's setup makes
//! named. On lavapipe with validation, which provides VK_EXT_debug_utils.

use crate::common;

use waterline::frame::Frame;
use waterline::gpu::commands::{label, submit_once};
use waterline::gpu::labels::Label;
use waterline::renderer::{Renderer, RendererOptions};
use waterline::Method;

/// The labels of one frame with the analysis output, outermost first: the
/// main view in two render passes, the objects and the sky, then the water.
const FRAME_LABELS: [&str; 11] = [
    "frame (dbs)",
    "reflection map",
    "refraction map",
    "waves: height map",
    "waves: normal map",
    "main view",
    "main view: objects",
    "main view: sky",
    "main view: water over the opaque scene",
    "water surface (dbs)",
    "analysis output (dbs)",
];

/// The same for a screen-space method: with the copy of the opaque scene
/// between the two render passes.
const SCREEN_SPACE_FRAME_LABELS: [&str; 12] = [
    "frame (ssr)",
    "reflection map",
    "refraction map",
    "waves: height map",
    "waves: normal map",
    "main view",
    "main view: objects",
    "main view: sky",
    "opaque scene copy",
    "main view: water over the opaque scene",
    "water surface (ssr)",
    "analysis output (ssr)",
];

#[test]
fn a_frame_is_recorded_inside_balanced_labels_named_as_section_4() {
    let gpu = common::gpu();
    let mut scene = common::bundled("harbor");
    scene.set_size([96, 64]).expect("a small size");
    let mut renderer =
        Renderer::new(&gpu, &scene, RendererOptions { analysis: true, ..Default::default() }).expect("renderer builds");
    renderer.render(&gpu, &Frame::at(&scene, Method::DBS, 0.5)).expect("frame 0 renders");
    let before = gpu.label_stats();
    assert!(before.begun > 0, "no debug label was recorded: does the validation layer offer VK_EXT_debug_utils?");
    renderer.render(&gpu, &Frame::at(&scene, Method::DBS, 1.0)).expect("frame 1 renders");
    let after = gpu.label_stats();
    // One frame: exactly its labels, each begun once and ended.
    assert_eq!(after.begun - before.begun, FRAME_LABELS.len(), "labels of one frame: {after:?}");
    assert_eq!(after.ended - before.ended, FRAME_LABELS.len(), "labels ended in one frame: {after:?}");
    for name in FRAME_LABELS {
        assert!(after.names.iter().any(|n| n == name), "no label '{name}' in {:?}", after.names);
    }
    let ssr: Method = "ssr".parse().expect("the ssr method");
    renderer.render(&gpu, &Frame::at(&scene, ssr, 1.0)).expect("a screen-space frame renders");
    let screen_space = gpu.label_stats();
    assert_eq!(screen_space.begun - after.begun, SCREEN_SPACE_FRAME_LABELS.len(), "{screen_space:?}");
    assert_eq!(screen_space.ended - after.ended, SCREEN_SPACE_FRAME_LABELS.len(), "{screen_space:?}");
    for name in SCREEN_SPACE_FRAME_LABELS {
        assert!(screen_space.names.iter().any(|n| n == name), "no label '{name}' in {:?}", screen_space.names);
    }
    // Filtered waves make the slope moments' mip chain, and those that blur
    // the reflection its mip chain too.
    let lean = Frame::at(&scene, Method::DBS, 1.0).with_waves(waterline::method::WaveFilter::LEAN);
    renderer.render(&gpu, &lean).expect("a frame with filtered waves renders");
    let filtered = gpu.label_stats();
    assert_eq!(filtered.begun - screen_space.begun, FRAME_LABELS.len() + 2, "{filtered:?}");
    for name in ["waves: slope moments", "reflection mips"] {
        assert!(filtered.names.iter().any(|n| n == name), "no label '{name}' in {:?}", filtered.names);
    }
    renderer.read_colour(&gpu).expect("colour reads back");
    let stats = gpu.label_stats();
    for name in ["fresnel table", "readback: main view colour"] {
        assert!(stats.names.iter().any(|n| n == name), "no label '{name}' in {:?}", stats.names);
    }
    assert!(stats.names.iter().any(|n| n.starts_with("upload: ")), "no upload label in {:?}", stats.names);
    assert_eq!(stats.begun, stats.ended, "labels begun and ended: {stats:?}");
    assert_eq!(stats.open, 0, "labels still open: {stats:?}");
    assert_eq!(stats.left_open, 0, "command buffers submitted with a label open: {stats:?}");
    drop(renderer);
    common::finish(&gpu);
}

#[test]
fn a_label_left_open_at_submission_is_caught() {
    let gpu = common::gpu();
    submit_once(&gpu, |cmd| {
        label(&gpu, cmd, "closed", || ());
        // A label whose end is never recorded (its guard forgotten).
        std::mem::forget(Label::begin(&gpu, cmd, "left open"));
        Ok(())
    })
    .expect("the commands run");
    let stats = gpu.label_stats();
    assert_eq!((stats.begun, stats.ended), (2, 1), "{stats:?}");
    assert_eq!(stats.left_open, 1, "the open label was not caught: {stats:?}");
    assert_eq!(stats.open, 0, "the submitted command buffer's labels are forgotten: {stats:?}");
    // A balanced one after it is not counted.
    submit_once(&gpu, |cmd| {
        label(&gpu, cmd, "balanced", || ());
        Ok(())
    })
    .expect("the commands run");
    assert_eq!(gpu.label_stats().left_open, 1);
}

#[test]
fn every_object_a_renderer_and_its_frames_make_is_named() {
    let gpu = common::gpu();
    let mut scene = common::bundled("marina");
    scene.set_size([128, 72]).expect("a small size");
    let (made_before, named_before) = gpu.naming_counts();
    let mut renderer = Renderer::new(
        &gpu,
        &scene,
        RendererOptions { analysis: true, floor: true, methods: vec![Method::TYPICAL], ..Default::default() },
    )
    .expect("renderer builds");
    // A method's pipeline made on its first frame, a readback made on first use.
    renderer.render(&gpu, &Frame::at(&scene, Method::DBS, 0.0)).expect("frame renders");
    renderer.read_colour(&gpu).expect("colour reads back");
    renderer.read_normal_map(&gpu).expect("normal map reads back");
    let (made, named) = gpu.naming_counts();
    let (made, named) = (made - made_before, named - named_before);
    assert!(made > 50, "only {made} objects made");
    assert_eq!(named, made, "{made} objects made, {named} named");
    drop(renderer);
    common::finish(&gpu);
}

/// The counts above see what the gpu layer makes; this sees that nothing
/// else makes Vulkan objects: no `create_*` or `allocate_*` call on a device
/// outside `crates/gpu/src/`.
#[test]
fn only_the_gpu_layer_makes_vulkan_objects() {
    fn sources(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
        for entry in std::fs::read_dir(dir).expect("read src") {
            let path = entry.expect("an entry").path();
            if path.is_dir() {
                sources(&path, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }
    let src = common::repo().join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    let mut found = Vec::new();
    for file in files.iter().filter(|f| !f.starts_with(src.join("gpu"))) {
        let text = std::fs::read_to_string(file).expect("read a source file");
        for (i, line) in text.lines().enumerate() {
            if [
                "device.create_",
                "device.allocate_",
                "device().create_",
                ".create_graphics_pipelines",
                "create_swapchain",
            ]
            .iter()
            .any(|call| line.contains(call))
            {
                found.push(format!("{}:{}: {}", file.display(), i + 1, line.trim()));
            }
        }
    }
    assert!(found.is_empty(), "Vulkan objects made outside the gpu layer (unnamed, uncounted):\n{}", found.join("\n"));
}
