//! The `waterline` command line.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use waterline::frame::Frame;
use waterline::gpu::{Gpu, GpuOptions};
use waterline::output;
use waterline::renderer::{Renderer, RendererOptions};
use waterline::scene::Scene;
use waterline::views::MapScales;
use waterline::{Error, Method, Result};

#[derive(Parser)]
#[command(
    name = "waterline",
    version,
    about = "Water that reflects the objects standing in it (DBS/DBP local reflections on Vulkan)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Args)]
struct GpuArgs {
    /// Enable the Khronos validation layer with synchronization validation
    /// (also on when WATERLINE_VALIDATE=1); validation errors fail the command.
    #[arg(long)]
    validate: bool,
    /// Use the Vulkan device whose name contains NAME (see `waterline info`).
    #[arg(long, value_name = "NAME")]
    device: Option<String>,
}

/// The maps' sizes, as fractions of the output's pixel count.
#[derive(Args, Clone, Copy)]
struct MapArgs {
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
    fn scales(&self) -> Result<MapScales> {
        let scales = MapScales { reflection: self.reflection_scale, refraction: self.refraction_scale };
        scales.check("--reflection-scale", "--refraction-scale")?;
        Ok(scales)
    }
}

/// The methods `--method` takes, from the method table.
fn method_help() -> String {
    format!("Reflection lookup, one of: {}", waterline::method::Method::names())
}

/// The same, one line a method with what it does (`--help`).
fn method_long_help() -> String {
    let lines: Vec<String> =
        waterline::method::Method::every().map(|m| format!("  {:<10} {}", m.name(), m.row().summary)).collect();
    format!("Reflection lookup, one of:\n{}", lines.join("\n"))
}

#[derive(Subcommand)]
enum Command {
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
        #[arg(long, value_name = "N", default_value_t = waterline::lab::reference::DEFAULT_RAYS)]
        reference_rays: u32,
        /// Also measure the stability over time: after each viewpoint's frame,
        /// K more 1/30 s apart, each method's frame-to-frame change of the
        /// water against the reference's, and its band's sky-object flips.
        #[arg(long, value_name = "K", default_value_t = 0)]
        flicker: usize,
        /// Measure every method at each of these reflection-map scales
        /// (comma-separated, e.g. 0.25,0.5,1; each into scale-<s>/), time
        /// them side by side, and plot the Pareto front over method x scale
        /// (scales.json, pareto-scales.svg/png). Replaces --reflection-scale.
        #[arg(long, value_name = "S1,S2,...", value_delimiter = ',', allow_negative_numbers = true)]
        scales: Vec<f64>,
        #[command(flatten)]
        maps: MapArgs,
        #[command(flatten)]
        gpu: GpuArgs,
    },
    /// Open a window and fly over the water, switching methods while it
    /// moves (mouse look with a button held; WASD, Q/E down and up, Shift
    /// faster; P plays the camera path; Space pauses the waves and objects;
    /// Tab or 1-9, 0 switch the method; C compares two side by side; F12
    /// saves a screenshot; Escape closes).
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

