//! The speed/accuracy trade: every lookup method's water-pass cost (the
//! benchmark's machinery) against its error, measured per pixel against a
//! CPU ray tracer that follows each perturbed ray to the scene's exact
//! triangles, and end to end: each method's final picture against the
//! whole frame traced (`lab::reference`).
//!
//! The truth for a water pixel: `P` where its eye ray meets the water, `N'`
//! from the normal map read back from the GPU (filtered as the GPU filters
//! it), `R' = reflect(E, N')`, and the first triangle hit along `R'` (or the
//! sky). Where that hit shows in the reflection map, the right lookup is
//! `uv(X*)`; every method's chosen coordinate is read back from the water
//! pass's analysis output and compared with it.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;

use super::bench::{self, BenchOptions};
use super::stats::Ratio;
use waterline::error::{Error, Result};
use waterline::frame::{Frame, Lookup, DEFAULT_GLOBAL_DISTANCE};
use waterline::gpu::Gpu;
use waterline::method::{LookupParameter, Method, Refraction, Shading, WaveFilter};
use waterline::output;
use waterline::renderer::{Renderer, RendererOptions};
use waterline::scene::Scene;
use waterline::views::MapScales;

mod filtering;
pub mod fit;
mod flicker;
mod metrics;
mod path;
mod refraction;
mod regions;
mod report;
pub mod scales;
pub mod sweep;
mod timing;
mod truth;

use super::reference;
pub use filtering::{FilterFigures, FAR_TEXELS, GLINT_SHARE};
use flicker::Flicker;
pub use flicker::FLICKER_STEP_S;
use metrics::{method_errors, rate, PictureError, Tally};
use path::along_path;
pub use path::{PathFigures, Viewpoint, ViewpointFigures};
pub use refraction::RefractionFigures;
use regions::{Masks, RegionTallies};
pub use regions::{Region, RegionFigure, RegionFigures, MIN_REGION_PIXELS};
pub use report::write_report;
use truth::{TracedFrame, Truth};

/// Pixels whose true reflected hit is closer than this to the water point
/// form the band along the waterlines (metres along R').
pub const BAND_DISTANCE: f64 = 1.0;
/// The paper's contact line: water pixels whose unperturbed lookup sees
/// geometry closer than this to the water (d at uv0, metres).
pub const CONTACT_DISTANCE: f32 = 0.6;
/// Multiples of the scene's typical constant in the sweep.
const TYPICAL_SWEEP: [f64; 4] = [0.25, 0.5, 1.0, 2.0];
/// Heat maps saturate at this lookup error (reflection-map pixels).
const HEAT_MAP_MAX_PX: f32 = 16.0;

#[derive(Clone, Debug)]
pub struct TradeoffOptions {
    /// The methods measured, in the method table's order, DBS among them
    /// (`TradeoffOptions::new` sees to it).
    methods: Vec<Method>,
    /// Frames per method for the water-pass timing.
    pub frames: usize,
    pub warmup: usize,
    /// Time (s) of the analysed frame, with one viewpoint.
    pub time: f32,
    /// How many viewpoints along the scene's paths the error is measured
    /// at (from its start to its end); 1: the frame at `time` alone.
    pub viewpoints: usize,
    /// The maps' sizes, for the analysed renderer and the timing's alike.
    pub scales: MapScales,
    /// Rays per pixel of the reference picture (a square number).
    pub reference_rays: u32,
    /// Frames after each viewpoint's (`FLICKER_STEP_S` apart) over which the
    /// frame-to-frame change is measured; 0: none.
    pub flicker_frames: usize,
    /// The refraction lookups measured against the truth (with DBS's
    /// reflection); by default every one.
    pub refractions: Vec<Refraction>,
    /// The wave filters measured against the reference (with DBS); by
    /// default every one.
    pub wave_filters: Vec<WaveFilter>,
    /// The Pareto plot's error axis: the picture's FLIP over a region (a
    /// `Region`'s name), or "lookup", the mean lookup error in map pixels.
    pub pareto_error: String,
    /// `--fit-k LO,HI`: the typical lookups also at constants over this
    /// range, the one closest to the reference on half the viewpoints
    /// judged on the other half (`fit`).
    pub fit_k: Option<(f64, f64)>,
}

