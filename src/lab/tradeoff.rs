//! The speed/accuracy trade: every lookup method's water-pass cost (the
//! benchmark's machinery) against its error, measured per pixel against a
//! CPU ray tracer that follows each perturbed ray to the scene's exact
//! triangles.
//!
//! The truth for a water pixel: `P` where its eye ray meets the water, `N'`
//! from the normal map read back from the GPU (filtered as the GPU filters
//! it), `R' = reflect(E, N')`, and the first triangle hit along `R'` (or the
//! sky). Where that hit shows in the reflection map, the right lookup is
//! `uv(X*)`; every method's chosen coordinate is read back from the water
//! pass's analysis output and compared with it.

use std::collections::BTreeMap;
use std::path::Path;

use glam::{Mat4, Vec2, Vec3, Vec4};
use rayon::prelude::*;
use serde::Serialize;

use super::bench::{self, BenchOptions};
use super::raytrace::{Hit, SceneTracer};
use super::stats::{self, Ratio};
use crate::error::{Error, Result};
use crate::frame::{place_objects, Frame, Lookup, DEFAULT_GLOBAL_DISTANCE};
use crate::gpu::readback::FloatImage;
use crate::gpu::Gpu;
use crate::method::{LookupParameter, Method, Shading};
use crate::optics;
use crate::output;
use crate::passes::FrameInputs;
use crate::renderer::{Renderer, RendererOptions};
use crate::scene::Scene;
use crate::views::Views;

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
}

impl TradeoffOptions {
    /// `methods` empty means every method; DBS is added when missing (costs
    /// are reported against it) and repeats are dropped.
    pub fn new(methods: Vec<Method>, frames: usize, warmup: usize, time: f32) -> TradeoffOptions {
        let methods =
            Method::every().filter(|m| methods.is_empty() || methods.contains(m) || *m == Method::DBS).collect();
        TradeoffOptions { methods, frames, warmup, time, viewpoints: 1 }
    }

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

/// One viewpoint of a measurement along a path: where it was and what
/// each method's error was there.
#[derive(Clone, Debug, Serialize)]
pub struct Viewpoint {
    pub time: f64,
    pub camera: [f64; 3],
    pub water_pixels: usize,
    pub measured_pixels: usize,
    pub methods: BTreeMap<String, ViewpointFigures>,
}

#[derive(Clone, Debug, Serialize)]
pub struct ViewpointFigures {
    pub lookup_error_px_mean: f64,
    pub lookup_error_px_p95: f64,
    pub gap_rate: f64,
    pub contact_gap_rate: f64,
    pub flip_mean: f64,
}

/// A method over the viewpoints of a path: the mean of its per-viewpoint
/// figures and the viewpoint where it did worst.
#[derive(Clone, Debug, Serialize)]
pub struct PathFigures {
    pub lookup_error_px_mean: f64,
    pub worst_lookup_error_px_mean: f64,
    pub worst_lookup_time: f64,
    pub flip_mean: f64,
    pub worst_flip_mean: f64,
    pub worst_flip_time: f64,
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
    /// Mean FLIP error of the reflected colour against the traced reflection,
    /// over the water pixels.
    pub flip_mean: f64,
    /// Share of lookups outside the reflection map.
    pub outside_map_rate: f64,
    /// "ps_2_0", or "needs shader model 3" (measured from the SPIR-V, `sm2`).
    pub shader_model: String,
    /// The typical constant used (typical sweep only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub typical_k: Option<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct TradeoffReport {
    pub scene: String,
    pub device: String,
    pub driver: String,
    pub size: [u32; 2],
    pub reflection_map_size: [u32; 2],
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
    /// Perturbed rays that point below the horizon (excluded: they re-enter
    /// the water).
    pub below_horizon_pixels: usize,
    /// The distance `global` assumes: the median d over the water pixels.
    pub global_distance: f64,
    pub timing_frames: usize,
    /// Over every measured viewpoint's pixels together.
    pub methods: BTreeMap<String, MethodFigures>,
    /// Each viewpoint along the path (with `--viewpoints`); empty for one frame.
    pub viewpoints: Vec<Viewpoint>,
    /// Per method over the viewpoints: mean and worst.
    pub path: BTreeMap<String, PathFigures>,
}

/// The truth for one water pixel.
#[derive(Clone, Copy, Debug)]
struct Truth {
    /// Where the true hit (or, for the sky, the direction R') shows in the
    /// reflection map, if it shows there.
    uv: Option<Vec2>,
    hit: Option<Hit>,
    /// The reflected colour a perfect lookup would give.
    colour: Vec3,
}

/// Host copies of the GPU's view of a frame.
struct MapFrame<'a> {
    views: &'a Views,
    reflection: &'a FloatImage,
    normals: &'a FloatImage,
    inverse_reflection_view_proj: Mat4,
    wave_origin: Vec2,
    inverse_tile: f32,
}

