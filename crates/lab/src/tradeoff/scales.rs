//! The reflection map's size as a knob (`tradeoff --scales`): every method
//! measured at every scale, its cost paired across the scales, and the
//! Pareto front over method x scale.
//!
//! The cost of a method at a scale is what a user adds to a frame by
//! choosing it: the reflection pass (which the scale sizes) and the water
//! pass together, over typical's at the default scale, in microseconds per
//! megapixel of the output. One renderer per scale renders every method in
//! each round, so the differences are paired round by round as the
//! benchmark pairs its methods. The error is the final picture's FLIP
//! against the reference, the whole frame traced.

use std::path::Path;

use serde::Serialize;

use super::{TradeoffOptions, TradeoffReport};
use crate::bench;
use crate::stats::{paired_ratio, Ratio};
use waterline::error::{Error, Result};
use waterline::frame::{Frame, Lookup};
use waterline::gpu::Gpu;
use waterline::method::{Method, Shading};
use waterline::output;
use waterline::renderer::{Pass, Renderer, RendererOptions};
use waterline::scene::Scene;

/// The layout of scales.json (its `schema_version`).
pub const SCALES_SCHEMA_VERSION: u32 = 1;

/// One method at one reflection-map scale.
#[derive(Clone, Debug, Serialize)]
pub struct ScalePoint {
    pub method: String,
    pub reflection_scale: f64,
    pub reflection_map_size: [u32; 2],
    /// Reflection and water passes over typical's at scale 1, paired by
    /// round: microseconds per megapixel of the output.
    pub added_us_per_megapixel: Ratio,
    pub picture_flip_mean: f64,
    pub centre_flip_mean: f64,
    pub lookup_angle_deg_mean: f64,
    pub contact_gap_rate: f64,
    /// No other point is both cheaper and closer to the reference.
    pub on_front: bool,
}

/// scales.json, after `schema_version` and `waterline_version`.
#[derive(Clone, Debug, Serialize)]
pub struct ScalesReport {
    pub scene: String,
    pub device: String,
    pub size: [u32; 2],
    pub scales: Vec<f64>,
    pub timing_frames: usize,
    pub points: Vec<ScalePoint>,
}

/// Runs the trade-off at each reflection scale of `scales` (each into
/// `out/scale-<s>/`, with its own report), then times every method at every
/// scale side by side. Returns the per-scale reports and the joint one.
pub fn run(
    gpu: &Gpu,
    scene: &Scene,
    options: &TradeoffOptions,
    scales: &[f64],
    out: &Path,
    staged: &mut output::Staged,
) -> Result<(Vec<TradeoffReport>, ScalesReport)> {
    if scales.is_empty() {
        return Err(Error::InvalidParameter("--scales names no scale".into()));
    }
    for &s in scales {
        options.scales.with_reflection(s, "--scales")?;
    }
    let mut reports = Vec::new();
    for &s in scales {
        let at = TradeoffOptions { scales: options.scales.with_reflection(s, "--scales")?, ..options.clone() };
        let dir = out.join(format!("scale-{s}"));
        let report = super::run(gpu, scene, &at, &dir, staged)?;
        super::write_report(&report, &dir, staged)?;
        reports.push(report);
    }
    let costs = paired_costs(gpu, scene, options, scales)?;
    let mut points = Vec::new();
    for (report, &s) in reports.iter().zip(scales) {
        for method in &options.methods {
            let (Some(m), Some(cost)) = (report.methods.get(method.name()), costs.get(&(method.name(), s.to_bits())))
            else {
                continue;
            };
            points.push(ScalePoint {
                method: method.name().to_string(),
                reflection_scale: s,
                reflection_map_size: report.reflection_map_size,
                added_us_per_megapixel: cost.clone(),
                picture_flip_mean: m.picture_flip_mean,
                centre_flip_mean: m.centre_flip_mean,
                lookup_angle_deg_mean: m.lookup_angle_deg.mean,
                contact_gap_rate: m.contact_gap_rate,
                on_front: false,
            });
        }
    }
    let cost_error: Vec<(f64, f64)> =
        points.iter().map(|p| (p.added_us_per_megapixel.median, p.picture_flip_mean)).collect();
    for (i, p) in points.iter_mut().enumerate() {
        let (c, e) = cost_error[i];
        p.on_front = !cost_error.iter().any(|&(c2, e2)| c2 <= c && e2 < e || c2 < c && e2 <= e);
    }
    let joint = ScalesReport {
        scene: scene.name.clone(),
        device: gpu.info.name.clone(),
        size: scene.size,
        scales: scales.to_vec(),
        timing_frames: options.frames,
        points,
    };
    Ok((reports, joint))
}

