//! Animation output: a scene rendered frame by frame along its paths, each
//! frame written as a PNG and all of them as one animated PNG (APNG:
//! lossless, so no palette dithering adds a flicker of its own). With two
//! methods, each frame shows them side by side at the same instant.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::frame::Frame;
use crate::gpu::Gpu;
use crate::method::Method;
use crate::output::{self, Staged};
use crate::renderer::{Renderer, RendererOptions};
use crate::scene::Scene;
use crate::views::MapScales;

/// The most frames one animation holds.
pub const MAX_FRAMES: usize = 100_000;

/// What to render.
#[derive(Clone, Debug)]
pub struct AnimationOptions {
    /// One method, or two side by side (left, right).
    pub methods: Vec<Method>,
    pub frames: usize,
    /// Frames per second of path time (and of playback).
    pub fps: f64,
    /// Path time of the first frame, seconds.
    pub start: f64,
    /// The maps' sizes (`RendererOptions::scales`).
    pub scales: MapScales,
    /// The refraction lookup of every frame.
    pub refraction: crate::method::Refraction,
    /// The wave filter of every frame.
    pub waves: crate::method::WaveFilter,
}

/// The name of frame `i`'s PNG.
pub fn frame_name(i: usize) -> String {
    format!("frame-{i:04}.png")
}

/// The animated PNG's name.
pub const ANIMATION_NAME: &str = "animation.png";

/// The path time of frame `i`.
pub fn frame_time(options: &AnimationOptions, i: usize) -> f64 {
    options.start + i as f64 / options.fps
}

/// Checks what can be checked before a device is opened.
pub fn check(options: &AnimationOptions) -> Result<()> {
    if options.frames == 0 || options.frames > MAX_FRAMES {
        return Err(Error::InvalidParameter(format!("--frames {}: give 1..{MAX_FRAMES} frames", options.frames)));
    }
    if !(options.fps.is_finite() && options.fps > 0.0 && options.fps <= 1000.0) {
        return Err(Error::InvalidParameter(format!("--fps {}: give a rate above 0 and at most 1000", options.fps)));
    }
    if !options.start.is_finite() {
        return Err(Error::InvalidParameter(format!("--time {}: not a finite number", options.start)));
    }
    if options.methods.is_empty() || options.methods.len() > 2 {
        return Err(Error::InvalidParameter(format!(
            "--compare takes two methods (left,right); {} given",
            options.methods.len()
        )));
    }
    let end = frame_time(options, options.frames - 1);
    if !end.is_finite() || end.abs() > 1e9 {
        return Err(Error::InvalidParameter(format!("the animation would end at t = {end:e} s, beyond 1e9 s")));
    }
    Ok(())
}

/// Renders the animation into `dir`, staged: frame PNGs and the APNG
/// appear only once every frame has been rendered and written. Progress
/// goes to `progress` (a line every few frames).
pub fn render(
    gpu: &Gpu,
    scene: &Scene,
    options: &AnimationOptions,
    dir: &Path,
    staged: &mut Staged,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<()> {
    check(options)?;
    let renderer_options =
        RendererOptions { methods: options.methods.clone(), scales: options.scales, ..Default::default() };
    let mut renderer = Renderer::new(gpu, scene, renderer_options)?;
    let (width, height) = {
        let [w, h] = scene.size;
        if options.methods.len() == 2 {
            (2 * w + output::SIDE_BY_SIDE_GAP, h)
        } else {
            (w, h)
        }
    };
    let apng_path = dir.join(ANIMATION_NAME);
    let file = staged.create(&apng_path)?;
    let mut apng = Apng::new(BufWriter::new(file), width, height, options.frames as u32, options.fps)
        .map_err(|e| apng_error(&apng_path, e))?;
    for i in 0..options.frames {
        let time = frame_time(options, i);
        let mut images = Vec::new();
        for &method in &options.methods {
            renderer.render(
                gpu,
                &Frame::at(scene, method, time as f32).with_refraction(options.refraction).with_waves(options.waves),
            )?;
            let colour = renderer.read_colour(gpu)?;
            colour.check_finite()?;
            images.push(output::picture_image(&colour, &scene.picture));
        }
        let image = match images.as_slice() {
            [left, right] => output::side_by_side(left, right),
            _ => images.pop().expect("one method"),
        };
        staged.series_png(dir, frame_name, i, &image)?;
        apng.frame(&image).map_err(|e| apng_error(&apng_path, e))?;
        progress(i + 1, options.frames);
    }
    apng.finish().map_err(|e| apng_error(&apng_path, e))
}

fn apng_error(path: &PathBuf, e: png::EncodingError) -> Error {
    match e {
        png::EncodingError::IoError(source) => Error::Io { path: path.clone(), source },
        other => Error::input(path, format!("cannot write the animated PNG: {other}")),
    }
}

/// An animated PNG written frame by frame, so that no more than one frame
/// is held at a time.
struct Apng<W: Write> {
    writer: png::Writer<W>,
}

impl<W: Write> Apng<W> {
    fn new(out: W, width: u32, height: u32, frames: u32, fps: f64) -> std::result::Result<Self, png::EncodingError> {
        let mut encoder = png::Encoder::new(out, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        // Plays forever.
        encoder.set_animated(frames, 0)?;
        // The delay is a fraction of u16s: a millisecond's precision.
        let delay_ms = (1000.0 / fps).round().clamp(1.0, u16::MAX as f64) as u16;
        encoder.set_frame_delay(delay_ms, 1000)?;
        Ok(Apng { writer: encoder.write_header()? })
    }

    fn frame(&mut self, image: &image::RgbImage) -> std::result::Result<(), png::EncodingError> {
        self.writer.write_image_data(image.as_raw())
    }

    fn finish(self) -> std::result::Result<(), png::EncodingError> {
        self.writer.finish()
    }
}
