//! The benchmark: frame timings of the lookup methods against each other and
//! against the floor (the same work with constant-output fragment shaders),
//! measured side by side in one run, as the paper's Table 1 does for DBS
//! against typical.

use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::Path;

use serde::Serialize;

use super::stats::{paired_ratio, summary, Ratio, Summary};
use waterline::error::{Error, Result};
use waterline::frame::{Frame, Lookup};
use waterline::gpu::Gpu;
use waterline::method::{Method, Shading};
use waterline::output;
use waterline::renderer::{FrameStats, Pass, Renderer, RendererOptions};
use waterline::scene::Scene;
use waterline::views::MapScales;

/// The passes a benchmark reports (the analysis pass is not run).
pub const BENCH_PASSES: [Pass; 6] =
    [Pass::Reflection, Pass::Refraction, Pass::Waves, Pass::Water, Pass::Objects, Pass::Sky];

/// Frames per second of the paper's Table 1 (1024x768, 32 768 water and
/// 22 407 geometry polygons), for reference beside today's figures.
pub const PAPER_TABLE_1: [(&str, f64, f64); 2] = [("GeForce 6600GT", 86.0, 94.0), ("GeForce 7800GT", 215.0, 221.0)];

/// The waves advance by this much between rounds, as at 60 frames a second.
pub const SECONDS_PER_ROUND: f32 = 1.0 / 60.0;

#[derive(Clone, Debug)]
pub struct BenchOptions {
    pub methods: Vec<Method>,
    pub frames: usize,
    pub warmup: usize,
    /// The distance of `Method::GLOBAL` (and the adaptive method's probe);
    /// `frame::DEFAULT_GLOBAL_DISTANCE` when None.
    pub global_distance: Option<f32>,
    /// How many times each frame draws the water pass (1 unless asked):
    /// on a fast GPU one draw is too short for its timestamps to resolve.
    /// The water figures are per draw; the frame's include every draw.
    pub water_repeats: u32,
    /// Measure along the scene's paths: the measured rounds spread evenly
    /// from their start to their end, each round's methods at the same
    /// path time. Otherwise the camera and objects stay at the paths' start
    /// and only the waves move.
    pub path: bool,
    /// The maps' sizes (`RendererOptions::scales`).
    pub scales: MapScales,
}

