//! Shared by the GPU tests: a validated context, scenes, and readback checks.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use waterline::frame::Frame;
use waterline::gpu::readback::FloatImage;
use waterline::gpu::{Gpu, GpuOptions};
use waterline::renderer::{Renderer, RendererOptions};
use waterline::scene::Scene;
use waterline::Method;

/// The repository's root: the folder above the test's crate that holds the
/// bundled scenes (the command line's crate is the root itself).
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .find(|dir| dir.join("assets/scenes").is_dir())
        .expect("the repository root, with assets/scenes")
        .to_path_buf()
}

/// A context with the Khronos validation layer and synchronization
/// validation on; `finish` fails the test on any validation error.
pub fn gpu() -> Gpu {
    init_logging();
    Gpu::new(&GpuOptions { validate: true, ..Default::default() }).expect("a Vulkan device with the validation layer")
}

pub fn finish(gpu: &Gpu) {
    let errors = gpu.validation_errors();
    assert!(errors.is_empty(), "{} validation error(s), the first: {}", errors.len(), errors[0]);
    let labels = gpu.label_stats();
    assert_eq!(labels.left_open, 0, "command buffers submitted with a debug label left open: {labels:?}");
}

/// What the library logs (validation messages, gpu-allocator's leak
/// report) printed as the test's output: warnings and errors unless
/// `RUST_LOG` says otherwise. Once per test binary; later calls do nothing.
pub fn init_logging() {
    let _ =
        env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).is_test(true).try_init();
}

pub fn bundled(name: &str) -> Scene {
    Scene::load(&repo().join("assets/scenes").join(format!("{name}.toml"))).expect("bundled scene loads")
}

/// A scene from TOML text; model paths are relative to `tests/`.
pub fn inline_scene(name: &str, text: &str) -> Scene {
    Scene::from_toml(&repo().join("tests").join(format!("{name}.toml")), text).expect("test scene is valid")
}

/// The common parts of a test scene: sun, sky and camera; water and objects follow.
pub fn scene_header(camera_position: [f64; 3], target: [f64; 3], size: [u32; 2]) -> String {
    format!(
        r#"
[camera]
position = {camera_position:?}
target = {target:?}
fov_y_degrees = 50.0
size = {size:?}

[sun]
direction = [0.3, 0.8, 0.4]
colour = [1.0, 0.95, 0.85]
ambient = [0.25, 0.3, 0.35]

[sky]
zenith = [0.18, 0.35, 0.7]
horizon = [0.7, 0.8, 0.9]
"#
    )
}

/// Water at y = 0, 200 m across, with the given `[[water.waves]]` text.
pub fn water(waves: &str) -> String {
    format!(
        r#"
[water]
height = 0.0
grid = [64, 64]
tile = 24.0
colour = [0.02, 0.12, 0.14]
density = 0.35
ior = 1.333
typical_k = 1.2
{waves}
"#
    )
}

pub const HARBOR_WAVES: &str = r#"
[[water.waves]]
amplitude = 0.05
wavelength = 4.0
direction_degrees = 20.0
[[water.waves]]
amplitude = 0.03
wavelength = 2.5
direction_degrees = 75.0
[[water.waves]]
amplitude = 0.02
wavelength = 1.7
direction_degrees = 140.0
"#;

pub fn object(name: &str, model: &str, position: [f64; 3], scale: [f64; 3], colour: [f64; 3]) -> String {
    format!(
        r#"
[[objects]]
name = "{name}"
model = "../assets/models/{model}.obj"
position = {position:?}
scale = {scale:?}
colour = {colour:?}
"#
    )
}

/// Renders one frame of `scene` with `method` and returns the renderer for readback.
pub fn render(gpu: &Gpu, scene: &Scene, method: Method, analysis: bool) -> Renderer {
    let mut renderer =
        Renderer::new(gpu, scene, RendererOptions { analysis, ..Default::default() }).expect("renderer builds");
    renderer.render(gpu, &Frame::at(scene, method, 1.5)).expect("frame renders");
    renderer
}