/// Bilinear read of a float image at uv, repeating or clamping at the edges,
/// as the GPU's linear sampler reads it.
fn bilinear(image: &FloatImage, uv: Vec2, repeat: bool) -> Vec4 {
    let (w, h) = (image.width as i64, image.height as i64);
    let x = uv.x as f64 * w as f64 - 0.5;
    let y = uv.y as f64 * h as f64 - 0.5;
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = ((x - x0) as f32, (y - y0) as f32);
    let texel = |i: i64, j: i64| {
        let (i, j) = if repeat { (i.rem_euclid(w), j.rem_euclid(h)) } else { (i.clamp(0, w - 1), j.clamp(0, h - 1)) };
        Vec4::from(image.at(i as u32, j as u32))
    };
    let (i, j) = (x0 as i64, y0 as i64);
    let top = texel(i, j).lerp(texel(i + 1, j), fx);
    let bottom = texel(i, j + 1).lerp(texel(i + 1, j + 1), fx);
    top.lerp(bottom, fy)
}

/// Nearest read at uv, clamped, as the distance sampler reads it.
fn nearest(image: &FloatImage, uv: Vec2) -> Vec4 {
    let i = ((uv.x * image.width as f32).floor() as i64).clamp(0, image.width as i64 - 1);
    let j = ((uv.y * image.height as f32).floor() as i64).clamp(0, image.height as i64 - 1);
    Vec4::from(image.at(i as u32, j as u32))
}

fn inside(uv: Vec2) -> bool {
    (0.0..=1.0).contains(&uv.x) && (0.0..=1.0).contains(&uv.y)
}

impl MapFrame<'_> {
    /// Where an eye-relative point above the water shows in the reflection map.
    fn reflection_uv(&self, point: Vec3) -> Vec2 {
        let mirrored = optics::mirror_point(point, self.views.water_height);
        optics::clip_to_uv(self.views.reflection_view_proj * mirrored.extend(1.0))
    }

    /// The object the reflection map shows at uv: the map's eye ray through
    /// uv crosses the plane and goes on into the mirrored scene, which in the
    /// real scene is the mirror ray from that crossing. None for the sky, or
    /// above the map's horizon.
    fn shown_object(&self, tracer: &SceneTracer, uv: Vec2) -> Option<usize> {
        let ndc = uv * 2.0 - 1.0;
        let near = self.inverse_reflection_view_proj * Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
        let dir = (near.truncate() / near.w).as_dvec3().normalize();
        if dir.y >= -1e-9 {
            return None;
        }
        let crossing = dir * (self.views.water_height as f64 / dir.y);
        let up = glam::DVec3::new(dir.x, -dir.y, dir.z);
        tracer.trace(crossing + up * 1e-6, up, self.views.sky_distance as f64).map(|hit| hit.object)
    }

    /// The truth at main-view pixel (x, y); None where the perturbed ray
    /// points below the horizon.
    fn truth(&self, scene: &Scene, tracer: &SceneTracer, x: u32, y: u32) -> Option<Truth> {
        let size = self.views.output_size;
        let ndc = Vec2::new((x as f32 + 0.5) / size.width as f32, (y as f32 + 0.5) / size.height as f32) * 2.0 - 1.0;
        let near = self.views.view_proj.inverse() * Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
        let dir = (near.truncate() / near.w).as_dvec3().normalize();
        if dir.y >= 0.0 {
            return None;
        }
        let h = self.views.water_height as f64;
        let surface_point = dir * (h / dir.y);
        let wave_uv = self.wave_origin + Vec2::new(surface_point.x as f32, surface_point.z as f32) * self.inverse_tile;
        let wave_normal = bilinear(self.normals, wave_uv, true).truncate().as_dvec3().normalize();
        let reflect_dir = dir - 2.0 * wave_normal.dot(dir) * wave_normal;
        if reflect_dir.y <= 0.0 {
            return None;
        }
        let sky = self.views.sky_distance as f64;
        let hit = tracer.trace(surface_point + reflect_dir * 1e-6, reflect_dir, sky);
        let truth = match hit {
            Some(hit) => {
                let uv = self.reflection_uv(hit.point.as_vec3());
                let expected = optics::distance_beyond_plane(
                    optics::mirror_point(hit.point.as_vec3(), self.views.water_height),
                    self.views.water_height,
                );
                let shown = inside(uv) && {
                    let d = nearest(self.reflection, uv).w;
                    (d - expected).abs() <= 0.02 * expected + 0.05
                };
                let colour = if shown {
                    bilinear(self.reflection, uv, false).truncate()
                } else {
                    shade(scene, &hit, reflect_dir)
                };
                Truth { uv: shown.then_some(uv), hit: Some(hit), colour }
            }
            None => {
                let m = optics::mirror_direction(reflect_dir.as_vec3());
                let uv = optics::clip_to_uv(self.views.reflection_view_proj * m.extend(0.0));
                let colour = if inside(uv) { bilinear(self.reflection, uv, false).truncate() } else { Vec3::ZERO };
                Truth { uv: inside(uv).then_some(uv), hit: None, colour }
            }
        };
        Some(truth)
    }
}

