//! The wave filters against the truth (issue "The surface as engines ship
//! it", part 2). Each filter is rendered with DBS's reflection and the
//! default refraction, and its picture judged against the supersampled
//! reference, which integrates each pixel's footprint over the
//! full-resolution normal map (its rays each read the level-0 normals where
//! they meet the water, never a filtered normal):
//! - the picture's FLIP over all the water, and over the far water alone,
//!   the pixels whose footprint spans `FAR_TEXELS` texels of the normal map
//!   or more, where the unfiltered map aliases;
//! - the far water's mean radiance over the reference's (energy: the mean
//!   normal alone makes it mirror-bright or dark, the variance should not);
//! - the picture's HDR-FLIP over the water (`lab::hdr_flip`);
//! - where the scene has a sun glint, over the glint's pixels (where the
//!   reference's glint is at least `GLINT_SHARE` of its radiance), the
//!   HDR-FLIP and the radiance's luminance over the reference's: how much
//!   of the glint's light and shape the filter keeps;
//! - with `--flicker`, its frame-to-frame change over the reference's;
//! - its water pass's time over the unfiltered one's, paired by round.

use glam::{Vec2, Vec3, Vec4};
use serde::Serialize;

use super::flicker::{Flicker, FrameState};
use super::metrics::PictureError;
use super::truth::TracedFrame;
use waterline::error::{Error, Result};
use waterline::frame::Frame;
use waterline::gpu::Gpu;
use waterline::method::{Method, WaveFilter};
use waterline::output;
use waterline::passes::waves::WAVE_MAP_SIZE;
use waterline::renderer::Renderer;
use waterline::scene::Scene;

/// Water pixels whose footprint spans at least this many texels of the
/// normal map (along its longer axis) are the far water: there the
/// unfiltered map is read at one point of many texels (mip level 1 and up).
pub const FAR_TEXELS: f32 = 2.0;

/// Water pixels where the reference's glint is at least this share of its
/// radiance are the glint's.
pub const GLINT_SHARE: f32 = 0.1;

/// One wave filter's errors, pooled over viewpoints.
#[derive(Default)]
pub(super) struct FilterTally {
    picture: PictureError,
    far: PictureError,
    near: PictureError,
    /// Linear luminance summed over the far water: the filter's and the reference's.
    far_luminance: [f64; 2],
    far_pixels: usize,
    /// HDR-FLIP over the water, and over the glint's pixels.
    picture_hdr: PictureError,
    glint_hdr: PictureError,
    /// Radiance's luminance summed over the glint's pixels: the filter's
    /// and the reference's.
    glint_luminance: [f64; 2],
    pub(super) flicker: Flicker,
}

/// What the report says of one wave filter.
#[derive(Clone, Debug, Serialize)]
pub struct FilterFigures {
    /// FLIP of the whole picture (DBS) against the reference, over the water.
    pub picture_flip_mean: f64,
    pub picture_flip_p95: f64,
    /// The same over the far water, and over the rest.
    pub far_flip_mean: f64,
    pub near_flip_mean: f64,
    /// The share of the water pixels that are far water.
    pub far_share: f64,
    /// The far water's mean linear luminance over the reference's.
    pub far_luminance_ratio: f64,
    /// HDR-FLIP of the picture's radiance against the reference's, over
    /// the water: mean and 95th percentile.
    pub picture_hdr_flip_mean: f64,
    pub picture_hdr_flip_p95: f64,
    /// The share of the water pixels that are the sun glint's (0 without
    /// a glint), and over them the HDR-FLIP and the radiance's mean
    /// luminance over the reference's (NaN without a glint).
    pub glint_share: f64,
    pub glint_hdr_flip_mean: f64,
    pub glint_luminance_ratio: f64,
    /// With `--flicker`: the water's frame-to-frame change of luma over the
    /// reference's (1: as steady as the truth).
    pub flicker_ratio: f64,
    /// The water pass's time over the unfiltered one's, paired by round.
    pub water_ratio_to_none: crate::stats::Ratio,
    /// The whole frame's GPU time over the unfiltered one's, paired by
    /// round: the filters also make the slope moments' mip chain, and
    /// `lean` and `lean-aniso` the reflection map's.
    pub frame_ratio_to_none: crate::stats::Ratio,
    /// Where the scene has a sun glint: the water pass's time with the
    /// glint over its time without (the paper's water, the sun a disc in
    /// the reflected sky), and the whole frame's, with this filter, paired
    /// by round; None without a glint. The trade-off's frames also draw
    /// the analysis image, which the frame's time includes.
    pub glint_water_ratio: Option<crate::stats::Ratio>,
    pub glint_frame_ratio: Option<crate::stats::Ratio>,
    /// Whether its water shader (with DBS) fits the ps_2_0 budget.
    pub shader_model: String,
}