/// A copy of `scene` scaled by `scale` about the origin, then moved by
/// `offset`: camera, water (waves, tile and attenuation with it) and objects.
/// The waves are fixed in world space: an offset that is not a whole number
/// of tiles moves them against the objects.
pub fn transformed(scene: &Scene, scale: f64, offset: glam::DVec3) -> Scene {
    let mut s = scene.clone();
    let map = |p: glam::DVec3| p * scale + offset;
    s.camera.position = map(s.camera.position);
    s.camera.target = map(s.camera.target);
    s.water.height = s.water.height * scale + offset.y;
    s.water.tile *= scale;
    s.water.density /= scale;
    for wave in &mut s.water.waves {
        wave.amplitude *= scale;
        wave.wave_vector /= scale;
        // The angular frequency is kept, so that a frame at the same time
        // shows the same waves.
    }
    let transform = glam::DMat4::from_translation(offset) * glam::DMat4::from_scale(glam::DVec3::splat(scale));
    for o in &mut s.objects {
        o.transform = transform * o.transform;
        o.bounds.min = map(o.bounds.min);
        o.bounds.max = map(o.bounds.max);
    }
    s
}

/// Fails if any texel is NaN or infinite.
pub fn assert_finite(image: &FloatImage) {
    let n = image.non_finite_count();
    assert_eq!(n, 0, "{} holds {n} non-finite values", image.name);
}

pub fn write_debug_png(path: &Path, image: &image::RgbImage) {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).ok();
    }
    image.save(path).expect("write test output PNG");
}

/// The mean absolute difference of two 8-bit images' channels, in levels of 255.
pub fn mean_abs_difference(a: &image::RgbImage, b: &image::RgbImage) -> f64 {
    let sum: u64 = a.as_raw().iter().zip(b.as_raw()).map(|(x, y)| (*x as i64 - *y as i64).unsigned_abs()).sum();
    sum as f64 / a.as_raw().len() as f64
}

/// The band along a waterline: water pixels whose unperturbed lookup sees
/// geometry within this distance (d at uv0), i.e. close to an object's base.
pub const BAND_DISTANCE: f32 = 0.6;

/// From an analysis readback: (pixels in the band, of which the lookup
/// sampled sky), the gap between an object and its reflection.
pub fn gap_count(analysis: &FloatImage, sky: f32) -> (usize, usize) {
    let mut band = 0;
    let mut gaps = 0;
    for t in &analysis.texels {
        let (looked_up, unperturbed) = (t[2], t[3]);
        if unperturbed > 0.0 && unperturbed < BAND_DISTANCE {
            band += 1;
            if looked_up >= sky * 0.999 {
                gaps += 1;
            }
        }
    }
    (band, gaps)
}

/// NVIDIA's FLIP between two images: the mean error and its heat map (as
/// wgpu's tests compare images).
pub fn flip(reference: &image::RgbImage, actual: &image::RgbImage) -> (f32, image::RgbImage) {
    let (w, h) = reference.dimensions();
    let reference = nv_flip::FlipImageRgb8::with_data(w, h, reference.as_raw());
    let test = nv_flip::FlipImageRgb8::with_data(w, h, actual.as_raw());
    let error = nv_flip::flip(reference, test, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let mean = nv_flip::FlipPool::from_image(&error).mean();
    let heat = error.apply_color_lut(&nv_flip::magma_lut());
    (mean, image::RgbImage::from_raw(w, h, heat.to_vec()).expect("FLIP heat map has the image's size"))
}

/// For each method, (band pixels, of which the lookup sampled sky) in an
/// analysis render of `scene`, printed with `what` names the object.
pub fn gap_counts(gpu: &Gpu, scene: &Scene, methods: &[Method], what: &str) -> Vec<(usize, usize)> {
    methods
        .iter()
        .map(|&method| {
            let renderer = render(gpu, scene, method, true);
            let analysis = renderer.read_analysis(gpu).expect("analysis").expect("analysis was asked for");
            assert_finite(&analysis);
            let (band, gaps) = gap_count(&analysis, renderer.views().sky_distance);
            println!("{method}: {gaps} of {band} pixels along the {what}'s waterline sample sky");
            (band, gaps)
        })
        .collect()
}

/// Runs `command` to its end, and once more if a signal killed it; a second
/// death is returned, and fails the caller's check as the first would have.
/// One clean-clone CI run of the trade-off died so, with nothing on stderr:
/// a stack-segment trap on the main thread inside libstdc++ (std::string's
/// move constructor, per dmesg), which the project's Rust does not call;
/// 80 runs of the same command here, two at a time, did not repeat it.
pub fn output_past_one_crash(command: &mut std::process::Command) -> std::process::Output {
    let output = command.output().expect("the command runs");
    if output.status.code().is_some() {
        return output;
    }
    eprintln!("{command:?} died ({}); running it once more", output.status);
    command.output().expect("the command runs")
}