/// The scene shader's lighting at a traced hit, for hits the reflection map
/// does not show (the face normal, turned towards the ray's origin, stands in
/// for the interpolated one; textures are not sampled).
fn shade(scene: &Scene, hit: &Hit, ray_dir: glam::DVec3) -> Vec3 {
    let object = &scene.objects[hit.object];
    let normal = if hit.normal.dot(ray_dir) > 0.0 { -hit.normal } else { hit.normal };
    let sun = normal.as_vec3().dot(scene.sun.direction).max(0.0);
    object.colour * (scene.sun.ambient + scene.sun.colour * sun)
}

/// Per-method results of the analysis frame.
struct MethodErrors {
    errors_px: Vec<f64>,
    heat: image::RgbImage,
    colour: Vec<[u8; 3]>,
    band: usize,
    band_sky: usize,
    band_wrong: usize,
    contact: usize,
    contact_sky: usize,
    outside: usize,
    valid: usize,
}

/// One method's counts, over one viewpoint or pooled over several.
#[derive(Clone, Debug, Default)]
struct Tally {
    errors_px: Vec<f64>,
    band: usize,
    band_sky: usize,
    band_wrong: usize,
    contact: usize,
    contact_sky: usize,
    outside: usize,
    valid: usize,
    /// FLIP summed over `flip_pixels` water pixels.
    flip_sum: f64,
    flip_pixels: usize,
}

impl Tally {
    fn of(errors: &MethodErrors, flip_mean: f64, water_pixels: usize) -> Tally {
        Tally {
            errors_px: errors.errors_px.clone(),
            band: errors.band,
            band_sky: errors.band_sky,
            band_wrong: errors.band_wrong,
            contact: errors.contact,
            contact_sky: errors.contact_sky,
            outside: errors.outside,
            valid: errors.valid,
            flip_sum: flip_mean * water_pixels as f64,
            flip_pixels: water_pixels,
        }
    }

    fn add(&mut self, other: &Tally) {
        self.errors_px.extend_from_slice(&other.errors_px);
        self.band += other.band;
        self.band_sky += other.band_sky;
        self.band_wrong += other.band_wrong;
        self.contact += other.contact;
        self.contact_sky += other.contact_sky;
        self.outside += other.outside;
        self.valid += other.valid;
        self.flip_sum += other.flip_sum;
        self.flip_pixels += other.flip_pixels;
    }

    fn errors(&self) -> ErrorSummary {
        let mut sorted = self.errors_px.clone();
        sorted.sort_by(f64::total_cmp);
        ErrorSummary {
            mean: sorted.iter().sum::<f64>() / sorted.len().max(1) as f64,
            p95: stats::quantile(&sorted, 0.95),
            max: sorted.last().copied().unwrap_or(f64::NAN),
        }
    }

    fn flip_mean(&self) -> f64 {
        self.flip_sum / self.flip_pixels.max(1) as f64
    }
}