impl FilterTally {
    pub(super) fn add(&mut self, other: FilterTally) {
        self.picture.add(&other.picture);
        self.far.add(&other.far);
        self.near.add(&other.near);
        self.far_luminance[0] += other.far_luminance[0];
        self.far_luminance[1] += other.far_luminance[1];
        self.far_pixels += other.far_pixels;
        self.picture_hdr.add(&other.picture_hdr);
        self.glint_hdr.add(&other.glint_hdr);
        self.glint_luminance[0] += other.glint_luminance[0];
        self.glint_luminance[1] += other.glint_luminance[1];
        self.flicker.add(&other.flicker);
    }
}

/// Each pixel's footprint on the water in texels of the normal map: how far
/// the water points of the next pixel across and down are from its own.
fn footprint_texels(base: &TracedFrame, scene: &Scene, (x, y): (u32, u32)) -> f32 {
    let views = &base.views;
    let inverse = views.view_proj.inverse();
    let size = views.output_size;
    // Where each neighbour's eye ray meets the water, at rest: the normal
    // map is indexed by the rest position (the point's own on flat water).
    let point = |px: f32, py: f32| {
        let ndc = Vec2::new(px / size.width as f32, py / size.height as f32) * 2.0 - 1.0;
        let near = inverse * Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
        let dir = (near.truncate() / near.w).normalize();
        // A neighbour at or above the horizon: the footprint is unbounded.
        if dir.y >= -1e-6 {
            return None;
        }
        base.surface.meet(dir.as_dvec3().normalize()).map(|m| Vec2::new(m.rest.x as f32, m.rest.y as f32))
    };
    let texel = (scene.water.tile / WAVE_MAP_SIZE as f64) as f32;
    let (cx, cy) = (x as f32 + 0.5, y as f32 + 0.5);
    match (point(cx, cy), point(cx + 1.0, cy), point(cx, cy + 1.0)) {
        (Some(p), Some(a), Some(b)) => (a - p).length().max((b - p).length()) / texel,
        _ => f32::INFINITY,
    }
}

fn radiance_luminance(c: Vec3) -> f64 {
    crate::hdr_flip::luminance(c) as f64
}

fn linear_luminance(p: &image::Rgb<u8>) -> f64 {
    let [r, g, b] = p.0.map(|c| output::srgb8_to_linear(c) as f64);
    0.2126 * r + 0.7152 * g + 0.0722 * b
}

/// Every one of `filters` measured at `base`'s frame, each picture staged as
/// `waves-<name>.png`; and each one's state for the flicker's next frame.
pub(super) fn measure_every(
    gpu: &Gpu,
    scene: &Scene,
    renderer: &mut Renderer,
    base: &TracedFrame,
    filters: &[WaveFilter],
    (out, staged): (&std::path::Path, &mut output::Staged),
) -> Result<Vec<(WaveFilter, FilterTally, FrameState)>> {
    let far: Vec<bool> = base.pixels.iter().map(|&p| footprint_texels(base, scene, p) >= FAR_TEXELS).collect();
    let split = |keep: bool| -> Vec<(u32, u32)> {
        base.pixels.iter().zip(&far).filter(|(_, &f)| f == keep).map(|(&p, _)| p).collect()
    };
    let (far_pixels, near_pixels) = (split(true), split(false));
    let width = base.views.output_size.width;
    let at = |(x, y): (u32, u32)| (y * width + x) as usize;
    let glint_pixels: Vec<(u32, u32)> = base
        .pixels
        .iter()
        .copied()
        .filter(|&p| {
            let glint = radiance_luminance(base.reference_glint[at(p)]);
            glint > 0.0 && glint >= GLINT_SHARE as f64 * radiance_luminance(base.reference_radiance[at(p)])
        })
        .collect();
    let mut measured = Vec::new();
    for &waves in filters {
        let (picture, radiance, state) = render(gpu, renderer, &base.frame, waves)?;
        let [picture_hdr, glint_hdr]: [PictureError; 2] =
            PictureError::of_radiance_each(&base.reference_hdr, &radiance, width, &[&base.pixels, &glint_pixels])
                .try_into()
                .expect("two sets");
        let mut glint_luminance = [0.0; 2];
        for &p in &glint_pixels {
            glint_luminance[0] += radiance_luminance(radiance[at(p)]);
            glint_luminance[1] += radiance_luminance(base.reference_radiance[at(p)]);
        }
        let mut far_luminance = [0.0; 2];
        for &(x, y) in &far_pixels {
            far_luminance[0] += linear_luminance(picture.get_pixel(x, y));
            far_luminance[1] += linear_luminance(base.reference.get_pixel(x, y));
        }
        let sets: [&[(u32, u32)]; 3] = [&base.pixels, &far_pixels, &near_pixels];
        let [picture_error, far, near]: [PictureError; 3] =
            PictureError::of_each(&base.reference, &picture, &sets).try_into().expect("three sets");
        let tally = FilterTally {
            picture: picture_error,
            far,
            near,
            far_luminance,
            far_pixels: far_pixels.len(),
            picture_hdr,
            glint_hdr,
            glint_luminance,
            flicker: Flicker::default(),
        };
        staged.png(&out.join(format!("waves-{waves}.png")), &picture)?;
        measured.push((waves, tally, state));
    }
    Ok(measured)
}

