//! The refraction lookups against the truth (issue "The surface as engines
//! ship it", part 1). At each water pixel's centre the whole-frame tracer
//! follows T' = refract(E, N', 1/n) to the underwater geometry: the point
//! it meets, the path length to it and the attenuated radiance. Each
//! refraction lookup is rendered with DBS's reflection, its analysis output
//! saying where it read the refraction map and over which path it
//! attenuated, and is judged by:
//! - its lookup error: output pixels between where it read and where the
//!   true hit shows (over pixels whose T' meets geometry);
//! - the error of its path length against the true one, relative;
//! - the underwater colour it makes (the map's colour where it read,
//!   attenuated over its path) against the traced one, FLIP;
//! - the whole picture against the supersampled reference, FLIP.

use glam::{Vec2, Vec3, Vec4};
use rayon::prelude::*;
use serde::Serialize;

use super::metrics::{flip_over, PictureError};
use super::truth::TracedFrame;
use super::ErrorSummary;
use waterline::error::{Error, Result};
use waterline::frame::Frame;
use waterline::gpu::Gpu;
use waterline::method::Refraction;
use waterline::optics;
use waterline::output;
use waterline::renderer::Renderer;
use waterline::scene::Scene;

/// The true refracted ray at one water pixel's centre.
pub(super) struct RefractionTruth {
    /// Where its hit shows in the main view (uv), and the path length to it;
    /// None where T' meets nothing.
    hit: Option<(Vec2, f32)>,
    /// The attenuated underwater radiance along it, clamped to 0..1.
    radiance: Vec3,
}

/// The truth at each of `base`'s water pixels.
fn truths(base: &TracedFrame, scene: &Scene) -> Vec<RefractionTruth> {
    let whole = base.whole(scene);
    let views = &base.views;
    let inverse_view_proj = views.view_proj.inverse();
    base.pixels
        .par_iter()
        .map(|&(x, y)| {
            let dir = whole.eye_direction(inverse_view_proj, Vec2::new(x as f32 + 0.5, y as f32 + 0.5));
            let Some(met) = base.surface.meet(dir) else {
                return RefractionTruth { hit: None, radiance: scene.water.colour };
            };
            let wave_normal = whole.wave_normal_at(met.rest);
            let refracted = whole.refracted(met.point, dir.as_vec3(), wave_normal);
            let hit = refracted
                .hit
                .map(|(at, path)| (optics::clip_to_uv(views.view_proj * Vec4::from((at.as_vec3(), 1.0))), path as f32));
            RefractionTruth { hit, radiance: refracted.radiance.clamp(Vec3::ZERO, Vec3::ONE) }
        })
        .collect()
}

/// One refraction lookup's errors, pooled over viewpoints.
#[derive(Default)]
pub(super) struct RefractionTally {
    errors_px: Vec<f64>,
    path_errors: Vec<f64>,
    path_signed_sum: f64,
    colour_sum: f64,
    colour_pixels: usize,
    picture: PictureError,
    centre: PictureError,
}

/// What the report says of one refraction lookup.
#[derive(Clone, Debug, Serialize)]
pub struct RefractionFigures {
    /// Output pixels between where it read the refraction map and where
    /// the true hit of T' shows.
    pub lookup_error_px: ErrorSummary,
    /// |path - true path| / true path, of the path it attenuated over.
    pub path_error: ErrorSummary,
    /// The mean of (path - true path) / true path: above 0, too long.
    pub path_bias: f64,
    /// FLIP of the underwater colour it makes against the traced one.
    pub refraction_flip_mean: f64,
    /// FLIP of the whole picture (DBS's reflection) against the reference.
    pub picture_flip_mean: f64,
    pub picture_flip_p95: f64,
    pub centre_flip_mean: f64,
    /// The water pass's time over `bend`'s, paired by round (median and
    /// 95 % interval).
    pub water_ratio_to_bend: crate::stats::Ratio,
    /// Whether its water shader (with DBS) fits the ps_2_0 budget.
    pub shader_model: String,
}

impl RefractionTally {
    pub(super) fn add(&mut self, other: RefractionTally) {
        self.errors_px.extend(other.errors_px);
        self.path_errors.extend(other.path_errors);
        self.path_signed_sum += other.path_signed_sum;
        self.colour_sum += other.colour_sum;
        self.colour_pixels += other.colour_pixels;
        self.picture.add(&other.picture);
        self.centre.add(&other.centre);
    }

    pub(super) fn figures(&self, water_ratio_to_bend: crate::stats::Ratio, shader_model: String) -> RefractionFigures {
        RefractionFigures {
            lookup_error_px: super::metrics::summary(&self.errors_px),
            path_error: super::metrics::summary(&self.path_errors),
            path_bias: self.path_signed_sum / self.path_errors.len().max(1) as f64,
            refraction_flip_mean: self.colour_sum / self.colour_pixels.max(1) as f64,
            picture_flip_mean: self.picture.mean(),
            picture_flip_p95: self.picture.p95(),
            centre_flip_mean: self.centre.mean(),
            water_ratio_to_bend,
            shader_model,
        }
    }
}

/// Every one of `refractions` measured at `base`'s frame, with the traced
/// underwater colour staged as `refraction-traced.png` (none: nothing).
pub(super) fn measure_every(
    gpu: &Gpu,
    scene: &Scene,
    renderer: &mut Renderer,
    base: &TracedFrame,
    refractions: &[Refraction],
    (out, staged): (&std::path::Path, &mut output::Staged),
) -> Result<Vec<(Refraction, RefractionTally)>> {
    if refractions.is_empty() {
        return Ok(Vec::new());
    }
    let truths = truths(base, scene);
    let traced = truth_image(base, &truths);
    let mut tallies = Vec::new();
    for &r in refractions {
        tallies.push((r, measure(gpu, scene, renderer, base, (&truths, &traced), r, (out, &mut *staged))?));
    }
    staged.png(&out.join("refraction-traced.png"), &traced)?;
    Ok(tallies)
}

