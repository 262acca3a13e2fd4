//! `waterline bench`: frame timings of the methods against the floor.

use std::path::Path;

use waterline::output;
use waterline::scene::Scene;
use waterline::{Error, Result};

use super::{open_gpu, GpuArgs};

pub fn bench(
    scene_path: &Path,
    options: &waterline_lab::bench::BenchOptions,
    size: Option<[u32; 2]>,
    out: &Path,
    gpu_args: &GpuArgs,
) -> Result<()> {
    let mut scene = Scene::load(scene_path)?;
    if let Some(size) = size {
        scene.set_size(size)?;
    }
    let gpu = open_gpu(gpu_args)?;
    let mut run = waterline_lab::bench::run(&gpu, &scene, options)?;
    for record in &run.records {
        if !record.stats.gpu_ms.is_finite() || !record.stats.wall_ms.is_finite() {
            return Err(Error::NonFinite { what: "a frame time".into(), count: 1 });
        }
    }
    let mut staged = output::Staged::protecting(&scene.inputs());
    waterline_lab::bench::write_outputs(&gpu, &mut run, out, &mut staged)?;
    gpu.check_validation()?;
    staged.commit()?;
    print!("{}", run.report.table());
    println!("\nwrote {}/{{bench.json, frames.csv, frames.svg, frames.png, figure7.png}}", out.display());
    Ok(())
}
