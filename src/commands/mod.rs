//! The command line's arguments, and what the commands share.

pub mod bench;
pub mod render;
pub mod tradeoff;
pub mod view;

use std::path::{Path, PathBuf};

use clap::{Args, Parser, Subcommand};

use waterline::gpu::{Gpu, GpuOptions};
use waterline::method::WaveFilter;
use waterline::scene::Scene;
use waterline::views::MapScales;
use waterline::{Error, Method, Refraction, Result};

#[derive(Parser)]
#[command(
    name = "waterline",
    version,
    about = "Water that reflects the objects standing in it (DBS/DBP local reflections on Vulkan)"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Args)]
pub struct GpuArgs {
    /// Enable the Khronos validation layer with synchronization validation
    /// (also on when WATERLINE_VALIDATE=1); validation errors fail the command.
    #[arg(long)]
    pub validate: bool,
    /// Use the Vulkan device whose name contains NAME (see `waterline info`).
    #[arg(long, value_name = "NAME")]
    pub device: Option<String>,
}

/// The maps' sizes, as fractions of the output's pixel count.
#[derive(Args, Clone, Copy)]
pub struct MapArgs {
    /// The reflection map's pixel count as a fraction of the output's
    /// (1/64..4; its shape is the widened reflection view's): more
    /// resolves finer reflections, for more fill work in the reflection pass.
    #[arg(long, value_name = "F", default_value_t = 1.0, allow_negative_numbers = true)]
    reflection_scale: f64,
    /// The refraction map's pixel count as a fraction of the output's
    /// (1/64..4; the output's shape): less makes the refraction pass
    /// cheaper and what shows through the water blurrier.
    #[arg(long, value_name = "F", default_value_t = 1.0, allow_negative_numbers = true)]
    refraction_scale: f64,
}

impl MapArgs {
    /// The scales, refused outside 1/64..4 (or NaN) with the option named.
    pub fn scales(&self) -> Result<MapScales> {
        MapScales::named(self.reflection_scale, self.refraction_scale, ["--reflection-scale", "--refraction-scale"])
    }
}

/// The methods `--method` takes, from the method table.
fn method_help() -> String {
    format!("Reflection lookup, one of: {}", waterline::method::Method::names())
}

/// The refraction lookups `--refraction` takes.
fn refraction_help() -> String {
    format!("Refraction lookup, one of: {}", Refraction::names())
}

/// The same, one line a lookup with what it does (`--help`).
fn refraction_long_help() -> String {
    listed("Refraction lookup", Refraction::every().map(|r| (r.name(), r.row().summary)))
}

/// The wave filters `--waves` takes.
fn waves_help() -> String {
    format!("Wave filter, one of: {}", WaveFilter::names())
}

/// The same, one line a filter with what it does (`--help`).
fn waves_long_help() -> String {
    listed("Wave filter over each pixel's footprint", WaveFilter::every().map(|w| (w.name(), w.row().summary)))
}

/// The same, one line a method with what it does (`--help`).
fn method_long_help() -> String {
    listed("Reflection lookup", waterline::method::Method::every().map(|m| (m.name(), m.row().summary)))
}

/// "`what`, one of:" and a line for each (name, summary), the names in a column.
fn listed<'a>(what: &str, rows: impl Iterator<Item = (&'a str, &'a str)> + Clone) -> String {
    let width = rows.clone().map(|(name, _)| name.len()).max().unwrap_or(0);
    let lines: Vec<String> = rows.map(|(name, summary)| format!("  {name:<width$} {summary}")).collect();
    format!("{what}, one of:\n{}", lines.join("\n"))
}

