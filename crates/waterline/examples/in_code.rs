//! A scene made in code, with no file: three posts and a buoy built as
//! meshes here, a camera that glides past them, five frames rendered with
//! DBS into `out/in-code/frame-N.png`, each frame's GPU time printed.
//! `cargo run --release --example in_code`; `cargo test` runs it too (its
//! test below, under validation in CI). An optional argument names the
//! output folder.

use std::f32::consts::TAU;

use glam::{DVec3, Vec3};
use waterline::frame::Frame;
use waterline::gpu::{Gpu, GpuOptions};
use waterline::renderer::{Pass, Renderer, RendererOptions};
use waterline::scene::{CameraKeyframe, Material, Mesh, MeshVertex, Model, SceneBuilder};
use waterline::Method;

/// A closed cylinder of radius 1 from y = 0 to y = 1, `sides` around.
fn cylinder(sides: u32) -> Mesh {
    let mut vertices = Vec::new();
    let mut indices = Vec::new();
    for i in 0..=sides {
        let a = TAU * i as f32 / sides as f32;
        let n = Vec3::new(a.cos(), 0.0, -a.sin());
        let u = i as f32 / sides as f32;
        vertices.push(MeshVertex::new(n, n, [u, 0.0]));
        vertices.push(MeshVertex::new(n + Vec3::Y, n, [u, 1.0]));
    }
    for i in 0..sides {
        let (b, t, nb, nt) = (2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 3);
        indices.extend([b, nb, t, t, nb, nt]);
    }
    // The caps: a centre vertex each, facing up and down.
    for (y, normal) in [(0.0, -Vec3::Y), (1.0, Vec3::Y)] {
        let centre = vertices.len() as u32;
        vertices.push(MeshVertex::new(Vec3::new(0.0, y, 0.0), normal, [0.5, 0.5]));
        for i in 0..=sides {
            let a = TAU * i as f32 / sides as f32;
            vertices.push(MeshVertex::new(Vec3::new(a.cos(), y, -a.sin()), normal, [0.5, 0.5]));
        }
        for i in 0..sides {
            let (r0, r1) = (centre + 1 + i, centre + 2 + i);
            indices.extend(if y > 0.5 { [centre, r0, r1] } else { [centre, r1, r0] });
        }
    }
    Mesh::new(vertices, indices)
}

/// A unit sphere, `rings` from pole to pole.
fn sphere(rings: u32) -> Mesh {
    let mut vertices = Vec::new();
    let mut indices = Vec::new();
    let sides = 2 * rings;
    for r in 0..=rings {
        let polar = std::f32::consts::PI * r as f32 / rings as f32;
        for s in 0..=sides {
            let a = TAU * s as f32 / sides as f32;
            let n = Vec3::new(polar.sin() * a.cos(), polar.cos(), -polar.sin() * a.sin());
            vertices.push(MeshVertex::new(n, n, [s as f32 / sides as f32, r as f32 / rings as f32]));
        }
    }
    for r in 0..rings {
        for s in 0..sides {
            let (a, b) = (r * (sides + 1) + s, (r + 1) * (sides + 1) + s);
            indices.extend([a, b, a + 1, a + 1, b, b + 1]);
        }
    }
    Mesh::new(vertices, indices)
}

fn coloured(colour: Vec3) -> Material {
    Material { colour, ..Material::default() }
}

#[cfg_attr(test, allow(dead_code))]
fn main() -> waterline::Result<()> {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let out = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "out/in-code".into()));
    run(&out)
}

/// Builds the scene and renders its frames into `out`.
fn run(out: &std::path::Path) -> waterline::Result<()> {
    let keys = [
        CameraKeyframe {
            time: 0.0,
            position: DVec3::new(-4.0, 1.6, 9.0),
            target: DVec3::new(0.0, 0.4, 0.0),
            fov_y_degrees: None,
        },
        CameraKeyframe {
            time: 2.0,
            position: DVec3::new(3.0, 1.0, 8.0),
            target: DVec3::new(0.5, 0.3, 0.0),
            fov_y_degrees: None,
        },
    ];
    let mut builder = SceneBuilder::new("in-code", [480, 270])
        .camera_path(&keys, 50.0)
        .wave(0.04, 3.0, 20.0)
        .wave(0.025, 1.8, 75.0)
        .wave(0.015, 1.1, 140.0);
    for (i, (x, z, colour)) in [
        (-1.5, 0.0, Vec3::new(0.5, 0.35, 0.2)),
        (0.4, -1.5, Vec3::new(0.75, 0.1, 0.1)),
        (2.2, 0.8, Vec3::new(0.85, 0.85, 0.8)),
    ]
    .into_iter()
    .enumerate()
    {
        let post = Model::from_mesh("post", cylinder(24), coloured(colour));
        builder =
            builder.object(&format!("post-{i}"), post, DVec3::new(x, -3.0, z), [0.0; 3], DVec3::new(0.25, 5.0, 0.25));
    }
    let buoy = Model::from_mesh("buoy", sphere(16), coloured(Vec3::new(0.95, 0.4, 0.05)));
    let scene = builder.object("buoy", buoy, DVec3::new(-0.3, 0.0, 2.0), [0.0; 3], DVec3::splat(0.4)).build()?;

    let gpu = Gpu::new(&GpuOptions::from_env(false, None))?;
    let mut renderer = Renderer::new(&gpu, &scene, RendererOptions::default())?;
    std::fs::create_dir_all(out).map_err(|source| waterline::Error::Io { path: out.to_path_buf(), source })?;
    for i in 0..5 {
        let frame = Frame::at(&scene, Method::DBS, i as f32 * 0.5);
        let stats = renderer.render(&gpu, &frame)?;
        let image = renderer.read_colour(&gpu)?;
        let path = out.join(format!("frame-{i}.png"));
        waterline::output::write_png(&path, &waterline::output::colour_image(&image))?;
        println!(
            "frame {i} at t = {:.1} s: GPU {:.2} ms, water pass {:.2} ms -> {}",
            i as f32 * 0.5,
            stats.gpu_ms,
            stats.pass_ms[Pass::Water],
            path.display()
        );
    }
    Ok(gpu.check_validation()?)
}

#[cfg(test)]
mod tests {
    /// The example as CI runs it: five frames written, validation clean.
    #[test]
    fn the_example_renders_its_frames() {
        let out = std::env::temp_dir().join(format!("waterline-in-code-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&out);
        super::run(&out).expect("the example runs");
        for i in 0..5 {
            let frame = image::open(out.join(format!("frame-{i}.png"))).expect("a frame").to_rgb8();
            assert_eq!(frame.dimensions(), (480, 270));
        }
        let first = image::open(out.join("frame-0.png")).unwrap().to_rgb8();
        let last = image::open(out.join("frame-4.png")).unwrap().to_rgb8();
        assert_ne!(first, last, "the camera moves between the first frame and the last");
        let _ = std::fs::remove_dir_all(&out);
    }
}