/// The reflection and water passes of every method at every scale, over
/// typical's at scale 1, paired by round: keyed by (method, scale's bits).
fn paired_costs(
    gpu: &Gpu,
    scene: &Scene,
    options: &TradeoffOptions,
    scales: &[f64],
) -> Result<std::collections::BTreeMap<(&'static str, u64), Ratio>> {
    // The baseline's scale is timed too, if it is not among those asked for.
    let mut timed: Vec<f64> = scales.to_vec();
    if !timed.contains(&1.0) {
        timed.push(1.0);
    }
    let mut renderers = Vec::new();
    for &s in &timed {
        let renderer_options = RendererOptions {
            methods: options.methods.clone(),
            scales: options.scales.with_reflection(s, "--scales")?,
            ..Default::default()
        };
        renderers.push(Renderer::new(gpu, scene, renderer_options)?);
    }
    let (reflection, water) = (Pass::Reflection, Pass::Water);
    let rounds = options.warmup + options.frames;
    let steps = rounds * timed.len() * options.methods.len();
    let progress = bench::progress_bar_of(steps as u64, "tradeoff", "frames timed across the scales");
    // Per round, (method, scale index) -> reflection + water ms.
    let mut times: Vec<std::collections::BTreeMap<(&'static str, usize), f64>> = Vec::new();
    for round in 0..rounds {
        let mut this_round = std::collections::BTreeMap::new();
        let base = Frame::at(scene, Method::DBS, options.time + round as f32 * bench::SECONDS_PER_ROUND);
        // Each round starts at another scale and method, so that none is
        // always first after the others.
        for i in 0..timed.len() {
            let si = (round + i) % timed.len();
            for k in 0..options.methods.len() {
                let method = options.methods[(round + k) % options.methods.len()];
                let lookup = Lookup { shading: Shading::Lookup(method), ..Lookup::new(scene, method) };
                let stats = renderers[si].render(gpu, &Frame { lookup, ..base.clone() })?;
                this_round.insert((method.name(), si), stats.pass_ms[reflection] + stats.pass_ms[water]);
                progress.inc(1);
            }
        }
        if round >= options.warmup {
            times.push(this_round);
        }
    }
    progress.finish_and_clear();
    let megapixels = scene.size[0] as f64 * scene.size[1] as f64 / 1e6;
    let baseline = timed.iter().position(|&s| s == 1.0).expect("scale 1 is timed");
    let mut costs = std::collections::BTreeMap::new();
    for (si, &s) in timed.iter().enumerate().take(scales.len()) {
        for method in &options.methods {
            let added: Vec<f64> = times
                .iter()
                .filter_map(|r| {
                    Some(
                        (r.get(&(method.name(), si))? - r.get(&(Method::TYPICAL.name(), baseline))?) * 1000.0
                            / megapixels,
                    )
                })
                .collect();
            costs.insert((method.name(), s.to_bits()), paired_ratio(&added));
        }
    }
    Ok(costs)
}

impl ScalesReport {
    pub fn table(&self) -> String {
        let mut s = format!(
            "\nwaterline tradeoff --scales: {} at {}x{} on {}: each method at each reflection-map scale; cost: the reflection and water passes over typical's at scale 1, paired round by round (us per megapixel of the output); error: the picture's FLIP against the reference; * on the Pareto front\n",
            self.scene, self.size[0], self.size[1], self.device
        );
        s += &format!(
            "{:<16} {:>6} {:>11} {:>24} {:>13} {:>12} {:>10}\n",
            "method", "scale", "map", "+us/MP [95% CI]", "picture FLIP", "centre FLIP", "angle deg"
        );
        for p in &self.points {
            let c = &p.added_us_per_megapixel;
            s += &format!(
                "{:<16} {:>6} {:>11} {:>24} {:>13.4} {:>12.4} {:>10.2}{}\n",
                p.method,
                p.reflection_scale,
                format!("{}x{}", p.reflection_map_size[0], p.reflection_map_size[1]),
                format!("{:.0} [{:.0}, {:.0}]", c.median, c.ci95_low, c.ci95_high),
                p.picture_flip_mean,
                p.centre_flip_mean,
                p.lookup_angle_deg_mean,
                if p.on_front { " *" } else { "" }
            );
        }
        s
    }
}

/// Writes scales.json and the Pareto plot over method x scale.
pub fn write_report(report: &ScalesReport, out: &Path, staged: &mut output::Staged) -> Result<()> {
    let json = crate::json::versioned_json("scales.json", SCALES_SCHEMA_VERSION, report)?;
    staged.write(&out.join("scales.json"), json.as_bytes())?;
    let points: Vec<(String, f64, f64, bool)> = report
        .points
        .iter()
        .map(|p| {
            let fits = Method::every().any(|m| m.name() == p.method && m.row().fits_ps_2_0);
            (format!("{}@{}", p.method, p.reflection_scale), p.added_us_per_megapixel.median, p.picture_flip_mean, fits)
        })
        .collect();
    let title = format!(
        "Cost against accuracy over method x map scale: {} {}x{}, {}",
        report.scene, report.size[0], report.size[1], report.device
    );
    let svg = crate::plot::pareto_svg(
        &title,
        (
            "reflection + water passes over typical's at scale 1, us per megapixel",
            "picture FLIP against the reference (mean)",
        ),
        &points,
    );
    staged.write(&out.join("pareto-scales.svg"), svg.as_bytes())?;
    staged.png(&out.join("pareto-scales.png"), &crate::plot::svg_to_png(&svg)?)
}