/// A rate over no pixels (an empty band) is not a number.
fn rate(n: usize, of: usize) -> f64 {
    if of == 0 {
        f64::NAN
    } else {
        n as f64 / of as f64
    }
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
    let renderer_options = RendererOptions { analysis: true, methods: options.methods.clone(), ..Default::default() };
    let mut renderer = Renderer::new(gpu, scene, renderer_options)?;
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
        },
    )?;
    // The benchmark's renderer is done with.
    drop(timing.renderer);
    let water_pass = crate::renderer::PASS_NAMES.iter().position(|p| *p == "water").expect("a water pass");
    let cost = |method: Method| {
        let median = timing.report.methods.get(method.name()).map(|m| m.passes["water"].median_ms);
        let dbs = Shading::Lookup(Method::DBS);
        let ratio = bench::paired_pass_ratio(&timing.records, Shading::Lookup(method), dbs, water_pass);
        (median.unwrap_or(f64::NAN), ratio)
    };

    // Each variant's shader model, measured from its SPIR-V.
    let budgets = crate::shader_analysis::sm2::water_variants()?;
    let shader_model = |method: Method| {
        budgets
            .iter()
            .find(|b| b.module == method.fragment_shader(false))
            .map(|b| b.verdict().to_string())
            .unwrap_or_else(|| "unknown".into())
    };

    let mut measured: Vec<Measured> = Vec::new();
    let progress = bench::progress_bar_of(times.len() as u64, "tradeoff", "viewpoints traced and measured");
    for (i, &time) in times.iter().enumerate() {
        // One viewpoint's images in `out`; several in a folder each.
        let dir = if times.len() == 1 { out.to_path_buf() } else { out.join(format!("viewpoint-{i:02}")) };
        measured.push(measure(gpu, scene, &mut renderer, options, time, global_distance, (&dir, staged))?);
        progress.inc(1);
    }
    progress.finish_and_clear();

    // The figures over every viewpoint's pixels together.
    let first = &measured[0];
    let mut methods = BTreeMap::new();
    for (n, (name, method, k, _)) in first.tallies.iter().enumerate() {
        let mut pooled = Tally::default();
        measured.iter().for_each(|m| pooled.add(&m.tallies[n].3));
        let (water_ms, water_ratio_to_dbs) = cost(*method);
        methods.insert(
            name.clone(),
            MethodFigures {
                water_ms,
                water_ratio_to_dbs,
                lookup_error_px: pooled.errors(),
                gap_rate: rate(pooled.band_sky + pooled.band_wrong, pooled.band),
                band_sky_rate: rate(pooled.band_sky, pooled.band),
                band_wrong_object_rate: rate(pooled.band_wrong, pooled.band),
                contact_gap_rate: rate(pooled.contact_sky, pooled.contact),
                flip_mean: pooled.flip_mean(),
                outside_map_rate: rate(pooled.outside, pooled.valid),
                shader_model: shader_model(*method),
                typical_k: *k,
            },
        );
    }
    let (viewpoints, path) = if measured.len() > 1 { along_path(&measured) } else { (Vec::new(), BTreeMap::new()) };
    let sum = |f: &dyn Fn(&Measured) -> usize| measured.iter().map(f).sum::<usize>();
    Ok(TradeoffReport {
        scene: scene.name.clone(),
        device: gpu.info.name.clone(),
        driver: gpu.info.driver.clone(),
        size: first.size,
        reflection_map_size: first.reflection_map_size,
        water_pixels: sum(&|m| m.water_pixels),
        measured_pixels: sum(&|m| m.measured_pixels),
        band_pixels: sum(&|m| m.band_pixels),
        band_unreachable_pixels: sum(&|m| m.band_unreachable_pixels),
        below_horizon_pixels: sum(&|m| m.below_horizon_pixels),
        global_distance: global_distance as f64,
        timing_frames: options.frames,
        methods,
        viewpoints,
        path,
    })
}