#[derive(Clone, Debug, Serialize)]
pub struct PassSummary {
    pub median_ms: f64,
    pub p5_ms: f64,
    pub p95_ms: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct MethodReport {
    pub fps: f64,
    /// GPU time of the frame (first to last timestamp).
    pub frame_ms: Summary,
    /// Host time from submit to the host seeing the frame done (with frames
    /// in flight, that includes queueing behind the frame before).
    pub wall_ms: Summary,
    pub passes: BTreeMap<String, PassSummary>,
    /// Paired by round: this method's frame over typical's in the same round.
    pub ratio_to_typical: Option<Ratio>,
    /// Paired by round: this method's frame over the floor's in the same round.
    pub ratio_to_floor: Option<Ratio>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Triangles {
    pub reflection: u64,
    pub refraction: u64,
    pub objects: u64,
    /// The water grid's in the main view, every draw of it: the repeats,
    /// and the sun's glint's where the scene has one. A lookup method's
    /// frame (the floor draws no glint).
    pub water: u64,
}

#[derive(Clone, Debug, Serialize)]
pub struct PathSpan {
    pub start: f64,
    pub end: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct PaperFigure {
    pub device: String,
    pub dbs_fps: f64,
    pub typical_fps: f64,
}

/// The layout of bench.json (its `schema_version`): raised whenever a key
/// is renamed, removed or changes meaning (docs/tradeoff.md, "The JSON files").
pub const BENCH_SCHEMA_VERSION: u32 = 1;

/// bench.json, after `schema_version` and `waterline_version`.
#[derive(Clone, Debug, Serialize)]
pub struct BenchReport {
    pub scene: String,
    pub device: String,
    pub device_kind: String,
    pub driver: String,
    pub lp_num_threads: Option<String>,
    pub size: [u32; 2],
    pub reflection_map_size: [u32; 2],
    /// One texel when nothing of the scene is below the water.
    pub refraction_map_size: [u32; 2],
    /// The maps' pixel counts as fractions of the output's (`--reflection-scale`, `--refraction-scale`).
    pub reflection_scale: f64,
    pub refraction_scale: f64,
    /// Measured frames per method (after the warm-up).
    pub frames: usize,
    pub warmup: usize,
    /// The span of path time the measured rounds spread over (`--path`).
    pub path: Option<PathSpan>,
    /// Of the last frame measured.
    pub triangles_per_frame: Triangles,
    /// Each method's report; `floor` is one of them.
    pub methods: BTreeMap<String, MethodReport>,
    pub paper_table_1: Vec<PaperFigure>,
}

/// One measured frame, for frames.csv.
#[derive(Clone, Debug)]
pub struct FrameRecord {
    pub round: usize,
    pub shading: Shading,
    pub stats: FrameStats,
}

pub struct BenchRun {
    pub report: BenchReport,
    pub records: Vec<FrameRecord>,
    pub renderer: Renderer,
}

/// Runs the benchmark: the floor and every method, interleaved frame by frame
/// (the order rotating each round), so that the machine's drift falls on all
/// of them alike. Warm-up rounds are discarded.
pub fn run(gpu: &Gpu, scene: &Scene, options: &BenchOptions) -> Result<BenchRun> {
    if options.frames < 2 {
        return Err(Error::InvalidParameter(format!("--frames {}: at least 2 frames are needed", options.frames)));
    }
    if options.methods.is_empty() {
        return Err(Error::InvalidParameter("--methods names no method".into()));
    }
    let span = scene.time_span();
    if options.path && span.is_none() {
        return Err(Error::InvalidParameter(format!(
            "--path: {} has no camera or object path to measure along",
            scene.path.display()
        )));
    }
    let (start, end) = span.unwrap_or((0.0, 0.0));
    // The frame of a round: with `path`, the warm-up at the start and the
    // measured rounds spread along the path; otherwise the paths' start
    // with the waves advancing as at 60 frames a second.
    let still = Frame::at(scene, Method::DBS, start as f32);
    let frame_of = |round: usize| {
        if options.path {
            let measured = round.saturating_sub(options.warmup);
            let t = start + (end - start) * measured as f64 / (options.frames - 1) as f64;
            Frame::at(scene, Method::DBS, t as f32)
        } else {
            Frame { time: start as f32 + round as f32 * SECONDS_PER_ROUND, ..still.clone() }
        }
    };
    let renderer_options = RendererOptions {
        floor: true,
        methods: options.methods.clone(),
        water_repeats: options.water_repeats.max(1),
        scales: options.scales,
        ..Default::default()
    };
    let mut renderer = Renderer::new(gpu, scene, renderer_options)?;
    let mut lookup = Lookup::new(scene, Method::DBS);
    if let Some(d) = options.global_distance {
        lookup.global_distance = d;
    }
    // Each method once, in the order given.
    let mut shadings = vec![Shading::Floor];
    for &m in &options.methods {
        if !shadings.contains(&Shading::Lookup(m)) {
            shadings.push(Shading::Lookup(m));
        }
    }

    // Frames are submitted back to back (the renderer keeps several in
    // flight, with no wait per frame); each one's timestamps come back when
    // its slot is reused, and are matched to its round by its id.
    let rounds = options.warmup + options.frames;
    let progress = progress_bar((rounds * shadings.len()) as u64);
    let mut records = Vec::with_capacity(options.frames * shadings.len());
    let mut rounds_by_id = BTreeMap::new();
    let mut last_stats = None;
    let mut keep = |stats: FrameStats, rounds_by_id: &mut BTreeMap<u64, usize>| {
        if let Some(round) = rounds_by_id.remove(&stats.id) {
            if round >= options.warmup {
                records.push(FrameRecord {
                    round: round - options.warmup,
                    shading: stats.shading,
                    stats: stats.clone(),
                });
            }
        }
        last_stats = Some(stats);
        progress.inc(1);
    };
    for round in 0..rounds {
        let base = frame_of(round);
        for k in 0..shadings.len() {
            let shading = shadings[(round + k) % shadings.len()];
            let frame = Frame { lookup: Lookup { shading, ..lookup }, ..base.clone() };
            let (id, retired) = renderer.submit(gpu, &frame)?;
            rounds_by_id.insert(id, round);
            if let Some(stats) = retired {
                keep(stats, &mut rounds_by_id);
            }
        }
    }
    for stats in renderer.finish(gpu)? {
        keep(stats, &mut rounds_by_id);
    }
    progress.finish_and_clear();
    let Some(last) = last_stats else {
        return Err(Error::InvalidParameter("no frame was rendered".into()));
    };

    let mut methods = BTreeMap::new();
    for &shading in &shadings {
        methods.insert(shading.name().to_string(), method_report(&records, shading, options.frames));
    }
    let info = &gpu.info;
    let report = BenchReport {
        scene: scene.name.clone(),
        device: info.name.clone(),
        device_kind: info.kind.clone(),
        driver: info.driver.clone(),
        lp_num_threads: std::env::var("LP_NUM_THREADS").ok(),
        size: scene.size,
        reflection_map_size: [renderer.layout().reflection_size.width, renderer.layout().reflection_size.height],
        refraction_map_size: [renderer.layout().refraction_size.width, renderer.layout().refraction_size.height],
        reflection_scale: options.scales.reflection(),
        refraction_scale: options.scales.refraction(),
        frames: options.frames,
        warmup: options.warmup,
        path: options.path.then_some(PathSpan { start, end }),
        triangles_per_frame: Triangles {
            reflection: last.reflection_triangles,
            refraction: last.refraction_triangles,
            objects: last.main_triangles,
            water: records
                .iter()
                .rev()
                .find(|r| matches!(r.shading, Shading::Lookup(_)))
                .map_or(last.water_triangles, |r| r.stats.water_triangles),
        },
        methods,
        paper_table_1: PAPER_TABLE_1
            .iter()
            .map(|&(device, dbs_fps, typical_fps)| PaperFigure { device: device.into(), dbs_fps, typical_fps })
            .collect(),
    };
    Ok(BenchRun { report, records, renderer })
}

/// A progress bar on stderr for `len` steps of `what`, shown only on a terminal.
pub(crate) fn progress_bar_of(len: u64, command: &str, what: &str) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len);
    let template = format!("{command} {{bar:40}} {{pos}}/{{len}} {what}, {{eta}} left");
    if let Ok(style) = indicatif::ProgressStyle::with_template(&template) {
        bar.set_style(style);
    }
    bar
}

fn progress_bar(len: u64) -> indicatif::ProgressBar {
    progress_bar_of(len, "bench", "frames")
}

/// Frames of one shading in round order.
fn frames_of(records: &[FrameRecord], shading: Shading) -> Vec<&FrameStats> {
    records.iter().filter(|r| r.shading == shading).map(|r| &r.stats).collect()
}

fn method_report(records: &[FrameRecord], shading: Shading, frames: usize) -> MethodReport {
    let own = frames_of(records, shading);
    let frame_ms: Vec<f64> = own.iter().map(|s| s.gpu_ms).collect();
    let wall_ms: Vec<f64> = own.iter().map(|s| s.wall_ms).collect();
    let mut passes = BTreeMap::new();
    for pass in BENCH_PASSES {
        let values: Vec<f64> = own.iter().map(|s| s.pass_ms[pass]).collect();
        let s = summary(&values);
        passes.insert(pass.name().to_string(), PassSummary { median_ms: s.median, p5_ms: s.p5, p95_ms: s.p95 });
    }
    let ratio_to = |other: Shading| {
        let theirs = frames_of(records, other);
        if theirs.len() != frames || own.len() != frames {
            return None;
        }
        let ratios: Vec<f64> = own.iter().zip(&theirs).map(|(a, b)| a.gpu_ms / b.gpu_ms).collect();
        Some(paired_ratio(&ratios))
    };
    let frame = summary(&frame_ms);
    MethodReport {
        fps: 1000.0 / frame.median,
        frame_ms: frame,
        wall_ms: summary(&wall_ms),
        passes,
        ratio_to_typical: ratio_to(Shading::Lookup(Method::TYPICAL)),
        ratio_to_floor: ratio_to(Shading::Floor),
    }
}

/// One pass's time under `shading` over its time under `base`, paired by
/// round (the frames of a round ran back to back): the median of the
/// per-round ratios with their 95 % interval.
pub fn paired_pass_ratio(records: &[FrameRecord], shading: Shading, base: Shading, pass: Pass) -> Ratio {
    paired_ratio(&paired_by_round(records, shading, base, pass, |a, b| a / b))
}

/// One pass's time under `shading` less its time under `base`, paired by
/// round as `paired_pass_ratio` pairs them: the median of the per-round
/// differences (ms) with their 95 % interval, by the same order statistics.
pub fn paired_pass_difference(records: &[FrameRecord], shading: Shading, base: Shading, pass: Pass) -> Ratio {
    paired_ratio(&paired_by_round(records, shading, base, pass, |a, b| a - b))
}

/// `pair(time under shading, time under base)` for each round both ran.
fn paired_by_round(
    records: &[FrameRecord],
    shading: Shading,
    base: Shading,
    pass: Pass,
    pair: fn(f64, f64) -> f64,
) -> Vec<f64> {
    let base_by_round: BTreeMap<usize, f64> =
        records.iter().filter(|r| r.shading == base).map(|r| (r.round, r.stats.pass_ms[pass])).collect();
    records
        .iter()
        .filter(|r| r.shading == shading)
        .filter_map(|r| base_by_round.get(&r.round).map(|b| pair(r.stats.pass_ms[pass], *b)))
        .collect()
}

impl BenchReport {
    /// The table printed to stdout.
    pub fn table(&self) -> String {
        let mut s = String::new();
        let threads = self.lp_num_threads.as_deref().unwrap_or("unset");
        s += &format!(
            "waterline bench: {} at {}x{} (reflection map {}x{}), {} frames per method after {} warm-up\n",
            self.scene,
            self.size[0],
            self.size[1],
            self.reflection_map_size[0],
            self.reflection_map_size[1],
            self.frames,
            self.warmup
        );
        if let Some(p) = &self.path {
            s += &format!(
                "along the path: round r at t = {:.3} + r x {:.4} s (every method of a round at the same time)\n",
                p.start,
                (p.end - p.start) / (self.frames.max(2) - 1) as f64
            );
        }
        s += &format!(
            "device: {} ({}), driver: {}, LP_NUM_THREADS: {threads}\n",
            self.device, self.device_kind, self.driver
        );
        let t = &self.triangles_per_frame;
        s += &format!(
            "triangles per frame after culling: reflection {}, refraction {}, objects {}, water {}\n\n",
            t.reflection, t.refraction, t.objects, t.water
        );
        s += &format!(
            "{:<8} {:>7} {:>26} {:>28} {:>8}\n",
            "method", "fps", "frame ms median [p5, p95]", "x typical [95% CI]", "x floor"
        );
        for name in self.ordered_methods() {
            let m = &self.methods[name];
            let typical = m
                .ratio_to_typical
                .as_ref()
                .map(|r| format!("{:.3} [{:.3}, {:.3}]", r.median, r.ci95_low, r.ci95_high))
                .unwrap_or_else(|| "-".into());
            let floor = m.ratio_to_floor.as_ref().map(|r| format!("{:.3}", r.median)).unwrap_or_else(|| "-".into());
            s += &format!(
                "{:<8} {:>7.1} {:>26} {:>28} {:>8}\n",
                name,
                m.fps,
                format!("{:.2} [{:.2}, {:.2}]", m.frame_ms.median, m.frame_ms.p5, m.frame_ms.p95),
                typical,
                floor
            );
        }
        s += "\nper pass, median ms [p5, p95]:\n";
        s += &format!("{:<8}", "method");
        for p in BENCH_PASSES {
            s += &format!(" {p:>20}");
        }
        s += "\n";
        for name in self.ordered_methods() {
            s += &format!("{name:<8}");
            for p in BENCH_PASSES {
                let v = &self.methods[name].passes[p.name()];
                s += &format!(" {:>20}", format!("{:.2} [{:.2}, {:.2}]", v.median_ms, v.p5_ms, v.p95_ms));
            }
            s += "\n";
        }
        s += "\nthe paper's Table 1 (1024x768, 32 768 water + 22 407 geometry polygons), for reference:\n";
        for p in &self.paper_table_1 {
            s += &format!(
                "  {:<15} DBS {:>5.0} fps, typical {:>5.0} fps: DBS frame x{:.3} typical's\n",
                p.device,
                p.dbs_fps,
                p.typical_fps,
                p.typical_fps / p.dbs_fps
            );
        }
        s
    }