/// `message` on one line, with nothing a terminal acts on: control
/// characters (a newline or an escape sequence in a file or object name)
/// are written as escapes.
fn one_line(message: &str) -> String {
    message.chars().map(|c| if c.is_control() { c.escape_default().to_string() } else { c.to_string() }).collect()
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Render { scene, method, compare, out, size, time, frames, fps, layers, maps, gpu } => {
            let scales = maps.scales()?;
            if !compare.is_empty() && compare.len() != 2 {
                return Err(Error::InvalidParameter(format!(
                    "--compare takes two methods (left,right); {} given",
                    compare.len()
                )));
            }
            let methods = if compare.is_empty() { vec![method] } else { compare };
            match frames {
                Some(frames) => {
                    animate(&scene, methods, &out, size, time, frames, fps, layers.as_deref(), scales, &gpu)
                }
                None => render(&scene, methods, &out, size, time, layers.as_deref(), scales, &gpu),
            }
        }
        Command::Bench { scene, methods, frames, warmup, water_repeats, path, size, out, maps, gpu } => {
            let options = waterline::lab::bench::BenchOptions {
                methods,
                frames,
                warmup,
                global_distance: None,
                water_repeats,
                path,
                scales: maps.scales()?,
            };
            bench(&scene, &options, size, &out, &gpu)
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
            scales,
            maps,
            gpu,
        } => {
            let mut options = waterline::lab::tradeoff::TradeoffOptions::new(methods, frames, warmup, time);
            options.viewpoints = viewpoints;
            options.reference_rays = waterline::lab::reference::check_rays(reference_rays)?;
            if flicker > 100 {
                return Err(Error::InvalidParameter(format!("--flicker {flicker}: give 0..100 frames")));
            }
            options.flicker_frames = flicker;
            options.scales = maps.scales()?;
            tradeoff(&scene, &out, &options, &scales, size, &gpu)
        }
        Command::View { scene, method, compare, size, mailbox, frames, screenshot_at, script, gpu } => {
            view(&scene, method, compare, size, mailbox, frames, screenshot_at, script.as_deref(), &gpu)
        }
        Command::Info { gpu } => info(&gpu),
    }
}

fn open_gpu(args: &GpuArgs) -> Result<Gpu> {
    let gpu = Gpu::new(&GpuOptions::from_env(args.validate, args.device.clone()))?;
    gpu.arm_faults_from_env();
    Ok(gpu)
}

fn check_time(time: f32) -> Result<()> {
    if !time.is_finite() {
        return Err(Error::InvalidParameter(format!("--time {time} is not a finite number")));
    }
    Ok(())
}