/// Each viewpoint's figures, and per method the mean over the viewpoints
/// and the worst of them.
fn along_path(measured: &[Measured]) -> (Vec<Viewpoint>, BTreeMap<String, PathFigures>) {
    let viewpoints: Vec<Viewpoint> = measured
        .iter()
        .map(|m| Viewpoint {
            time: m.time,
            camera: m.camera,
            water_pixels: m.water_pixels,
            measured_pixels: m.measured_pixels,
            methods: m
                .tallies
                .iter()
                .map(|(name, _, _, t)| {
                    let errors = t.errors();
                    let figures = ViewpointFigures {
                        lookup_error_px_mean: errors.mean,
                        lookup_error_px_p95: errors.p95,
                        gap_rate: rate(t.band_sky + t.band_wrong, t.band),
                        contact_gap_rate: rate(t.contact_sky, t.contact),
                        flip_mean: t.flip_mean(),
                    };
                    (name.clone(), figures)
                })
                .collect(),
        })
        .collect();
    let mut path = BTreeMap::new();
    for name in viewpoints[0].methods.keys() {
        let series: Vec<(f64, &ViewpointFigures)> = viewpoints.iter().map(|v| (v.time, &v.methods[name])).collect();
        let mean = |f: &dyn Fn(&ViewpointFigures) -> f64| {
            let finite: Vec<f64> = series.iter().map(|(_, v)| f(v)).filter(|x| x.is_finite()).collect();
            finite.iter().sum::<f64>() / finite.len().max(1) as f64
        };
        let worst =
            |f: &dyn Fn(&ViewpointFigures) -> f64| {
                series
                    .iter()
                    .map(|(t, v)| (f(v), *t))
                    .filter(|(x, _)| x.is_finite())
                    .fold((f64::NAN, f64::NAN), |a, b| if a.0.is_nan() || b.0 > a.0 { b } else { a })
            };
        let (worst_lookup, worst_lookup_time) = worst(&|v| v.lookup_error_px_mean);
        let (worst_flip, worst_flip_time) = worst(&|v| v.flip_mean);
        path.insert(
            name.clone(),
            PathFigures {
                lookup_error_px_mean: mean(&|v| v.lookup_error_px_mean),
                worst_lookup_error_px_mean: worst_lookup,
                worst_lookup_time,
                flip_mean: mean(&|v| v.flip_mean),
                worst_flip_mean: worst_flip,
                worst_flip_time,
            },
        );
    }
    (viewpoints, path)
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
    below_horizon_pixels: usize,
    /// Per measured variant: its name, method, typical constant, and counts.
    tallies: Vec<(String, Method, Option<f64>, Tally)>,
}