impl TradeoffOptions {
    /// `methods` empty means every method; DBS and typical are added when
    /// missing (costs are reported against them) and repeats are dropped.
    pub fn new(methods: Vec<Method>, frames: usize, warmup: usize, time: f32) -> TradeoffOptions {
        let base = [Method::DBS, Method::TYPICAL];
        let methods =
            Method::every().filter(|m| methods.is_empty() || methods.contains(m) || base.contains(m)).collect();
        TradeoffOptions {
            methods,
            frames,
            warmup,
            time,
            viewpoints: 1,
            scales: MapScales::default(),
            reference_rays: reference::DEFAULT_RAYS,
            flicker_frames: 0,
            refractions: Refraction::every().collect(),
            wave_filters: WaveFilter::every().collect(),
            pareto_error: Region::Band.name().to_string(),
            fit_k: None,
        }
    }

    /// The Pareto plot's error axes: "lookup" and the regions.
    pub const PARETO_ERRORS: [&'static str; 5] = ["lookup", "band", "shown", "hidden", "water"];

    /// The times of the measured viewpoints: `time` alone, or `viewpoints`
    /// evenly from the start of the scene's paths to their end.
    pub fn viewpoint_times(&self, scene: &Scene) -> Result<Vec<f32>> {
        if self.viewpoints <= 1 {
            return Ok(vec![self.time]);
        }
        let Some((start, end)) = scene.time_span() else {
            return Err(Error::InvalidParameter(format!(
                "--viewpoints {}: {} has no camera or object path to take viewpoints along",
                self.viewpoints,
                scene.path.display()
            )));
        };
        let k = self.viewpoints;
        Ok((0..k).map(|i| (start + (end - start) * i as f64 / (k - 1) as f64) as f32).collect())
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct ErrorSummary {
    pub mean: f64,
    pub p95: f64,
    pub max: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct MethodFigures {
    /// Median GPU time of the water pass, ms.
    pub water_ms: f64,
    /// The water pass's time over DBS's in the same benchmark round, median
    /// and 95 % interval of those paired ratios: steadier on a shared
    /// machine than the ratio of two medians.
    pub water_ratio_to_dbs: Ratio,
    /// The water pass's time over typical's as users budget it: the paired
    /// per-round difference, in microseconds per megapixel of the output
    /// (median and 95 % interval).
    pub added_water_us_per_megapixel: Ratio,
    /// Distance from the chosen coordinate to where the true hit shows in
    /// the reflection map, in reflection-map pixels, over the pixels whose
    /// true hit shows in it.
    pub lookup_error_px: ErrorSummary,
    /// In the band along the waterlines (true hit within `BAND_DISTANCE` and
    /// shown in the map): the share of pixels whose lookup
    /// samples sky while the truth is geometry, or samples another object.
    pub gap_rate: f64,
    pub band_sky_rate: f64,
    pub band_wrong_object_rate: f64,
    /// The paper's gap at the base of objects: of the water pixels whose
    /// unperturbed lookup sees geometry within `CONTACT_DISTANCE` of the
    /// water, the share whose lookup samples sky.
    pub contact_gap_rate: f64,
    /// Mean FLIP error of the reflected colour against the colour a perfect
    /// lookup would read, over the water pixels: a diagnostic of the lookup.
    pub flip_mean: f64,
    /// FLIP of the method's final picture against the reference (the whole
    /// frame traced), over the water pixels: mean and 95th percentile.
    pub picture_flip_mean: f64,
    pub picture_flip_p95: f64,
    /// The picture's FLIP over the band, the shown and the hidden water
    /// (`Region`; NaN under `MIN_REGION_PIXELS`): `regions` has them with
    /// their intervals and pixel counts.
    pub band_picture_flip_mean: f64,
    pub shown_picture_flip_mean: f64,
    pub hidden_picture_flip_mean: f64,
    /// HDR-FLIP of the picture's radiance against the reference's, before
    /// either is tone mapped, over the water pixels: mean and 95th
    /// percentile (`lab::hdr_flip`).
    pub picture_hdr_flip_mean: f64,
    pub picture_hdr_flip_p95: f64,
    /// The same against the reference traced with one ray through each
    /// pixel's centre, as the renderer samples: it shares the renderer's
    /// aliasing of the waves, and so measures the optics alone.
    pub centre_flip_mean: f64,
    pub centre_flip_p95: f64,
    /// FLIP of the reflected colour the lookup read from the map against
    /// the reflection traced (supersampled, before Fresnel), over the water
    /// pixels: what the map's resolution and the near hits it hides cost
    /// the lookup, apart from the refraction's errors.
    pub reflection_flip_mean: f64,
    pub reflection_flip_p95: f64,
    /// The screen-space methods: the share of water pixels where the march
    /// through the main view's depth had no answer (NaN for the others).
    pub ssr_miss_rate: f64,
    /// The angle at P between the point the lookup read (what the map shows
    /// there, at the distance it stores) and the true hit along R', in
    /// degrees, over the pixels whose R' meets geometry (shown in the map or
    /// not): a lookup error that does not change with the map's size.
    pub lookup_angle_deg: ErrorSummary,
    /// With `--flicker`: the mean frame-to-frame change of the water's luma
    /// over the reference's own (1: as steady as the truth), and the share
    /// of band pixels whose lookup flips between sky and object from one
    /// frame to the next (the truth's own rate is the report's).
    pub flicker_ratio: f64,
    /// The change over that of the reference of one ray per pixel centre.
    pub centre_flicker_ratio: f64,
    pub band_flip_rate: f64,
    /// Share of lookups outside the reflection map.
    pub outside_map_rate: f64,
    /// "ps_2_0", or "needs shader model 3" (measured from the SPIR-V, `sm2`).
    pub shader_model: String,
    /// The typical constant used (typical sweep only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub typical_k: Option<f64>,
    /// Measured only for `--fit-k`'s grid (left off the Pareto plot unless
    /// a fit chose it).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub fit_only: bool,
    /// The picture's FLIP and HDR-FLIP, and the lookup's own FLIP in the
    /// map, over each region, and the picture's over each object's band.
    pub regions: RegionFigures,
}

/// The layout of tradeoff.json (its `schema_version`): raised whenever a
/// key is renamed, removed or changes meaning (docs/tradeoff.md, "The JSON files").
pub const TRADEOFF_SCHEMA_VERSION: u32 = 1;

/// tradeoff.json, after `schema_version` and `waterline_version`.
#[derive(Clone, Debug, Serialize)]
pub struct TradeoffReport {
    pub scene: String,
    pub device: String,
    pub driver: String,
    pub size: [u32; 2],
    pub reflection_map_size: [u32; 2],
    /// One texel when nothing of the scene is below the water.
    pub refraction_map_size: [u32; 2],
    /// The maps' pixel counts as fractions of the output's (`--reflection-scale`, `--refraction-scale`).
    pub reflection_scale: f64,
    pub refraction_scale: f64,
    pub water_pixels: usize,
    /// Water pixels whose true hit is geometry that shows in the reflection map.
    pub measured_pixels: usize,
    /// Pixels whose true hit is within the band's distance and shows in the
    /// reflection map: the band of the gap rate.
    pub band_pixels: usize,
    /// Pixels whose true hit is that near but does not show in the map (it is
    /// hidden there, or outside it): no lookup into the map can find them, so
    /// they are left out of the gap rate.
    pub band_unreachable_pixels: usize,
    /// Water pixels whose R' meets geometry the reflection map does not show
    /// (the hidden region).
    pub hidden_pixels: usize,
    /// Perturbed rays that point below the horizon (excluded: they re-enter
    /// the water).
    pub below_horizon_pixels: usize,
    /// The distance `global` assumes: the median d over the water pixels.
    pub global_distance: f64,
    pub timing_frames: usize,
    /// Rays per pixel of the reference picture.
    pub reference_rays: u32,
    /// How the pictures compared by FLIP were shown: the scene's exposure
    /// (stops) and tone mapping, as "aces at +0.5 stops".
    pub picture: String,
    /// Frames after each viewpoint's over which the change is measured
    /// (`--flicker`; 0: none), `flicker_step_s` apart; the reference's mean
    /// change of the water's luma per frame (sRGB levels), and the share
    /// of band pixels whose true reflection flips between sky and object.
    pub flicker_frames: usize,
    pub flicker_step_s: f64,
    pub reference_flicker_levels: f64,
    /// The same change for the reference of one ray per pixel centre, which
    /// aliases the waves as the renderer does.
    pub centre_flicker_levels: f64,
    pub truth_band_flip_rate: f64,
    /// The Pareto plot's error axis (`TradeoffOptions::pareto_error`).
    pub pareto_error: String,
    /// Over every measured viewpoint's pixels together.
    pub methods: BTreeMap<String, MethodFigures>,
    /// Each viewpoint along the path (with `--viewpoints`); empty for one frame.
    pub viewpoints: Vec<Viewpoint>,
    /// Per method over the viewpoints: mean and worst.
    pub path: BTreeMap<String, PathFigures>,
    /// Per refraction lookup, with DBS's reflection, over every viewpoint.
    pub refractions: BTreeMap<String, RefractionFigures>,
    /// Per wave filter, with DBS, over every viewpoint.
    pub wave_filters: BTreeMap<String, FilterFigures>,
    /// With `--fit-k`, per method that reads the typical constant: the k
    /// fitted on half the viewpoints and its figures on the other half.
    pub fitted_k: BTreeMap<String, fit::FittedK>,
}

/// Runs the trade-off measurement of every method on `scene`: at one
/// frame, or over viewpoints along its paths (`TradeoffOptions::viewpoints`).
/// Its images are staged in `staged` under `out`: the caller commits them.
pub fn run(
    gpu: &Gpu,
    scene: &Scene,
    options: &TradeoffOptions,
    out: &Path,
    staged: &mut output::Staged,
) -> Result<TradeoffReport> {
    let times = options.viewpoint_times(scene)?;
    let renderer_options = RendererOptions {
        analysis: true,
        methods: options.methods.clone(),
        scales: options.scales,
        ..Default::default()
    };
    let mut renderer = Renderer::new(gpu, scene, renderer_options)?;
    let refraction_size = renderer.layout().refraction_size;
    // `global` and the adaptive probe use the scene's median d (over every viewpoint).
    let global_distance = median_distance(gpu, scene, &mut renderer, &times)?;
    // Cost: the benchmark's water pass, every method interleaved (along
    // the path when the error is measured along it).
    let timing = bench::run(
        gpu,
        scene,
        &BenchOptions {
            methods: options.methods.clone(),
            frames: options.frames,
            warmup: options.warmup,
            global_distance: Some(global_distance),
            water_repeats: 1,
            path: times.len() > 1,
            scales: options.scales,
        },
    )?;
    // The benchmark's renderer is done with.
    drop(timing.renderer);
    let water_pass = waterline::renderer::Pass::Water;
    let megapixels = scene.size[0] as f64 * scene.size[1] as f64 / 1e6;
    let cost = |method: Method| {
        let median = timing.report.methods.get(method.name()).map(|m| m.passes["water"].median_ms);
        let (dbs, typical) = (Shading::Lookup(Method::DBS), Shading::Lookup(Method::TYPICAL));
        let ratio = bench::paired_pass_ratio(&timing.records, Shading::Lookup(method), dbs, water_pass);
        let added = bench::paired_pass_difference(&timing.records, Shading::Lookup(method), typical, water_pass);
        let per_megapixel = |ms: f64| ms * 1000.0 / megapixels;
        let added = Ratio {
            median: per_megapixel(added.median),
            ci95_low: per_megapixel(added.ci95_low),
            ci95_high: per_megapixel(added.ci95_high),
        };
        (median.unwrap_or(f64::NAN), ratio, added)
    };

    // Each variant's shader model, measured from its SPIR-V.
    let budgets = waterline_shader_analysis::sm2::water_variants().map_err(|e| Error::Unsupported(e.to_string()))?;
    let shader_model = |method: Method| {
        budgets
            .iter()
            .find(|b| b.module == method.fragment_shader(false))
            .map(|b| b.verdict().to_string())
            .unwrap_or_else(|| "unknown".into())
    };

    let mut measured: Vec<Measured> = Vec::new();
    // The reference's rows, the long part, count the progress.
    let frames = times.len() * (1 + options.flicker_frames);
    let rows = 2 * frames as u64 * renderer.views().output_size.height as u64;
    let progress = bench::progress_bar_of(rows, "tradeoff", "rows of the reference traced");
    for (i, &time) in times.iter().enumerate() {
        // One viewpoint's images in `out`; several in a folder each.
        let dir = if times.len() == 1 { out.to_path_buf() } else { out.join(format!("viewpoint-{i:02}")) };
        let context = Context { options, global_distance, progress: &progress };
        measured.push(measure(gpu, scene, &mut renderer, &context, time, (&dir, staged))?);
    }
    progress.finish_and_clear();
    let refractions = refraction::figures(gpu, &mut renderer, options, &mut measured)?;

    // The figures over every viewpoint's pixels together.
    let mut reference_flicker = [Flicker::default(), Flicker::default()];
    for m in &measured {
        reference_flicker.iter_mut().zip(&m.reference_flicker).for_each(|(total, f)| total.add(f));
    }
    let wave_filters = filtering::figures(gpu, &mut renderer, options, &mut measured, &reference_flicker[0])?;
    let first = &measured[0];
    let without_fit = variants(scene, &TradeoffOptions { fit_k: None, ..options.clone() });
    let mut methods = BTreeMap::new();
    for (n, (name, method, k, _)) in first.tallies.iter().enumerate() {
        let mut pooled = Tally::default();
        measured.iter().for_each(|m| pooled.add(&m.tallies[n].3));
        let (water_ms, water_ratio_to_dbs, added_water_us_per_megapixel) = cost(*method);
        let in_map = |x: f64| if pooled.in_map { x } else { f64::NAN };
        let regions = pooled.regions.figures();
        let region = |r: Region| regions.picture(r).mean;
        let in_map_summary = |e: ErrorSummary| {
            if pooled.in_map {
                e
            } else {
                ErrorSummary { mean: f64::NAN, p95: f64::NAN, max: f64::NAN }
            }
        };
        methods.insert(
            name.clone(),
            MethodFigures {
                water_ms,
                water_ratio_to_dbs,
                added_water_us_per_megapixel,
                lookup_error_px: in_map_summary(pooled.errors()),
                gap_rate: rate(pooled.band_sky + pooled.band_wrong, pooled.band),
                band_sky_rate: rate(pooled.band_sky, pooled.band),
                band_wrong_object_rate: rate(pooled.band_wrong, pooled.band),
                contact_gap_rate: rate(pooled.contact_sky, pooled.contact),
                flip_mean: in_map(pooled.flip_mean()),
                reflection_flip_mean: in_map(pooled.reflection.mean()),
                reflection_flip_p95: in_map(pooled.reflection.p95()),
                ssr_miss_rate: rate(pooled.ssr_misses, pooled.ssr_water),
                picture_flip_mean: pooled.picture.mean(),
                picture_flip_p95: pooled.picture.p95(),
                band_picture_flip_mean: region(Region::Band),
                shown_picture_flip_mean: region(Region::Shown),
                hidden_picture_flip_mean: region(Region::Hidden),
                picture_hdr_flip_mean: pooled.picture_hdr.mean(),
                picture_hdr_flip_p95: pooled.picture_hdr.p95(),
                centre_flip_mean: pooled.centre.mean(),
                centre_flip_p95: pooled.centre.p95(),
                lookup_angle_deg: in_map_summary(pooled.angles()),
                flicker_ratio: pooled.flicker.change() / reference_flicker[0].change(),
                centre_flicker_ratio: pooled.flicker.change() / reference_flicker[1].change(),
                band_flip_rate: pooled.flicker.flip_rate(),
                outside_map_rate: in_map(rate(pooled.outside, pooled.valid)),
                shader_model: shader_model(*method),
                typical_k: *k,
                fit_only: !without_fit.iter().any(|v| &v.0 == name),
                regions,
            },
        );
    }
    let (viewpoints, path) = if measured.len() > 1 { along_path(&measured) } else { (Vec::new(), BTreeMap::new()) };
    let fitted_k = if options.fit_k.is_some() { fit::fit(&measured)? } else { BTreeMap::new() };

    let sum = |f: &dyn Fn(&Measured) -> usize| measured.iter().map(f).sum::<usize>();
    Ok(TradeoffReport {
        scene: scene.name.clone(),
        device: gpu.info.name.clone(),
        driver: gpu.info.driver.clone(),
        size: first.size,
        reflection_map_size: first.reflection_map_size,
        refraction_map_size: [refraction_size.width, refraction_size.height],
        reflection_scale: options.scales.reflection(),
        refraction_scale: options.scales.refraction(),
        water_pixels: sum(&|m| m.water_pixels),
        measured_pixels: sum(&|m| m.measured_pixels),
        band_pixels: sum(&|m| m.band_pixels),
        band_unreachable_pixels: sum(&|m| m.band_unreachable_pixels),
        hidden_pixels: sum(&|m| m.hidden_pixels),
        below_horizon_pixels: sum(&|m| m.below_horizon_pixels),
        global_distance: global_distance as f64,
        timing_frames: options.frames,
        reference_rays: options.reference_rays,
        picture: scene.picture.to_string(),
        flicker_frames: options.flicker_frames,
        flicker_step_s: FLICKER_STEP_S as f64,
        reference_flicker_levels: reference_flicker[0].change(),
        centre_flicker_levels: reference_flicker[1].change(),
        truth_band_flip_rate: reference_flicker[0].flip_rate(),
        pareto_error: options.pareto_error.clone(),
        methods,
        viewpoints,
        path,
        refractions,
        wave_filters,
        fitted_k,
    })
}

/// The median d at uv0 over the water pixels whose mirror ray meets
/// geometry, over the frames at `times`.
fn median_distance(gpu: &Gpu, scene: &Scene, renderer: &mut Renderer, times: &[f32]) -> Result<f32> {
    let mut finite: Vec<f32> = Vec::new();
    for &time in times {
        renderer.render(gpu, &Frame::at(scene, Method::DBS, time))?;
        let analysis = renderer.read_analysis(gpu)?.ok_or_else(|| Error::Unsupported("no analysis target".into()))?;
        let sky = renderer.views().sky_distance;
        finite
            .extend(analysis.texels.iter().filter(|t| t.iter().any(|c| *c != 0.0) && t[3] < sky * 0.999).map(|t| t[3]));
    }
    finite.sort_by(f32::total_cmp);
    Ok(finite.get(finite.len() / 2).copied().unwrap_or(DEFAULT_GLOBAL_DISTANCE))
}

/// What one viewpoint measured.
struct Measured {
    time: f64,
    camera: [f64; 3],
    size: [u32; 2],
    reflection_map_size: [u32; 2],
    water_pixels: usize,
    measured_pixels: usize,
    band_pixels: usize,
    band_unreachable_pixels: usize,
    hidden_pixels: usize,
    below_horizon_pixels: usize,
    /// The references' own change over the frames after this one:
    /// supersampled, and of one ray per pixel centre.
    reference_flicker: [Flicker; 2],
    /// Per measured variant: its name, method, typical constant, and counts.
    tallies: Vec<(String, Method, Option<f64>, Tally)>,
    /// Per refraction lookup measured, its errors.
    refractions: Vec<(Refraction, refraction::RefractionTally)>,
    /// Per wave filter measured, its errors (and its last frame's state,
    /// for the flicker).
    filters: Vec<(WaveFilter, filtering::FilterTally, flicker::FrameState)>,
    /// The viewpoint's frame (with DBS).
    frame: Frame,
}

/// What every viewpoint's measurement shares.
struct Context<'a> {
    options: &'a TradeoffOptions,
    global_distance: f32,
    progress: &'a indicatif::ProgressBar,
}

/// Every variant's error at the frame at `time`, against the truth traced
/// there (and, with `flicker_frames`, its change over the frames after it);
/// its heat maps, the truth's reflection and the reference pictures staged
/// in `out`.
fn measure(
    gpu: &Gpu,
    scene: &Scene,
    renderer: &mut Renderer,
    context: &Context,
    time: f32,
    (out, staged): (&Path, &mut output::Staged),
) -> Result<Measured> {
    let Context { options, global_distance, progress } = *context;
    let dbs_at = |time: f32| {
        let mut dbs = Frame::at(scene, Method::DBS, time);
        dbs.lookup.global_distance = global_distance;
        dbs
    };
    let base = TracedFrame::trace(gpu, scene, renderer, dbs_at(time), options.reference_rays, progress)?;
    let (pixels, truths) = (&base.pixels, &base.truths);
    let views = &base.views;
    let (width, height) = (views.output_size.width, views.output_size.height);
    let below_horizon = truths.iter().filter(|t| t.is_none()).count();
    let measured = truths.iter().filter(|t| matches!(t, Some(Truth { uv: Some(_), hit: Some(_), .. }))).count();
    let near = |t: &&Option<Truth>| matches!(t, Some(Truth { hit: Some(h), .. }) if h.distance < BAND_DISTANCE);
    let band = truths.iter().filter(near).filter(|t| matches!(t, Some(Truth { uv: Some(_), .. }))).count();
    let band_unreachable = truths.iter().filter(near).count() - band;
    let object_names: Vec<&str> = scene.objects.iter().map(|o| o.name.as_str()).collect();
    let masks = Masks::of(pixels, truths, &object_names);

    // The truth's reflected colours, as an image.
    let mut truth_colour = vec![[0u8; 3]; (width * height) as usize];
    for (&(x, y), truth) in pixels.iter().zip(truths) {
        if let Some(t) = truth {
            truth_colour[(y * width + x) as usize] = t.colour.to_array().map(output::srgb8);
        }
    }
    let truth_image = image::RgbImage::from_raw(width, height, truth_colour.concat()).expect("sized buffer");

    let entries = variants(scene, options);
    let render_variant = |renderer: &mut Renderer, frame: &Frame, method: Method, k: Option<f64>| -> Result<_> {
        let typical_k = k.unwrap_or(scene.water.typical_k);
        let lookup = Lookup { typical_k, global_distance, ..Lookup::new(scene, method) };
        renderer.render(gpu, &Frame { lookup, ..frame.clone() })?;
        let analysis = renderer.read_analysis(gpu)?.ok_or_else(|| Error::Unsupported("no analysis target".into()))?;
        analysis.check_finite()?;
        let radiance = renderer.read_colour(gpu)?;
        let picture = output::picture_image(&radiance, &scene.picture);
        Ok((analysis, picture, radiance.rgb()))
    };
    let map = base.map_frame();
    let mut tallies = Vec::new();
    let mut states = Vec::new();
    for (name, method, k) in entries.iter().cloned() {
        let (analysis, picture, radiance) = render_variant(renderer, &base.frame, method, k)?;
        // Each error map once over the whole image, then averaged inside
        // each mask (the regions' protocol).
        let picture_error = crate::stats::flip_error(&base.reference, &picture);
        let hdr_error = base.reference_hdr.error(&radiance);
        let pictures =
            [PictureError::of_map(&picture_error, width, pixels), PictureError::of(&base.centre, &picture, pixels)];
        let picture_hdr = PictureError::of_map(&hdr_error, width, pixels);
        let by_region = |lookup: Option<&[f32]>| RegionTallies::of(&masks, width, (&picture_error, &hdr_error, lookup));
        if options.flicker_frames > 0 {
            states.push(flicker::method_state(&picture, &analysis, views.sky_distance));
        }
        if method.row().screen_space {
            // Its analysis holds where the march went, not a lookup into the
            // reflection map: only the pictures' figures and its coverage.
            let coverage = crate::ssr::coverage(&analysis)?;
            let regions = by_region(None);
            tallies.push((name, method, k, Tally { picture_hdr, regions, ..Tally::screen_space(pictures, coverage) }));
            continue;
        }
        let errors = method_errors(&map, &base.tracer, &analysis, pixels, truths);
        let method_image = image::RgbImage::from_raw(width, height, errors.colour.concat()).expect("sized buffer");
        let lookup_error = crate::stats::flip_error(&truth_image, &method_image);
        let lookup = PictureError::of_map(&lookup_error, width, pixels);
        let regions = by_region(Some(&lookup_error));
        let reflection = PictureError::of(&base.reflection_traced, &method_image, pixels);
        let [picture, centre] = pictures;
        staged.png(&out.join(format!("heat-{name}.png")), &errors.heat)?;
        let tally = Tally::of(&errors, &lookup, [picture, centre, reflection]);
        tallies.push((name, method, k, Tally { picture_hdr, regions, ..tally }));
    }
    let refractions = refraction::measure_every(gpu, scene, renderer, &base, &options.refractions, (out, staged))?;
    let mut filters = filtering::measure_every(gpu, scene, renderer, &base, &options.wave_filters, (out, staged))?;
    staged.png(&out.join("truth-reflection.png"), &truth_image)?;
    staged.png(&out.join("reference.png"), &base.reference)?;
    staged.png(&out.join("reference-reflection.png"), &base.reflection_traced)?;
    staged.png(&out.join("reference-centre.png"), &base.centre)?;

    // Stability: the frames after this one, each against the one before.
    let mut reference_flicker = [Flicker::default(), Flicker::default()];
    let mut classes = flicker::truth_classes(&base);
    let mut reference_state = flicker::reference_states(&base, &classes);
    for step in 1..=options.flicker_frames {
        let at = time + step as f32 * flicker::FLICKER_STEP_S;
        let next = TracedFrame::trace(gpu, scene, renderer, dbs_at(at), options.reference_rays, progress)?;
        let next_classes = flicker::truth_classes(&next);
        let next_reference = flicker::reference_states(&next, &next_classes);
        for (i, total) in reference_flicker.iter_mut().enumerate() {
            total.add(&Flicker::between((&classes, &next_classes), &reference_state[i], &next_reference[i]));
        }
        for (n, (_, method, k)) in entries.iter().enumerate() {
            let (analysis, picture, _) = render_variant(renderer, &next.frame, *method, *k)?;
            let state = flicker::method_state(&picture, &analysis, next.views.sky_distance);
            tallies[n].3.flicker.add(&Flicker::between((&classes, &next_classes), &states[n], &state));
            states[n] = state;
        }
        for (waves, tally, before) in filters.iter_mut() {
            let (_, _, state) = filtering::render(gpu, renderer, &next.frame, *waves)?;
            tally.flicker.add(&Flicker::between((&classes, &next_classes), before, &state));
            *before = state;
        }
        (classes, reference_state) = (next_classes, next_reference);
    }
    Ok(Measured {
        time: time as f64,
        camera: base.frame.camera.position.to_array(),
        size: [width, height],
        reflection_map_size: [views.reflection_size.width, views.reflection_size.height],
        water_pixels: pixels.len(),
        measured_pixels: measured,
        band_pixels: band,
        band_unreachable_pixels: band_unreachable,
        hidden_pixels: masks.get(Region::Hidden).len(),
        below_horizon_pixels: below_horizon,
        reference_flicker,
        tallies,
        refractions,
        filters,
        frame: base.frame.clone(),
    })
}

/// The measured variants: each method, and a method that reads the typical
/// constant over a sweep of it (and with `--fit-k` over the fit's grid);
/// the typical ones first.
fn variants(scene: &Scene, options: &TradeoffOptions) -> Vec<(String, Method, Option<f64>)> {
    let typical_k = scene.water.typical_k;
    let mut entries: Vec<(String, Method, Option<f64>)> = Vec::new();
    for method in options.methods.iter().copied() {
        if method.reads(LookupParameter::TypicalK) {
            for multiple in TYPICAL_SWEEP {
                let k = typical_k * multiple;
                let name =
                    if multiple == 1.0 { method.name().to_string() } else { format!("{}-k{k:.2}", method.name()) };
                entries.push((name, method, Some(k)));
            }
            // The fit's constants, those the sweep has not measured.
            for k in options.fit_k.map(fit::grid).unwrap_or_default() {
                if !entries.iter().any(|e| e.1 == method && e.2.is_some_and(|s| (s - k).abs() < 1e-9 * k)) {
                    entries.push((format!("{}-k{k:.3}", method.name()), method, Some(k)));
                }
            }
        } else {
            entries.push((method.name().to_string(), method, None));
        }
    }
    entries.sort_by_key(|(_, method, _)| !method.reads(LookupParameter::TypicalK));
    entries
}
