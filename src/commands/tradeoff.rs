//! `waterline tradeoff`: every method's cost against its error.

use std::path::Path;

use waterline::output;
use waterline::scene::Scene;
use waterline::{Error, Result};

use super::{check_time, open_gpu, GpuArgs};

/// What the trade-off sweeps, if anything: the reflection map's scale, or
/// the waves' size (at most one of them).
pub struct Sweeps {
    pub scales: Vec<f64>,
    pub amplitudes: Vec<f64>,
    pub slopes: Vec<f64>,
}

pub fn tradeoff(
    scene_path: &Path,
    out: &Path,
    options: &waterline_lab::tradeoff::TradeoffOptions,
    sweeps: &Sweeps,
    size: Option<[u32; 2]>,
    gpu_args: &GpuArgs,
) -> Result<()> {
    use waterline_lab::tradeoff::scales as joint;
    use waterline_lab::tradeoff::sweep::{self, SweepKind};
    let scales = &sweeps.scales;
    let given = [!scales.is_empty(), !sweeps.amplitudes.is_empty(), !sweeps.slopes.is_empty()];
    if given.iter().filter(|g| **g).count() > 1 {
        return Err(Error::InvalidParameter(
            "--scales, --amplitudes and --slopes each sweep a trade-off of their own: give one of them".into(),
        ));
    }
    for &s in scales {
        options.scales.with_reflection(s, "--scales")?;
    }
    for (kind, factors) in [(SweepKind::Amplitudes, &sweeps.amplitudes), (SweepKind::Slopes, &sweeps.slopes)] {
        if !factors.is_empty() {
            sweep::check_factors(kind, factors)?;
        }
    }
    check_time(options.time)?;
    if options.flicker_frames > 100 {
        return Err(Error::InvalidParameter(format!("--flicker {}: give 0..100 frames", options.flicker_frames)));
    }
    if options.viewpoints == 0 || options.viewpoints > 1000 {
        return Err(Error::InvalidParameter(format!("--viewpoints {}: give 1..1000", options.viewpoints)));
    }
    let mut scene = Scene::load(scene_path)?;
    if let Some(size) = size {
        scene.set_size(size)?;
    }
    let gpu = open_gpu(gpu_args)?;
    let mut staged = output::Staged::protecting(&scene.inputs());
    for (kind, factors) in [(SweepKind::Amplitudes, &sweeps.amplitudes), (SweepKind::Slopes, &sweeps.slopes)] {
        if factors.is_empty() {
            continue;
        }
        let (reports, report) = sweep::run(&gpu, &scene, options, kind, factors, out, &mut staged)?;
        sweep::write_report(&report, out, &mut staged)?;
        let wrote = format!("sweep-{}.json, {}-<F>/", kind.name(), kind.name());
        return finish_sweep(&gpu, staged, &reports, &report.table(), out, &wrote);
    }
    if !scales.is_empty() {
        let (reports, report) = joint::run(&gpu, &scene, options, scales, out, &mut staged)?;
        joint::write_report(&report, out, &mut staged)?;
        let wrote = "scales.json, pareto-scales.svg, pareto-scales.png, scale-<s>/";
        return finish_sweep(&gpu, staged, &reports, &report.table(), out, wrote);
    }
    let report = waterline_lab::tradeoff::run(&gpu, &scene, options, out, &mut staged)?;
    waterline_lab::tradeoff::write_report(&report, out, &mut staged)?;
    gpu.check_validation()?;
    staged.commit()?;
    print!("{}", report.table());
    println!("\nthe water variants against the ps_2_0 budget (32 texture, 64 arithmetic instructions, 4 dependent levels, no flow control):");
    print!("{}", waterline_shader_analysis::sm2::report().map_err(|e| Error::Unsupported(e.to_string()))?);
    let images = if options.viewpoints > 1 {
        "viewpoint-NN/{heat-<method>.png, truth-reflection.png, reference.png}"
    } else {
        "heat-<method>.png, truth-reflection.png, reference.png"
    };
    println!("\nwrote {}/{{tradeoff.json, pareto.svg, pareto.png, {images}}}", out.display());
    Ok(())
}

/// A sweep's end: the validation checked, the staged files committed, each
/// step's table, the sweep's, and what was written.
fn finish_sweep(
    gpu: &waterline::gpu::Gpu,
    staged: output::Staged,
    reports: &[waterline_lab::tradeoff::TradeoffReport],
    table: &str,
    out: &Path,
    wrote: &str,
) -> Result<()> {
    gpu.check_validation()?;
    staged.commit()?;
    for r in reports {
        println!("{}", r.table());
    }
    print!("{table}");
    println!("\nwrote {}/{{{wrote}}}", out.display());
    Ok(())
}
