//! `waterline render`: one frame as a PNG, or an animation into a folder.

use std::path::Path;

use waterline::frame::Frame;
use waterline::method::WaveFilter;
use waterline::output;
use waterline::renderer::{Renderer, RendererOptions};
use waterline::views::MapScales;
use waterline::{Error, Method, Refraction, Result};

use super::{load_scene, open_gpu, GpuArgs};

#[allow(clippy::too_many_arguments)]
pub fn animate(
    scene_path: &Path,
    (methods, refraction, waves): (Vec<Method>, Refraction, WaveFilter),
    out: &Path,
    size: Option<[u32; 2]>,
    time: Option<f64>,
    frames: usize,
    fps: f64,
    layers: Option<&Path>,
    scales: MapScales,
    gpu_args: &GpuArgs,
) -> Result<()> {
    use waterline::animation::{self, AnimationOptions};
    if layers.is_some() {
        return Err(Error::InvalidParameter("--layers writes one frame's targets: leave it out with --frames".into()));
    }
    if out.extension().and_then(|e| e.to_str()).map(|e| e.eq_ignore_ascii_case("png")) == Some(true) {
        return Err(Error::InvalidParameter(format!(
            "--out {}: with --frames the output is a folder, for frame-0000.png... and animation.png",
            out.display()
        )));
    }
    if out.exists() && !out.is_dir() {
        return Err(Error::InvalidParameter(format!("--out {}: exists and is not a folder", out.display())));
    }
    // What needs no device is checked before one is opened.
    animation::check(&AnimationOptions {
        methods: methods.clone(),
        frames,
        fps,
        start: time.unwrap_or(0.0),
        scales,
        refraction,
        waves,
    })?;
    let (scene, start) = load_scene(scene_path, size, time)?;
    let options = AnimationOptions { methods, frames, fps, start, scales, refraction, waves };
    animation::check(&options)?;
    let gpu = open_gpu(gpu_args)?;
    let mut staged = output::Staged::protecting(&scene.inputs());
    let began = std::time::Instant::now();
    let every = frames.div_ceil(10).max(1);
    animation::render(&gpu, &scene, &options, out, &mut staged, &mut |done, total| {
        if done % every == 0 || done == total {
            eprintln!("waterline: frame {done}/{total} ({:.1} s)", began.elapsed().as_secs_f64());
        }
    })?;
    gpu.check_validation()?;
    staged.commit()?;
    let names: Vec<String> = options.methods.iter().map(|m| m.to_string()).collect();
    eprintln!(
        "waterline: {}/{{frame-0000..{:04}.png, {}}} ({}x{}, {}, t = {:.3} .. {:.3} s at {} fps) on {}",
        out.display(),
        frames - 1,
        animation::ANIMATION_NAME,
        scene.size[0],
        scene.size[1],
        names.join(" | "),
        start,
        animation::frame_time(&options, frames - 1),
        fps,
        gpu.info.name
    );
    Ok(())
}

#[allow(clippy::too_many_arguments)]
pub fn render(
    scene_path: &Path,
    (methods, refraction, waves): (Vec<Method>, Refraction, WaveFilter),
    out: &Path,
    size: Option<[u32; 2]>,
    time: Option<f64>,
    layers: Option<&Path>,
    scales: MapScales,
    gpu_args: &GpuArgs,
) -> Result<()> {
    if methods.len() > 2 {
        return Err(Error::InvalidParameter(format!("--compare takes two methods; {} given", methods.len())));
    }
    if out.extension().and_then(|e| e.to_str()).map(|e| e.eq_ignore_ascii_case("png")) != Some(true) {
        return Err(Error::InvalidParameter(format!("--out {}: the output must be a .png file", out.display())));
    }
    // An output never replaces an input.
    if let (Ok(a), Ok(b)) = (std::fs::canonicalize(out), std::fs::canonicalize(scene_path)) {
        if a == b {
            return Err(Error::InvalidParameter(format!("--out {}: that is the scene file", out.display())));
        }
    }
    let (scene, time) = load_scene(scene_path, size, time)?;
    let gpu = open_gpu(gpu_args)?;
    // Only what this command uses is built: the water pipelines of its methods.
    let options = RendererOptions { methods: methods.clone(), scales, ..Default::default() };
    let mut renderer = Renderer::new(&gpu, &scene, options)?;
    let mut pictures = Vec::new();
    let mut stats = None;
    for &method in &methods {
        let frame = Frame::at(&scene, method, time as f32).with_refraction(refraction).with_waves(waves);
        stats = Some(renderer.render(&gpu, &frame)?);
        let colour = renderer.read_colour(&gpu)?;
        colour.check_finite()?;
        pictures.push(output::picture_image(&colour, &scene.picture));
    }
    let stats = stats.expect("a method");
    let picture = match pictures.as_slice() {
        [left, right] => output::side_by_side(left, right),
        _ => pictures.pop().expect("a method"),
    };
    let method = methods.iter().map(|m| m.to_string()).collect::<Vec<_>>().join(" | ");
    let mut layer_images = Vec::new();
    if layers.is_some() {
        let sky = renderer.layout().sky_distance;
        let reflection = renderer.read_reflection_map(&gpu)?;
        let refraction = renderer.read_refraction_map(&gpu)?;
        let normals = renderer.read_normal_map(&gpu)?;
        let fresnel = renderer.read_fresnel_table(&gpu)?;
        for image in [&reflection, &refraction, &normals, &fresnel] {
            image.check_finite()?;
        }
        layer_images = vec![
            ("reflection-colour.png", output::picture_image(&reflection, &scene.picture)),
            ("reflection-distance.png", output::distance_image(&reflection, sky)),
            ("refraction-colour.png", output::picture_image(&refraction, &scene.picture)),
            ("refraction-path.png", output::distance_image(&refraction, sky)),
            ("normal-map.png", output::normal_image(&normals)),
            ("fresnel-table.png", output::fresnel_plot(&fresnel)),
        ];
    }
    // Every output is staged, and put in place only once all are written
    // and validation has passed.
    let mut staged = output::Staged::protecting(&scene.inputs());
    if let Some(dir) = layers {
        for (name, image) in &layer_images {
            staged.png(&dir.join(name), image)?;
        }
    }
    staged.png(out, &picture)?;
    gpu.check_validation()?;
    staged.commit()?;
    let (reflection_size, refraction_size) = (renderer.layout().reflection_size, renderer.layout().refraction_size);
    eprintln!(
        "waterline: {} ({}x{}, {method}) on {}: {:.1} ms; triangles drawn: reflection {}, refraction {}, main {}, \
         water {}; maps: reflection {}x{}, refraction {}x{}",
        out.display(),
        scene.size[0],
        scene.size[1],
        gpu.info.name,
        stats.wall_ms,
        stats.reflection_triangles,
        stats.refraction_triangles,
        stats.main_triangles,
        stats.water_triangles,
        reflection_size.width,
        reflection_size.height,
        refraction_size.width,
        refraction_size.height
    );
    Ok(())
}
