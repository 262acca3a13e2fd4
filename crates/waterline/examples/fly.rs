//! The renderer from your own code: one renderer, sixty frames of a camera
//! that moves along the harbor, two frames in flight. Writes the last frame
//! to out/fly.png. Run with `cargo run --release -p waterline --example fly`.

use waterline::frame::Frame;
use waterline::gpu::{Gpu, GpuOptions};
use waterline::renderer::{Renderer, RendererOptions};
use waterline::scene::Scene;
use waterline::Method;

fn main() -> waterline::Result<()> {
    // RUST_LOG=debug shows what the validation layer and the allocator say.
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let gpu = Gpu::new(&GpuOptions::from_env(false, None))?;
    let scene = Scene::load("assets/scenes/harbor.toml".as_ref())?;
    let mut renderer = Renderer::new(&gpu, &scene, RendererOptions::default())?;
    for i in 0..60 {
        let mut frame = Frame::at(&scene, Method::DBS, i as f32 / 60.0);
        frame.camera.position.x += 0.05 * i as f64; // the camera moves
        let (_id, done) = renderer.submit(&gpu, &frame)?; // no wait: two frames in flight
        if let Some(stats) = done {
            println!("frame {}: {:.2} ms", stats.id, stats.gpu_ms);
        }
    }
    renderer.finish(&gpu)?; // wait for the rest
    let image = renderer.read_colour(&gpu)?; // the last frame, linear RGB
    waterline::output::write_png("out/fly.png".as_ref(), &waterline::output::colour_image(&image))?;
    Ok(gpu.check_validation()?)
}