    /// Floor first, then typical, DBS, DBP, as measured.
    pub fn ordered_methods(&self) -> Vec<&str> {
        const ORDER: [&str; 4] = ["floor", "typical", "dbs", "dbp"];
        let mut names: Vec<&str> = ORDER.into_iter().filter(|n| self.methods.contains_key(*n)).collect();
        let others: Vec<&str> = self.methods.keys().map(|k| k.as_str()).filter(|k| !ORDER.contains(k)).collect();
        names.extend(others);
        names
    }
}

/// frames.csv: one line per measured frame.
pub fn frames_csv(records: &[FrameRecord]) -> String {
    let mut s = String::from("round,method,wall_ms,frame_ms");
    for p in BENCH_PASSES {
        s += &format!(",{p}_ms");
    }
    s += "\n";
    for r in records {
        s += &format!("{},{},{:.4},{:.4}", r.round, r.shading, r.stats.wall_ms, r.stats.gpu_ms);
        for p in BENCH_PASSES {
            s += &format!(",{:.4}", r.stats.pass_ms[p]);
        }
        s += "\n";
    }
    s
}

/// The cost along the path: each method's frame time over typical's (or,
/// without typical, over the floor's) in the same round, against the
/// round's path time.
fn path_svg(report: &BenchReport, records: &[FrameRecord], path: &PathSpan) -> String {
    let base_name = if report.methods.contains_key("typical") { "typical" } else { "floor" };
    let base: BTreeMap<usize, f64> =
        records.iter().filter(|r| r.shading.name() == base_name).map(|r| (r.round, r.stats.gpu_ms)).collect();
    let time = |round: usize| path.start + (path.end - path.start) * round as f64 / (report.frames.max(2) - 1) as f64;
    let series: Vec<(String, Vec<(f64, f64)>)> = report
        .ordered_methods()
        .into_iter()
        .filter(|name| *name != base_name)
        .map(|name| {
            let points = records
                .iter()
                .filter(|r| r.shading.name() == name)
                .filter_map(|r| base.get(&r.round).map(|b| (time(r.round), r.stats.gpu_ms / b)))
                .collect();
            (name.to_string(), points)
        })
        .collect();
    crate::plot::line_chart_svg(
        &format!(
            "GPU frame time over {base_name}'s in the same round along the path: {} {}x{}, {}",
            report.scene,
            report.size[0],
            report.size[1],
            report.device.split(" (").next().unwrap_or(&report.device)
        ),
        "path time (s)",
        &format!("x {base_name}"),
        &series,
    )
}

/// Stages bench.json, frames.csv, the frame-time plot (SVG and PNG) and the
/// paper's Figure 7 made anew (DBS and typical of the same frame side by
/// side) in `dir`; the caller commits them once the run has succeeded.
pub fn write_outputs(gpu: &Gpu, run: &mut BenchRun, dir: &Path, staged: &mut output::Staged) -> Result<()> {
    let json = crate::json::versioned_json("bench.json", BENCH_SCHEMA_VERSION, &run.report)?;
    staged.write(&dir.join("bench.json"), json.as_bytes())?;
    staged.write(&dir.join("frames.csv"), frames_csv(&run.records).as_bytes())?;
    let report = &run.report;
    let rows: Vec<(String, Vec<f64>)> = report
        .ordered_methods()
        .into_iter()
        .map(|name| {
            let times = run.records.iter().filter(|r| r.shading.name() == name).map(|r| r.stats.gpu_ms).collect();
            (name.to_string(), times)
        })
        .collect();
    let title = format!(
        "GPU frame time per method: {} {}x{}, {} ({} frames each)",
        report.scene, report.size[0], report.size[1], report.device, report.frames
    );
    let svg = crate::plot::frame_time_svg(&title, &rows);
    staged.write(&dir.join("frames.svg"), svg.as_bytes())?;
    staged.png(&dir.join("frames.png"), &crate::plot::svg_to_png(&svg)?)?;
    if let Some(path) = &run.report.path {
        let svg = path_svg(&run.report, &run.records, path);
        staged.write(&dir.join("path.svg"), svg.as_bytes())?;
        staged.png(&dir.join("path.png"), &crate::plot::svg_to_png(&svg)?)?;
    }

    let methods: Vec<&str> = run.report.methods.keys().map(|k| k.as_str()).collect();
    if methods.contains(&"dbs") && methods.contains(&"typical") {
        let time = 1.0;
        let mut images = Vec::new();
        for method in [Method::DBS, Method::TYPICAL] {
            let frame = Frame::at(run.renderer.scene(), method, time);
            run.renderer.render(gpu, &frame)?;
            let colour = run.renderer.read_colour(gpu)?;
            colour.check_finite()?;
            images.push(output::picture_image(&colour, &run.renderer.scene().picture));
        }
        staged.png(&dir.join("figure7.png"), &output::side_by_side(&images[0], &images[1]))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use waterline::renderer::PassTimes;

    fn record(round: usize, method: Method, water_ms: f64) -> FrameRecord {
        let mut pass_ms = PassTimes::default();
        pass_ms[Pass::Water] = water_ms;
        let stats = FrameStats {
            id: round as u64,
            shading: Shading::Lookup(method),
            wall_ms: water_ms,
            pass_ms,
            gpu_ms: water_ms,
            reflection_triangles: 0,
            refraction_triangles: 0,
            main_triangles: 0,
            water_triangles: 0,
        };
        FrameRecord { round, shading: Shading::Lookup(method), stats }
    }

    /// Ratios are taken within a round, whatever the order of the records:
    /// the machine slows down threefold between the rounds here, which a
    /// ratio of medians (30 / 25 = 1.2) would mistake for the method's cost.
    #[test]
    fn pass_ratios_pair_frames_of_the_same_round() {
        let records = [
            record(0, Method::DBS, 10.0),
            record(0, Method::MARCH, 20.0),
            record(1, Method::MARCH, 40.0),
            record(1, Method::DBS, 40.0),
        ];
        let water = Pass::Water;
        let r = paired_pass_ratio(&records, Shading::Lookup(Method::MARCH), Shading::Lookup(Method::DBS), water);
        assert_eq!((r.median, r.ci95_low, r.ci95_high), (1.5, 1.0, 2.0));
        let same = paired_pass_ratio(&records, Shading::Lookup(Method::DBS), Shading::Lookup(Method::DBS), water);
        assert_eq!((same.median, same.ci95_low, same.ci95_high), (1.0, 1.0, 1.0));
    }
}