#[derive(Subcommand)]
pub enum Command {
    /// Render one frame headlessly and write it as a PNG, or with --frames
    /// an animation along the scene's paths into a folder.
    Render {
        /// Scene file (TOML), e.g. assets/scenes/harbor.toml.
        #[arg(long, value_name = "FILE")]
        scene: PathBuf,
        #[arg(long, default_value = "dbs", help = method_help(), long_help = method_long_help())]
        method: Method,
        /// Two methods side by side in each picture, left and right (e.g. typical,dbs).
        #[arg(long, value_delimiter = ',', value_name = "M1,M2")]
        compare: Vec<Method>,
        /// Output PNG; with --frames, the folder for frame-0000.png... and animation.png.
        #[arg(long, value_name = "FILE.png|DIR")]
        out: PathBuf,
        /// Output size, overriding the scene's (e.g. 1024x768).
        #[arg(long, value_name = "WxH", value_parser = parse_size)]
        size: Option<[u32; 2]>,
        /// Time in seconds of the picture (of the first frame with --frames):
        /// the waves' phase, and where the camera and objects are on their
        /// paths. Default: where the scene's paths start, or 0.
        #[arg(long, allow_negative_numbers = true)]
        time: Option<f64>,
        /// Render N frames along the scene's paths, --fps apart.
        #[arg(long, value_name = "N")]
        frames: Option<usize>,
        /// Frames per second of scene time, and of the animation's playback.
        #[arg(long, default_value_t = 30.0, value_name = "F")]
        fps: f64,
        /// Also write the intermediate targets as PNGs into DIR.
        #[arg(long, value_name = "DIR")]
        layers: Option<PathBuf>,
        #[arg(long, default_value = "snell", help = refraction_help(), long_help = refraction_long_help())]
        refraction: Refraction,
        #[arg(long, default_value = "none", help = waves_help(), long_help = waves_long_help())]
        waves: WaveFilter,
        #[command(flatten)]
        maps: MapArgs,
        #[command(flatten)]
        gpu: GpuArgs,
    },
    /// Measure frame timings of the lookup methods against each other and
    /// against the floor (the same work with constant fragment shaders).
    Bench {
        /// Scene file (TOML), e.g. assets/scenes/harbor.toml.
        #[arg(long, value_name = "FILE")]
        scene: PathBuf,
        /// Methods to measure, comma-separated, from those of `render --method`
        /// (the floor is always measured).
        #[arg(long, value_delimiter = ',', default_value = "typical,dbs,dbp")]
        methods: Vec<Method>,
        /// Measured frames per method.
        #[arg(long, default_value_t = 100)]
        frames: usize,
        /// Warm-up frames per method, discarded (pipelines compile on first use).
        #[arg(long, default_value_t = 10)]
        warmup: usize,
        /// Draw the water pass this many times per frame, so that its time
        /// resolves microseconds on a fast GPU; the water figures are per draw.
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1000))]
        water_repeats: u32,
        /// Time the methods along the scene's camera and object paths: the
        /// measured rounds spread from the paths' start to their end, every
        /// method of a round at the same path time.
        #[arg(long)]
        path: bool,
        /// Output size, overriding the scene's (e.g. 1024x768).
        #[arg(long, value_name = "WxH", value_parser = parse_size)]
        size: Option<[u32; 2]>,
        /// Directory for bench.json, frames.csv, frames.svg/png and figure7.png.
        #[arg(long, value_name = "DIR", default_value = "out/bench")]
        out: PathBuf,
        #[command(flatten)]
        maps: MapArgs,
        #[command(flatten)]
        gpu: GpuArgs,
    },
    /// Measure every lookup method's cost against its error, per pixel,
    /// against a CPU ray tracer of the scene's triangles.
    Tradeoff {
        /// Scene file (TOML), e.g. assets/scenes/harbor.toml.
        #[arg(long, value_name = "FILE")]
        scene: PathBuf,
        /// Directory for tradeoff.json, pareto.svg/png and the heat maps.
        #[arg(long, value_name = "DIR", default_value = "out/tradeoff")]
        out: PathBuf,
        /// Methods to measure, comma-separated (default: every method; `typical`
        /// brings its sweep of constants). DBS and typical are always measured:
        /// the costs are reported as ratios to DBS and as time added to typical.
        #[arg(long, value_delimiter = ',')]
        methods: Vec<Method>,
        /// Frames per method for the water-pass timing.
        #[arg(long, default_value_t = 30)]
        frames: usize,
        /// Warm-up frames per method, discarded.
        #[arg(long, default_value_t = 3)]
        warmup: usize,
        /// Output size, overriding the scene's (e.g. 1024x768).
        #[arg(long, value_name = "WxH", value_parser = parse_size)]
        size: Option<[u32; 2]>,
        /// Time in seconds of the analysed frame.
        #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
        time: f32,
        /// Measure the error at K viewpoints along the scene's paths, from
        /// their start to their end (their images in viewpoint-NN/), and
        /// report per method the mean and the worst viewpoint; the cost is
        /// then timed along the path too.
        #[arg(long, value_name = "K", default_value_t = 1)]
        viewpoints: usize,
        /// Rays per pixel of the reference picture, the whole frame traced
        /// (a square number, 1 to 256).
        #[arg(long, value_name = "N", default_value_t = waterline_lab::reference::DEFAULT_RAYS)]
        reference_rays: u32,
        /// Also measure the stability over time: after each viewpoint's frame,
        /// K more 1/30 s apart, each method's frame-to-frame change of the
        /// water against the reference's, and its band's sky-object flips.
        #[arg(long, value_name = "K", default_value_t = 0)]
        flicker: usize,
        /// The refraction lookups to measure against the refracted rays
        /// traced, each with DBS's reflection (comma-separated; default
        /// every one).
        #[arg(long, value_delimiter = ',', value_name = "R1,R2,...")]
        refractions: Vec<Refraction>,
        /// The wave filters to measure against the reference over the
        /// full-resolution normals, each with DBS (comma-separated; default
        /// every one).
        #[arg(long = "waves", value_delimiter = ',', value_name = "W1,W2,...")]
        wave_filters: Vec<WaveFilter>,
        /// Measure every method at each of these reflection-map scales
        /// (comma-separated, e.g. 0.25,0.5,1; each into scale-<s>/), time
        /// them side by side, and plot the Pareto front over method x scale
        /// (scales.json, pareto-scales.svg/png). Replaces --reflection-scale.
        #[arg(long, value_name = "S1,S2,...", value_delimiter = ',', allow_negative_numbers = true)]
        scales: Vec<f64>,
        /// Displace the water (Gerstner waves, the scene's choppiness or 0)
        /// and measure every method with the waves F times as high and as
        /// long, the slopes kept (comma-separated, e.g. 1,2,4,8; each into
        /// amplitudes-<F>/), until the scene check or the reflection map
        /// refuses them (sweep-amplitudes.json names the limit).
        #[arg(long, value_name = "F1,F2,...", value_delimiter = ',', allow_negative_numbers = true)]
        amplitudes: Vec<f64>,
        /// The same with the waves F times as high at the same lengths, so
        /// the slopes grow F times (slopes-<F>/, sweep-slopes.json).
        #[arg(long, value_name = "F1,F2,...", value_delimiter = ',', allow_negative_numbers = true)]
        slopes: Vec<f64>,
        /// The Pareto plot's error axis: the picture's FLIP over a region of
        /// the water (band, shown, hidden or water; docs/tradeoff.md, "The
        /// regions"), or lookup, the mean lookup error in map pixels.
        #[arg(long, value_name = "AXIS", default_value = "band")]
        pareto_error: String,
        /// Also measure the typical lookups at constants from LO to HI and
        /// report each at the k closest to the reference over the shown
        /// region on the even viewpoints, judged on the odd ones (needs
        /// --viewpoints 2 or more; docs/tradeoff.md, "Fitted k").
        #[arg(long, value_name = "LO,HI", value_delimiter = ',', allow_negative_numbers = true)]
        fit_k: Vec<f64>,
        #[command(flatten)]
        maps: MapArgs,
        #[command(flatten)]
        gpu: GpuArgs,
    },
    /// Open a window and fly over the water, switching methods while it
    /// moves (mouse look with a button held; WASD, Q/E down and up, Shift
    /// faster; P plays the camera path; Space pauses the waves and objects;
    /// Tab or 1-9, 0 switch the method; F the wave filter; C compares two
    /// side by side; F12 saves a screenshot; Escape closes).
    View {
        /// Scene file (TOML), e.g. assets/scenes/harbor.toml.
        #[arg(long, value_name = "FILE")]
        scene: PathBuf,
        #[arg(long, default_value = "dbs", help = method_help(), long_help = method_long_help())]
        method: Method,
        /// The two methods C shows side by side, left and right; given, the
        /// window starts with them shown.
        #[arg(long, value_delimiter = ',', value_name = "M1,M2")]
        compare: Vec<Method>,
        /// The window's size, overriding the scene's (e.g. 1024x768).
        #[arg(long, value_name = "WxH", value_parser = parse_size)]
        size: Option<[u32; 2]>,
        /// Present with MAILBOX where the device offers it (FIFO otherwise, and by default).
        #[arg(long)]
        mailbox: bool,
        /// Follow the scene's camera path for N frames (1/60 s of scene time
        /// apart) and exit.
        #[arg(long, value_name = "N")]
        frames: Option<usize>,
        /// Save frame K (from 0) as shown in the window to FILE.png.
        #[arg(long, num_args = 2, value_names = ["K", "FILE.png"])]
        screenshot_at: Vec<String>,
        /// Feed events from FILE at given frames: lines `FRAME key NAME [down|up]`,
        /// `FRAME resize WxH`, `FRAME look DX DY` (for scripts and tests).
        #[arg(long, value_name = "FILE")]
        script: Option<PathBuf>,
        #[command(flatten)]
        gpu: GpuArgs,
    },
    /// Print the Vulkan device, driver and limits waterline would use.
    Info {
        #[command(flatten)]
        gpu: GpuArgs,
    },
}