/// Each refraction lookup's errors pooled over the viewpoints, and its
/// water pass timed against `bend`'s at the first viewpoint.
pub(super) fn figures(
    gpu: &Gpu,
    renderer: &mut Renderer,
    options: &super::TradeoffOptions,
    measured: &mut [super::Measured],
) -> Result<std::collections::BTreeMap<String, RefractionFigures>> {
    let mut figures = std::collections::BTreeMap::new();
    if options.refractions.is_empty() {
        return Ok(figures);
    }
    let ratios = timing(gpu, renderer, &measured[0].frame, &options.refractions, options.frames)?;
    let budgets = waterline_shader_analysis::sm2::water_variants().map_err(|e| Error::Unsupported(e.to_string()))?;
    for (n, (&r, ratio)) in options.refractions.iter().zip(ratios).enumerate() {
        let mut pooled = RefractionTally::default();
        for m in measured.iter_mut() {
            pooled.add(std::mem::take(&mut m.refractions[n].1));
        }
        let module = r.fragment_shader(waterline::method::Method::DBS);
        let verdict = budgets.iter().find(|b| b.module == module).map(|b| b.verdict().to_string());
        figures.insert(r.name().to_string(), pooled.figures(ratio, verdict.unwrap_or_else(|| "unknown".into())));
    }
    Ok(figures)
}

/// `refraction`'s errors at `base`'s frame (rendered with DBS), against
/// `truths` (and their `truth_image`); its underwater colours staged as
/// `refraction-<name>.png`.
fn measure(
    gpu: &Gpu,
    scene: &Scene,
    renderer: &mut Renderer,
    base: &TracedFrame,
    (truths, truth_image): (&[RefractionTruth], &image::RgbImage),
    refraction: Refraction,
    (out, staged): (&std::path::Path, &mut output::Staged),
) -> Result<RefractionTally> {
    let mut frame: Frame = base.frame.clone().with_refraction(refraction);
    frame.lookup.analyse_refraction = true;
    renderer.render(gpu, &frame)?;
    let analysis = renderer.read_analysis(gpu)?.ok_or_else(|| Error::Unsupported("no analysis target".into()))?;
    analysis.check_finite()?;
    let picture = output::picture_image(&renderer.read_colour(gpu)?, &scene.picture);
    let views = &base.views;
    let (width, height) = (views.output_size.width, views.output_size.height);
    let size = Vec2::new(width as f32, height as f32);
    let water = &scene.water;
    let mut tally = RefractionTally {
        picture: PictureError::of(&base.reference, &picture, &base.pixels),
        centre: PictureError::of(&base.centre, &picture, &base.pixels),
        ..Default::default()
    };
    let mut lookup_colour = vec![[0u8; 3]; (width * height) as usize];
    for (&(x, y), truth) in base.pixels.iter().zip(truths) {
        let [u, v, path, _] = analysis.at(x, y);
        let uv = Vec2::new(u, v);
        // The colour this lookup makes, as water.frag makes it.
        let transmitted = (-water.density * path as f64).exp() as f32;
        let underwater = water.colour.lerp(base.refraction.bilinear(uv, false).truncate(), transmitted);
        let i = (y * width + x) as usize;
        lookup_colour[i] = underwater.clamp(Vec3::ZERO, Vec3::ONE).to_array().map(output::srgb8);
        if let Some((true_uv, true_path)) = truth.hit {
            tally.errors_px.push(((uv - true_uv) * size).length() as f64);
            let relative = (path as f64 - true_path as f64) / (true_path as f64).max(1e-6);
            tally.path_errors.push(relative.abs());
            tally.path_signed_sum += relative;
        }
    }
    let lookup_image = image::RgbImage::from_raw(width, height, lookup_colour.concat()).expect("sized buffer");
    tally.colour_sum = flip_over(truth_image, &lookup_image, &base.pixels) * base.pixels.len() as f64;
    tally.colour_pixels = base.pixels.len();
    staged.png(&out.join(format!("refraction-{refraction}.png")), &lookup_image)?;
    Ok(tally)
}

/// The traced underwater colours of `base`'s water pixels, as an image.
fn truth_image(base: &TracedFrame, truths: &[RefractionTruth]) -> image::RgbImage {
    let (width, height) = (base.views.output_size.width, base.views.output_size.height);
    let mut colour = vec![[0u8; 3]; (width * height) as usize];
    for (&(x, y), truth) in base.pixels.iter().zip(truths) {
        colour[(y * width + x) as usize] = truth.radiance.to_array().map(output::srgb8);
    }
    image::RgbImage::from_raw(width, height, colour.concat()).expect("sized buffer")
}

/// Each refraction lookup's water pass against `bend`'s, `frames` rounds
/// of every lookup at `frame` (after one discarded round): the per-round
/// ratios' median and 95 % interval.
fn timing(
    gpu: &Gpu,
    renderer: &mut Renderer,
    frame: &Frame,
    refractions: &[Refraction],
    frames: usize,
) -> Result<Vec<crate::stats::Ratio>> {
    let mut every = vec![Refraction::BEND];
    every.extend(refractions.iter().copied().filter(|r| *r != Refraction::BEND));
    let variants: Vec<Frame> = every.iter().map(|&r| frame.clone().with_refraction(r)).collect();
    let ratios = super::timing::against_first(gpu, renderer, &variants, frames)?;
    Ok(refractions.iter().map(|r| ratios[every.iter().position(|e| e == r).expect("measured")].0.clone()).collect())
}