/// Every variant's error at the frame at `time`, against the truth traced
/// there; its heat maps and the truth's reflection staged in `out`.
fn measure(
    gpu: &Gpu,
    scene: &Scene,
    renderer: &mut Renderer,
    options: &TradeoffOptions,
    time: f32,
    global_distance: f32,
    (out, staged): (&Path, &mut output::Staged),
) -> Result<Measured> {
    // The maps do not depend on the method: read them once.
    let mut dbs = Frame::at(scene, Method::DBS, time);
    dbs.lookup.global_distance = global_distance;
    renderer.render(gpu, &dbs)?;
    let reflection = renderer.read_reflection_map(gpu)?;
    let normals = renderer.read_normal_map(gpu)?;
    let dbs_analysis = renderer.read_analysis(gpu)?.ok_or_else(|| Error::Unsupported("no analysis target".into()))?;
    reflection.check_finite()?;
    normals.check_finite()?;
    let views = renderer.views().clone();
    let placements = place_objects(scene, &dbs.transforms)?;
    let frame_inputs = FrameInputs::new(scene, &views, &placements, &dbs);
    let u = frame_inputs.uniforms;
    let frame = MapFrame {
        views: &views,
        reflection: &reflection,
        normals: &normals,
        inverse_reflection_view_proj: views.reflection_view_proj.inverse(),
        wave_origin: Vec2::new(u.water_grid[2], u.water_grid[3]),
        inverse_tile: u.wave_params[0],
    };
    let (width, height) = (views.output_size.width, views.output_size.height);
    let is_water = |t: [f32; 4]| t.iter().any(|c| *c != 0.0);

    // The truth, traced once per water pixel across the cores.
    let tracer = SceneTracer::new(scene, &placements, views.eye)?;
    let pixels: Vec<(u32, u32)> = (0..height)
        .flat_map(|y| (0..width).map(move |x| (x, y)))
        .filter(|&(x, y)| is_water(dbs_analysis.at(x, y)))
        .collect();
    let truths: Vec<Option<Truth>> = pixels.par_iter().map(|&(x, y)| frame.truth(scene, &tracer, x, y)).collect();
    let below_horizon = truths.iter().filter(|t| t.is_none()).count();
    let measured = truths.iter().filter(|t| matches!(t, Some(Truth { uv: Some(_), hit: Some(_), .. }))).count();
    let near = |t: &&Option<Truth>| matches!(t, Some(Truth { hit: Some(h), .. }) if h.distance < BAND_DISTANCE);
    let band = truths.iter().filter(near).filter(|t| matches!(t, Some(Truth { uv: Some(_), .. }))).count();
    let band_unreachable = truths.iter().filter(near).count() - band;

    // The truth's reflected colours, as an image.
    let mut truth_colour = vec![[0u8; 3]; (width * height) as usize];
    for (&(x, y), truth) in pixels.iter().zip(&truths) {
        if let Some(t) = truth {
            truth_colour[(y * width + x) as usize] = t.colour.to_array().map(output::srgb8);
        }
    }
    let truth_image = image::RgbImage::from_raw(width, height, truth_colour.concat()).expect("sized buffer");

    let typical_k = scene.water.typical_k;
    // A method that reads the typical constant is measured over a sweep of it.
    let mut entries: Vec<(String, Method, Option<f64>)> = Vec::new();
    for method in options.methods.iter().copied() {
        if method.reads(LookupParameter::TypicalK) {
            for multiple in TYPICAL_SWEEP {
                let k = typical_k * multiple;
                let name =
                    if multiple == 1.0 { method.name().to_string() } else { format!("{}-k{k:.2}", method.name()) };
                entries.push((name, method, Some(k)));
            }
        } else {
            entries.push((method.name().to_string(), method, None));
        }
    }
    entries.sort_by_key(|(_, method, _)| !method.reads(LookupParameter::TypicalK));

    let mut tallies = Vec::new();
    for (name, method, k) in entries {
        let lookup = Lookup { shading: Shading::Lookup(method), typical_k: k.unwrap_or(typical_k), global_distance };
        renderer.render(gpu, &Frame { lookup, ..dbs.clone() })?;
        let analysis = renderer.read_analysis(gpu)?.ok_or_else(|| Error::Unsupported("no analysis target".into()))?;
        analysis.check_finite()?;
        let errors = method_errors(&frame, &tracer, &analysis, &pixels, &truths);
        let method_image = image::RgbImage::from_raw(width, height, errors.colour.concat()).expect("sized buffer");
        let flip_mean = flip_over(&truth_image, &method_image, &pixels);
        staged.png(&out.join(format!("heat-{name}.png")), &errors.heat)?;
        tallies.push((name, method, k, Tally::of(&errors, flip_mean, pixels.len())));
    }
    staged.png(&out.join("truth-reflection.png"), &truth_image)?;
    Ok(Measured {
        time: time as f64,
        camera: dbs.camera.position.to_array(),
        size: [width, height],
        reflection_map_size: [views.reflection_size.width, views.reflection_size.height],
        water_pixels: pixels.len(),
        measured_pixels: measured,
        band_pixels: band,
        band_unreachable_pixels: band_unreachable,
        below_horizon_pixels: below_horizon,
        tallies,
    })
}