fn parse_size(s: &str) -> std::result::Result<[u32; 2], String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("'{s}' is not WIDTHxHEIGHT"))?;
    let parse = |v: &str| v.trim().parse::<u32>().map_err(|_| format!("'{s}' is not WIDTHxHEIGHT"));
    Ok([parse(w)?, parse(h)?])
}

pub fn open_gpu(args: &GpuArgs) -> Result<Gpu> {
    let gpu = Gpu::new(&GpuOptions::from_env(args.validate, args.device.clone()))?;
    gpu.arm_faults_from_env();
    Ok(gpu)
}

pub fn check_time(time: f32) -> Result<()> {
    if !time.is_finite() {
        return Err(Error::InvalidParameter(format!("--time {time} is not a finite number")));
    }
    Ok(())
}

/// The scene and the time of its first picture: `--time`, or where its
/// paths start.
pub fn load_scene(scene_path: &Path, size: Option<[u32; 2]>, time: Option<f64>) -> Result<(Scene, f64)> {
    if let Some(time) = time {
        check_time(time as f32)?;
    }
    let mut scene = Scene::load(scene_path)?;
    if let Some(size) = size {
        scene.set_size(size)?;
    }
    let time = time.unwrap_or_else(|| scene.time_span().map_or(0.0, |span| span.0));
    Ok((scene, time))
}

/// `message` on one line, with nothing a terminal acts on: control
/// characters (a newline or an escape sequence in a file or object name)
/// are written as escapes.
pub fn one_line(message: &str) -> String {
    message.chars().map(|c| if c.is_control() { c.escape_default().to_string() } else { c.to_string() }).collect()
}