/// `frame` rendered with DBS and `waves`: its picture, its radiance, and
/// its state for the flicker.
pub(super) fn render(
    gpu: &Gpu,
    renderer: &mut Renderer,
    frame: &Frame,
    waves: WaveFilter,
) -> Result<(image::RgbImage, Vec<Vec3>, FrameState)> {
    let mut frame = frame.clone().with_waves(waves);
    frame.lookup.shading = waterline::method::Shading::Lookup(Method::DBS);
    renderer.render(gpu, &frame)?;
    let analysis = renderer.read_analysis(gpu)?.ok_or_else(|| Error::Unsupported("no analysis target".into()))?;
    analysis.check_finite()?;
    let colour = renderer.read_colour(gpu)?;
    let picture = output::picture_image(&colour, &renderer.scene().picture);
    let state = super::flicker::method_state(&picture, &analysis, renderer.views().sky_distance);
    Ok((picture, colour.rgb(), state))
}

/// Each filter's errors pooled over the viewpoints, and its water pass
/// timed against the unfiltered one's at the first viewpoint's frame.
pub(super) fn figures(
    gpu: &Gpu,
    renderer: &mut Renderer,
    options: &super::TradeoffOptions,
    measured: &mut [super::Measured],
    reference_flicker: &Flicker,
) -> Result<std::collections::BTreeMap<String, FilterFigures>> {
    let mut figures = std::collections::BTreeMap::new();
    if options.wave_filters.is_empty() {
        return Ok(figures);
    }
    let glint = renderer.scene().water.wind_speed.is_some();
    let ratios = timing(gpu, renderer, &measured[0].frame, &options.wave_filters, options.frames, glint)?;
    let budgets = waterline_shader_analysis::sm2::water_variants().map_err(|e| Error::Unsupported(e.to_string()))?;
    for (n, (&w, Timing { water, frame, glint })) in options.wave_filters.iter().zip(ratios).enumerate() {
        let mut pooled = FilterTally::default();
        for m in measured.iter_mut() {
            pooled.add(std::mem::take(&mut m.filters[n].1));
        }
        let module = waterline::method::shading_module(Method::DBS, Default::default(), w);
        let verdict = budgets.iter().find(|b| b.module == module).map(|b| b.verdict().to_string());
        let water_pixels = pooled.picture.pixels();
        figures.insert(
            w.name().to_string(),
            FilterFigures {
                picture_flip_mean: pooled.picture.mean(),
                picture_flip_p95: pooled.picture.p95(),
                far_flip_mean: pooled.far.mean(),
                near_flip_mean: pooled.near.mean(),
                far_share: super::metrics::rate(pooled.far_pixels, water_pixels),
                far_luminance_ratio: pooled.far_luminance[0] / pooled.far_luminance[1],
                picture_hdr_flip_mean: pooled.picture_hdr.mean(),
                picture_hdr_flip_p95: pooled.picture_hdr.p95(),
                glint_share: super::metrics::rate(pooled.glint_hdr.pixels(), water_pixels),
                glint_hdr_flip_mean: pooled.glint_hdr.mean(),
                glint_luminance_ratio: pooled.glint_luminance[0] / pooled.glint_luminance[1],
                flicker_ratio: pooled.flicker.change() / reference_flicker.change(),
                water_ratio_to_none: water,
                frame_ratio_to_none: frame,
                glint_water_ratio: glint.as_ref().map(|g| g.0.clone()),
                glint_frame_ratio: glint.map(|g| g.1),
                shader_model: verdict.unwrap_or_else(|| "unknown".into()),
            },
        );
    }
    Ok(figures)
}

/// One filter's costs, paired by round: its water pass and whole frame
/// over the unfiltered one's, and with the glint over without it.
struct Timing {
    water: crate::stats::Ratio,
    frame: crate::stats::Ratio,
    glint: Option<(crate::stats::Ratio, crate::stats::Ratio)>,
}

/// Each filter's water pass and whole frame against the unfiltered one's,
/// and where `glint`, with the glint against without it: `frames` rounds
/// of every variant at `frame` (after one discarded round).
fn timing(
    gpu: &Gpu,
    renderer: &mut Renderer,
    frame: &Frame,
    filters: &[WaveFilter],
    frames: usize,
    glint: bool,
) -> Result<Vec<Timing>> {
    let mut every = vec![WaveFilter::NONE];
    every.extend(filters.iter().copied().filter(|w| *w != WaveFilter::NONE));
    let frame = frame.clone().with_shading(waterline::method::Shading::Lookup(Method::DBS));
    let mut variants: Vec<Frame> = every.iter().map(|&w| frame.clone().with_waves(w)).collect();
    if glint {
        variants.extend(every.iter().map(|&w| frame.clone().with_waves(w).with_glint(false)));
    }
    let times = super::timing::rounds_of(gpu, renderer, &variants, frames)?;
    Ok(filters
        .iter()
        .map(|w| {
            let n = every.iter().position(|e| e == w).expect("measured");
            let (water, frame) = super::timing::paired(&times[n], &times[0]);
            let glint = glint.then(|| super::timing::paired(&times[n], &times[every.len() + n]));
            Timing { water, frame, glint }
        })
        .collect())
}