/// The scene and the time of its first picture: `--time`, or where its
/// paths start.
fn load_scene(scene_path: &Path, size: Option<[u32; 2]>, time: Option<f64>) -> Result<(Scene, f64)> {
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

#[allow(clippy::too_many_arguments)]
fn animate(
    scene_path: &Path,
    methods: Vec<Method>,
    out: &Path,
    size: Option<[u32; 2]>,
    time: Option<f64>,
    frames: usize,
    fps: f64,
    layers: Option<&Path>,
    scales: MapScales,
    gpu_args: &GpuArgs,
) -> Result<()> {
    use waterline::animation::{self, AnimationOptions};
    if layers.is_some() {
        return Err(Error::InvalidParameter("--layers writes one frame's targets: leave it out with --frames".into()));
    }
    if out.extension().and_then(|e| e.to_str()).map(|e| e.eq_ignore_ascii_case("png")) == Some(true) {
        return Err(Error::InvalidParameter(format!(
            "--out {}: with --frames the output is a folder, for frame-0000.png... and animation.png",
            out.display()
        )));
    }
    if out.exists() && !out.is_dir() {
        return Err(Error::InvalidParameter(format!("--out {}: exists and is not a folder", out.display())));
    }
    // What needs no device is checked before one is opened.
    animation::check(&AnimationOptions { methods: methods.clone(), frames, fps, start: time.unwrap_or(0.0), scales })?;
    let (scene, start) = load_scene(scene_path, size, time)?;
    let options = AnimationOptions { methods, frames, fps, start, scales };
    animation::check(&options)?;
    let gpu = open_gpu(gpu_args)?;
    let mut staged = output::Staged::protecting(&scene.inputs());
    let began = std::time::Instant::now();
    let every = frames.div_ceil(10).max(1);
    animation::render(&gpu, &scene, &options, out, &mut staged, &mut |done, total| {
        if done % every == 0 || done == total {
            eprintln!("waterline: frame {done}/{total} ({:.1} s)", began.elapsed().as_secs_f64());
        }
    })?;
    gpu.check_validation()?;
    staged.commit()?;
    let names: Vec<String> = options.methods.iter().map(|m| m.to_string()).collect();
    eprintln!(
        "waterline: {}/{{frame-0000..{:04}.png, {}}} ({}x{}, {}, t = {:.3} .. {:.3} s at {} fps) on {}",
        out.display(),
        frames - 1,
        animation::ANIMATION_NAME,
        scene.size[0],
        scene.size[1],
        names.join(" | "),
        start,
        animation::frame_time(&options, frames - 1),
        fps,
        gpu.info.name
    );
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn render(
    scene_path: &Path,
    methods: Vec<Method>,
    out: &Path,
    size: Option<[u32; 2]>,
    time: Option<f64>,
    layers: Option<&Path>,
    scales: MapScales,
    gpu_args: &GpuArgs,
) -> Result<()> {
    if methods.len() > 2 {
        return Err(Error::InvalidParameter(format!("--compare takes two methods; {} given", methods.len())));
    }
    if out.extension().and_then(|e| e.to_str()).map(|e| e.eq_ignore_ascii_case("png")) != Some(true) {
        return Err(Error::InvalidParameter(format!("--out {}: the output must be a .png file", out.display())));
    }
    // An output never replaces an input.
    if let (Ok(a), Ok(b)) = (std::fs::canonicalize(out), std::fs::canonicalize(scene_path)) {
        if a == b {
            return Err(Error::InvalidParameter(format!("--out {}: that is the scene file", out.display())));
        }
    }
    let (scene, time) = load_scene(scene_path, size, time)?;
    let gpu = open_gpu(gpu_args)?;
    // Only what this command uses is built: the water pipelines of its methods.
    let options = RendererOptions {
        methods: methods.clone(),
        reflection_scale: scales.reflection,
        refraction_scale: scales.refraction,
        ..Default::default()
    };
    let mut renderer = Renderer::new(&gpu, &scene, options)?;
    let mut pictures = Vec::new();
    let mut stats = None;
    for &method in &methods {
        stats = Some(renderer.render(&gpu, &Frame::at(&scene, method, time as f32))?);
        let colour = renderer.read_colour(&gpu)?;
        colour.check_finite()?;
        pictures.push(output::colour_image(&colour));
    }
    let stats = stats.expect("a method");
    let picture = match pictures.as_slice() {
        [left, right] => output::side_by_side(left, right),
        _ => pictures.pop().expect("a method"),
    };
    let method = methods.iter().map(|m| m.to_string()).collect::<Vec<_>>().join(" | ");
    let mut layer_images = Vec::new();
    if layers.is_some() {
        let sky = renderer.layout().sky_distance;
        let reflection = renderer.read_reflection_map(&gpu)?;
        let refraction = renderer.read_refraction_map(&gpu)?;
        let normals = renderer.read_normal_map(&gpu)?;
        let fresnel = renderer.read_fresnel_table(&gpu)?;
        for image in [&reflection, &refraction, &normals, &fresnel] {
            image.check_finite()?;
        }
        layer_images = vec![
            ("reflection-colour.png", output::colour_image(&reflection)),
            ("reflection-distance.png", output::distance_image(&reflection, sky)),
            ("refraction-colour.png", output::colour_image(&refraction)),
            ("refraction-path.png", output::distance_image(&refraction, sky)),
            ("normal-map.png", output::normal_image(&normals)),
            ("fresnel-table.png", output::fresnel_plot(&fresnel)),
        ];
    }
    // Every output is staged, and put in place only once all are written
    // and validation has passed.
    let mut staged = output::Staged::protecting(&scene.inputs());
    if let Some(dir) = layers {
        for (name, image) in &layer_images {
            staged.png(&dir.join(name), image)?;
        }
    }
    staged.png(out, &picture)?;
    gpu.check_validation()?;
    staged.commit()?;
    let (reflection_size, refraction_size) = (renderer.layout().reflection_size, renderer.layout().refraction_size);
    eprintln!(
        "waterline: {} ({}x{}, {method}) on {}: {:.1} ms; triangles drawn: reflection {}, refraction {}, main {}, \
         water {}; maps: reflection {}x{}, refraction {}x{}",
        out.display(),
        scene.size[0],
        scene.size[1],
        gpu.info.name,
        stats.wall_ms,
        stats.reflection_triangles,
        stats.refraction_triangles,
        stats.main_triangles,
        stats.water_triangles,
        reflection_size.width,
        reflection_size.height,
        refraction_size.width,
        refraction_size.height
    );
    Ok(())
}

fn bench(
    scene_path: &Path,
    options: &waterline::lab::bench::BenchOptions,
    size: Option<[u32; 2]>,
    out: &Path,
    gpu_args: &GpuArgs,
) -> Result<()> {
    let mut scene = Scene::load(scene_path)?;
    if let Some(size) = size {
        scene.set_size(size)?;
    }
    let gpu = open_gpu(gpu_args)?;
    let mut run = waterline::lab::bench::run(&gpu, &scene, options)?;
    for record in &run.records {
        if !record.stats.gpu_ms.is_finite() || !record.stats.wall_ms.is_finite() {
            return Err(Error::NonFinite { what: "a frame time".into(), count: 1 });
        }
    }
    let mut staged = output::Staged::protecting(&scene.inputs());
    waterline::lab::bench::write_outputs(&gpu, &mut run, out, &mut staged)?;
    gpu.check_validation()?;
    staged.commit()?;
    print!("{}", run.report.table());
    println!("\nwrote {}/{{bench.json, frames.csv, frames.svg, frames.png, figure7.png}}", out.display());
    Ok(())
}

fn tradeoff(
    scene_path: &Path,
    out: &Path,
    options: &waterline::lab::tradeoff::TradeoffOptions,
    scales: &[f64],
    size: Option<[u32; 2]>,
    gpu_args: &GpuArgs,
) -> Result<()> {
    use waterline::lab::tradeoff::scales as joint;
    for &s in scales {
        waterline::views::MapScales { reflection: s, refraction: options.scales.refraction }
            .check("--scales", "--refraction-scale")?;
    }
    check_time(options.time)?;
    if options.viewpoints == 0 || options.viewpoints > 1000 {
        return Err(Error::InvalidParameter(format!("--viewpoints {}: give 1..1000", options.viewpoints)));
    }
    let mut scene = Scene::load(scene_path)?;
    if let Some(size) = size {
        scene.set_size(size)?;
    }
    let gpu = open_gpu(gpu_args)?;
    let mut staged = output::Staged::protecting(&scene.inputs());
    if !scales.is_empty() {
        let (reports, report) = joint::run(&gpu, &scene, options, scales, out, &mut staged)?;
        joint::write_report(&report, out, &mut staged)?;
        gpu.check_validation()?;
        staged.commit()?;
        for r in &reports {
            println!("{}", r.table());
        }
        print!("{}", report.table());
        println!("\nwrote {}/{{scales.json, pareto-scales.svg, pareto-scales.png, scale-<s>/}}", out.display());
        return Ok(());
    }
    let report = waterline::lab::tradeoff::run(&gpu, &scene, options, out, &mut staged)?;
    waterline::lab::tradeoff::write_report(&report, out, &mut staged)?;
    gpu.check_validation()?;
    staged.commit()?;
    print!("{}", report.table());
    println!("\nthe water variants against the ps_2_0 budget (32 texture, 64 arithmetic instructions, 4 dependent levels, no flow control):");
    print!("{}", waterline::shader_analysis::sm2::report()?);
    let images = if options.viewpoints > 1 {
        "viewpoint-NN/{heat-<method>.png, truth-reflection.png, reference.png}"
    } else {
        "heat-<method>.png, truth-reflection.png, reference.png"
    };
    println!("\nwrote {}/{{tradeoff.json, pareto.svg, pareto.png, {images}}}", out.display());
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn view(
    scene_path: &Path,
    method: Method,
    compare: Vec<Method>,
    size: Option<[u32; 2]>,
    mailbox: bool,
    frames: Option<usize>,
    screenshot_at: Vec<String>,
    script: Option<&Path>,
    gpu_args: &GpuArgs,
) -> Result<()> {
    use waterline::view::{self, ViewOptions};
    let compare_pair = match compare.as_slice() {
        [] => [Method::TYPICAL, if method == Method::TYPICAL { Method::DBS } else { method }],
        [a, b] => [*a, *b],
        _ => {
            return Err(Error::InvalidParameter(format!(
                "--compare takes two methods (left,right); {} given",
                compare.len()
            )))
        }
    };
    if frames == Some(0) {
        return Err(Error::InvalidParameter("--frames 0: give at least 1 frame".into()));
    }
    let screenshot_at = match screenshot_at.as_slice() {
        [] => None,
        [k, file] => {
            let k: usize = k
                .parse()
                .map_err(|_| Error::InvalidParameter(format!("--screenshot-at {k} {file}: K is a frame number")))?;
            if !file.to_ascii_lowercase().ends_with(".png") {
                return Err(Error::InvalidParameter(format!("--screenshot-at {k} {file}: the file must be a .png")));
            }
            if frames.is_some_and(|n| k >= n) {
                return Err(Error::InvalidParameter(format!(
                    "--screenshot-at {k}: the run has {} frames (0..{})",
                    frames.unwrap_or(0),
                    frames.unwrap_or(1) - 1
                )));
            }
            Some((k, PathBuf::from(file)))
        }
        _ => unreachable!("clap takes two values"),
    };
    let script = match script {
        Some(path) => {
            let bytes = waterline::scene::read_bounded(path, "script", 1 << 20)?;
            let text = String::from_utf8(bytes).map_err(|_| Error::input(path, "the script is not UTF-8 text"))?;
            view::parse_script(path, &text)?
        }
        None => Vec::new(),
    };
    let (mut scene, _) = load_scene(scene_path, size, None)?;
    if let Some(size) = size {
        scene.set_size(size)?;
    }
    let options = ViewOptions {
        method,
        compare: compare_pair,
        comparing: !compare.is_empty(),
        present_mode: if mailbox {
            waterline::gpu::swapchain::PresentMode::Mailbox
        } else {
            waterline::gpu::swapchain::PresentMode::Fifo
        },
        gpu: GpuOptions::from_env(gpu_args.validate, gpu_args.device.clone()),
        frames,
        screenshot_at,
        script,
    };
    let report = view::run(scene, options, &mut |line| eprintln!("waterline: {}", one_line(line)))?;
    let c = report.camera.position;
    eprintln!(
        "waterline: viewed {} frames on {}: median {:.2} ms GPU a frame, {:.2} ms from frame to frame ({:.1} fps); ended with {} at ({:.3}, {:.3}, {:.3})",
        report.frames,
        report.device,
        report.gpu_ms,
        report.frame_ms,
        1000.0 / report.frame_ms,
        report.method,
        c.x,
        c.y,
        c.z
    );
    Ok(())
}

fn info(args: &GpuArgs) -> Result<()> {
    let gpu = open_gpu(args)?;
    let i = &gpu.info;
    println!("device:               {} ({})", i.name, i.kind);
    println!("driver:               {}", i.driver);
    println!("Vulkan API:           {}", i.api_version);
    println!("max image size:       {}", i.max_image_dimension_2d);
    println!("max push constants:   {} bytes", i.max_push_constants_size);
    println!("max colour targets:   {}", i.max_color_attachments);
    println!("timestamp period:     {} ns ({} valid bits)", i.timestamp_period_ns, i.timestamp_valid_bits);
    println!("validation:           {}", if i.validation { "on (with synchronization validation)" } else { "off" });
    if let Ok(threads) = std::env::var("LP_NUM_THREADS") {
        println!("LP_NUM_THREADS:       {threads}");
    }
    gpu.check_validation()
}