fn method_errors(
    frame: &MapFrame,
    tracer: &SceneTracer,
    analysis: &FloatImage,
    pixels: &[(u32, u32)],
    truths: &[Option<Truth>],
) -> MethodErrors {
    let views = frame.views;
    let (width, height) = (views.output_size.width, views.output_size.height);
    let map = Vec2::new(views.reflection_size.width as f32, views.reflection_size.height as f32);
    let lut = nv_flip::magma_lut().to_vec();
    let mut heat = image::RgbImage::new(width, height);
    let mut colour = vec![[0u8; 3]; (width * height) as usize];
    let mut errors = MethodErrors {
        errors_px: Vec::new(),
        heat: image::RgbImage::new(1, 1),
        colour: Vec::new(),
        band: 0,
        band_sky: 0,
        band_wrong: 0,
        contact: 0,
        contact_sky: 0,
        outside: 0,
        valid: 0,
    };
    for (&(x, y), truth) in pixels.iter().zip(truths) {
        let Some(truth) = truth else {
            heat.put_pixel(x, y, image::Rgb([40, 40, 60]));
            continue;
        };
        let t = analysis.at(x, y);
        let (uv, looked_up, unperturbed) = (Vec2::new(t[0], t[1]), t[2], t[3]);
        errors.valid += 1;
        if unperturbed < CONTACT_DISTANCE {
            errors.contact += 1;
            if looked_up >= views.sky_distance * 0.999 {
                errors.contact_sky += 1;
            }
        }
        if !inside(uv) {
            errors.outside += 1;
        }
        let c = bilinear(frame.reflection, uv, false).truncate();
        colour[(y * width + x) as usize] = c.to_array().map(output::srgb8);
        match (truth.uv, truth.hit) {
            (Some(true_uv), Some(_)) => {
                let e = ((uv - true_uv) * map).length() as f64;
                errors.errors_px.push(e);
                let level = ((e as f32 / HEAT_MAP_MAX_PX).clamp(0.0, 1.0) * 255.0) as usize;
                heat.put_pixel(x, y, image::Rgb([lut[3 * level], lut[3 * level + 1], lut[3 * level + 2]]));
            }
            _ => heat.put_pixel(x, y, image::Rgb([90, 90, 90])),
        }
        // The band: pixels whose true hit is near (along each waterline) and
        // shows in the reflection map, so that a lookup can find it.
        if let (Some(hit), Some(_)) = (truth.hit.filter(|h| h.distance < BAND_DISTANCE), truth.uv) {
            errors.band += 1;
            if looked_up >= views.sky_distance * 0.999 {
                errors.band_sky += 1;
            } else if frame.shown_object(tracer, uv).is_some_and(|object| object != hit.object) {
                // (A lookup the map shows as geometry where the tracer finds
                // none sits on a silhouette, within a texel: not counted.)
                errors.band_wrong += 1;
            }
        }
    }
    errors.heat = heat;
    errors.colour = colour;
    errors
}

/// Mean FLIP error between two images over the listed pixels.
fn flip_over(reference: &image::RgbImage, test: &image::RgbImage, pixels: &[(u32, u32)]) -> f64 {
    let width = reference.width();
    let error = stats::flip_error(reference, test);
    let sum: f64 = pixels.iter().map(|&(x, y)| error[(y * width + x) as usize] as f64).sum();
    sum / pixels.len().max(1) as f64
}

impl TradeoffReport {
    /// Methods in the order of the table: the typical sweep, then the rest.
    pub fn ordered(&self) -> Vec<&str> {
        let mut names: Vec<&str> =
            self.methods.keys().map(|k| k.as_str()).filter(|k| k.starts_with("typical")).collect();
        names.sort_by(|a, b| {
            let k = |n: &str| self.methods[n].typical_k.unwrap_or(0.0);
            k(a).total_cmp(&k(b))
        });
        for m in Method::every() {
            if m != Method::TYPICAL && self.methods.contains_key(m.name()) {
                names.push(m.name());
            }
        }
        names
    }

