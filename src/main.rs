//! The `waterline` command line: the arguments and the commands in
//! `commands/`, one file a command; this file dispatches and reports errors.

mod commands;

use std::process::ExitCode;

use clap::Parser;

use commands::{bench, one_line, render, tradeoff, view, Cli, Command};
use waterline::{Error, Result};

fn main() -> ExitCode {
    init_logging();
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("waterline: error: {}", one_line(&e.to_string()));
            ExitCode::from(e.exit_code())
        }
    }
}

/// Diagnostics go through `log`: what the validation layer says, and
/// gpu-allocator's report of memory not freed. `RUST_LOG` sets what is
/// printed on stderr (`RUST_LOG=debug`, `RUST_LOG=waterline=trace`); by
/// default warnings and errors, so a normal run prints only what it
/// reports. Errors the user must act on and progress are printed apart
/// (`main`, `animate`), whatever `RUST_LOG` says.
fn init_logging() {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Render {
            scene,
            method,
            compare,
            out,
            size,
            time,
            frames,
            fps,
            layers,
            refraction,
            waves,
            maps,
            gpu,
        } => {
            let scales = maps.scales()?;
            if !compare.is_empty() && compare.len() != 2 {
                return Err(Error::InvalidParameter(format!(
                    "--compare takes two methods (left,right); {} given",
                    compare.len()
                )));
            }
            let methods = if compare.is_empty() { vec![method] } else { compare };
            match frames {
                Some(frames) => render::animate(
                    &scene,
                    (methods, refraction, waves),
                    &out,
                    size,
                    time,
                    frames,
                    fps,
                    layers.as_deref(),
                    scales,
                    &gpu,
                ),
                None => render::render(
                    &scene,
                    (methods, refraction, waves),
                    &out,
                    size,
                    time,
                    layers.as_deref(),
                    scales,
                    &gpu,
                ),
            }
        }
        Command::Bench { scene, methods, frames, warmup, water_repeats, path, size, out, maps, gpu } => {
            let options = waterline_lab::bench::BenchOptions {
                methods,
                frames,
                warmup,
                global_distance: None,
                water_repeats,
                path,
                scales: maps.scales()?,
            };
            bench::bench(&scene, &options, size, &out, &gpu)
        }
        Command::Tradeoff {
            scene,
            out,
            methods,
            frames,
            warmup,
            size,
            time,
            viewpoints,
            reference_rays,
            flicker,
            refractions,
            wave_filters,
            scales,
            amplitudes,
            slopes,
            pareto_error,
            fit_k,
            maps,
            gpu,
        } => {
            use waterline_lab::tradeoff::TradeoffOptions;
            if !TradeoffOptions::PARETO_ERRORS.contains(&pareto_error.as_str()) {
                return Err(Error::InvalidParameter(format!(
                    "--pareto-error {}: not an error axis (give one of {})",
                    one_line(&pareto_error),
                    TradeoffOptions::PARETO_ERRORS.join(", ")
                )));
            }
            let mut options = TradeoffOptions::new(methods, frames, warmup, time);
            options.pareto_error = pareto_error;
            options.viewpoints = viewpoints;
            if !fit_k.is_empty() {
                let [lo, hi] = fit_k[..] else {
                    return Err(Error::InvalidParameter(format!(
                        "--fit-k {}: give the range of k as two numbers, LO,HI",
                        fit_k.iter().map(|k| k.to_string()).collect::<Vec<_>>().join(",")
                    )));
                };
                waterline_lab::tradeoff::fit::check((lo, hi), viewpoints)?;
                options.fit_k = Some((lo, hi));
            }
            options.reference_rays = waterline_lab::reference::check_rays(reference_rays)?;
            options.flicker_frames = flicker;
            if !refractions.is_empty() {
                options.refractions = refractions;
            }
            if !wave_filters.is_empty() {
                options.wave_filters = wave_filters;
            }
            options.scales = maps.scales()?;
            let sweeps = tradeoff::Sweeps { scales, amplitudes, slopes };
            tradeoff::tradeoff(&scene, &out, &options, &sweeps, size, &gpu)
        }
        Command::View { scene, method, compare, size, mailbox, frames, screenshot_at, script, gpu } => {
            view::view(&scene, method, compare, size, mailbox, frames, screenshot_at, script.as_deref(), &gpu)
        }
        Command::Info { gpu } => view::info(&gpu),
    }
}