    pub fn table(&self) -> String {
        let mut s = format!(
            "waterline tradeoff: {} at {}x{} (reflection map {}x{}) on {}\n",
            self.scene,
            self.size[0],
            self.size[1],
            self.reflection_map_size[0],
            self.reflection_map_size[1],
            self.device
        );
        s += &format!(
            "{} water pixels; {} with a true hit shown in the reflection map; {} in the band (true hit within {BAND_DISTANCE} m and shown in the map; {} more that near are not in the map); {} perturbed rays below the horizon\n",
            self.water_pixels, self.measured_pixels, self.band_pixels, self.band_unreachable_pixels, self.below_horizon_pixels
        );
        s += &format!("global distance: {:.2} m (the median d)\n", self.global_distance);
        s += &format!(
            "gap: in the band, lookups that sample sky or another object; contact: of the pixels whose unperturbed lookup sees geometry within {CONTACT_DISTANCE} m of the water, lookups that sample sky\n\n"
        );
        s += &format!(
            "{:<16} {:>9} {:>21} {:>22} {:>8} {:>8} {:>7} {:>8} {:>8}  {}\n",
            "method",
            "water ms",
            "x dbs [95% CI]",
            "lookup px mean/p95/max",
            "gap",
            "contact",
            "FLIP",
            "outside",
            "k",
            "shader"
        );
        for name in self.ordered() {
            let m = &self.methods[name];
            let e = &m.lookup_error_px;
            let r = &m.water_ratio_to_dbs;
            // A rate over no pixels (an empty band) is not a number: "-".
            let percent = |rate: f64, decimals: usize| {
                if rate.is_finite() {
                    format!("{:.*}%", decimals, 100.0 * rate)
                } else {
                    "-".to_string()
                }
            };
            s += &format!(
                "{:<16} {:>9.2} {:>21} {:>22} {:>8} {:>8} {:>7.4} {:>8} {:>8}  {}\n",
                name,
                m.water_ms,
                format!("{:.3} [{:.3}, {:.3}]", r.median, r.ci95_low, r.ci95_high),
                format!("{:.2} / {:.1} / {:.0}", e.mean, e.p95, e.max),
                percent(m.gap_rate, 1),
                percent(m.contact_gap_rate, 1),
                m.flip_mean,
                percent(m.outside_map_rate, 2),
                m.typical_k.map(|k| format!("{k:.2}")).unwrap_or_else(|| "-".into()),
                m.shader_model
            );
        }
        if !self.path.is_empty() {
            s += &format!(
                "\nalong the path, {} viewpoints from t = {:.2} s to {:.2} s: per viewpoint, the mean lookup error (px) and FLIP; their mean and the worst viewpoint\n",
                self.viewpoints.len(),
                self.viewpoints.first().map_or(0.0, |v| v.time),
                self.viewpoints.last().map_or(0.0, |v| v.time)
            );
            s += &format!(
                "{:<16} {:>10} {:>18} {:>10} {:>18}\n",
                "method", "px mean", "px worst (at t)", "FLIP mean", "FLIP worst (at t)"
            );
            for name in self.ordered() {
                let p = &self.path[name];
                s += &format!(
                    "{:<16} {:>10.2} {:>18} {:>10.4} {:>18}\n",
                    name,
                    p.lookup_error_px_mean,
                    format!("{:.2} ({:.2} s)", p.worst_lookup_error_px_mean, p.worst_lookup_time),
                    p.flip_mean,
                    format!("{:.4} ({:.2} s)", p.worst_flip_mean, p.worst_flip_time)
                );
            }
        }
        s
    }
}

/// Writes tradeoff.json and the Pareto plot (SVG and PNG) of water-pass cost
/// against mean lookup error.
/// (Staged: the caller commits them with the rest of the run's outputs.)
pub fn write_report(report: &TradeoffReport, out: &Path, staged: &mut output::Staged) -> Result<()> {
    let json =
        serde_json::to_string_pretty(report).map_err(|e| Error::InvalidParameter(format!("tradeoff.json: {e}")))?;
    staged.write(&out.join("tradeoff.json"), json.as_bytes())?;
    let points: Vec<(String, f64, f64, bool)> = report
        .ordered()
        .into_iter()
        .map(|n| {
            let m = &report.methods[n];
            (n.to_string(), m.water_ms, m.lookup_error_px.mean, m.shader_model == "ps_2_0")
        })
        .collect();
    let title =
        format!("Cost against accuracy: {} {}x{}, {}", report.scene, report.size[0], report.size[1], report.device);
    let svg = crate::lab::plot::pareto_svg(&title, &points);
    staged.write(&out.join("pareto.svg"), svg.as_bytes())?;
    if !report.viewpoints.is_empty() {
        // The paper's methods and the march along the path (the sweep's other
        // constants would crowd it).
        let shown = ["typical", "dbs", "dbp", "global", "direction", "secant", "adaptive", "march"];
        let series: Vec<(String, Vec<(f64, f64)>)> = report
            .ordered()
            .into_iter()
            .filter(|name| shown.contains(name))
            .map(|name| {
                let points = report.viewpoints.iter().map(|v| (v.time, v.methods[name].lookup_error_px_mean)).collect();
                (name.to_string(), points)
            })
            .collect();
        let svg = crate::lab::plot::line_chart_svg(
            &format!(
                "Mean lookup error at each viewpoint along the path: {} {}x{}",
                report.scene, report.size[0], report.size[1]
            ),
            "path time (s)",
            "reflection-map pixels",
            &series,
        );
        staged.write(&out.join("viewpoints.svg"), svg.as_bytes())?;
        staged.png(&out.join("viewpoints.png"), &crate::lab::plot::svg_to_png(&svg)?)?;
    }
    staged.png(&out.join("pareto.png"), &crate::lab::plot::svg_to_png(&svg)?)
}
