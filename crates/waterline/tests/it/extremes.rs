//! Renders at the extremes docs/testing.md lists stay finite and
//! valid: a camera 1 cm above the water, the scene 100 km from the origin, scenes from 0.1 m to
//! 10 km across, steep waves. Moving the scene far away or scaling it must
//! not change the picture (everything is computed eye-relative).

use crate::common;

use glam::DVec3;
use waterline::frame::Frame;
use waterline::output::colour_image;
use waterline::renderer::{Renderer, RendererOptions};
use waterline::scene::Scene;
use waterline::Method;

const SIZE: [u32; 2] = [256, 192];

/// Renders `scene` with the paper's methods and two refined ones, checks every
/// read-back target for NaN and infinity, and returns the DBS image.
fn render_checked(gpu: &waterline::gpu::Gpu, scene: &Scene, label: &str) -> image::RgbImage {
    let options = RendererOptions { analysis: true, ..Default::default() };
    let mut renderer = Renderer::new(gpu, scene, options).expect("renderer builds");
    let mut dbs_image = None;
    for method in [Method::TYPICAL, Method::DBP, Method::SECANT, Method::MARCH, Method::DBS] {
        renderer.render(gpu, &Frame::at(scene, method, 3.0)).expect("frame renders");
        let colour = renderer.read_colour(gpu).expect("colour");
        let analysis = renderer.read_analysis(gpu).expect("analysis").expect("asked for");
        for image in [&colour, &analysis] {
            assert_eq!(image.non_finite_count(), 0, "{label}/{method}: {} holds NaN or infinity", image.name);
        }
        dbs_image = Some(colour_image(&colour));
    }
    for image in [
        renderer.read_reflection_map(gpu).expect("reflection"),
        renderer.read_refraction_map(gpu).expect("refraction"),
        renderer.read_normal_map(gpu).expect("normals"),
    ] {
        assert_eq!(image.non_finite_count(), 0, "{label}: {} holds NaN or infinity", image.name);
    }
    dbs_image.expect("rendered")
}

fn harbor() -> Scene {
    let mut scene = common::bundled("harbor");
    scene.set_size(SIZE).expect("size");
    scene
}

#[test]
fn a_camera_one_centimetre_above_the_water() {
    let gpu = common::gpu();
    let mut scene = harbor();
    scene.camera.position.y = scene.water.height + 0.01;
    scene.camera.target.y = scene.water.height + 0.01;
    render_checked(&gpu, &scene, "1 cm");
    common::finish(&gpu);
}

#[test]
fn the_scene_moved_100_km_from_the_origin_looks_the_same() {
    let gpu = common::gpu();
    let base = render_checked(&gpu, &harbor(), "origin");
    // A whole number of wave tiles, so that the waves stay where they were
    // against the objects.
    let tile = harbor().water.tile;
    let offset = DVec3::new((100_000.0 / tile).round() * tile, 0.0, -(100_000.0 / tile).round() * tile);
    let far = render_checked(&gpu, &common::transformed(&harbor(), 1.0, offset), "100 km");
    common::finish(&gpu);
    let difference = common::mean_abs_difference(&base, &far);
    println!("100 km from the origin: mean difference {difference:.3} of 255");
    assert!(difference < 0.05, "moving the scene 100 km changed the picture by {difference:.3} of 255 on average");
}

#[test]
fn scenes_from_ten_centimetres_to_ten_kilometres_across() {
    let gpu = common::gpu();
    let base = render_checked(&gpu, &harbor(), "harbor");
    // harbor's water is 400 m across: 0.00025 makes it 10 cm, 25 makes it 10 km.
    for scale in [0.00025, 25.0] {
        let image = render_checked(&gpu, &common::transformed(&harbor(), scale, DVec3::ZERO), &format!("x{scale}"));
        let difference = common::mean_abs_difference(&base, &image);
        println!("harbor scaled by {scale}: mean difference {difference:.3} of 255");
        assert!(difference < 1.0, "scaling the scene by {scale} changed the picture by {difference:.3} of 255");
    }
    common::finish(&gpu);
}

#[test]
fn steep_waves() {
    let gpu = common::gpu();
    let mut scene = harbor();
    // As steep as the reflection map can follow for this view: the widest
    // half-angle (horizontal, 31.8 degrees) plus the deviation of the
    // perturbed rays (1.1 x 2 atan(slope)) within 80 degrees; 95 % of that.
    let half_x = (SIZE[0] as f64 / SIZE[1] as f64 * (scene.camera.fov_y / 2.0).tan()).atan();
    let steepest = ((80f64.to_radians() - half_x) / 1.1 / 2.0).tan();
    let slope = scene.water.max_slope();
    for wave in &mut scene.water.waves {
        wave.amplitude *= 0.95 * steepest / slope;
    }
    println!("waves steepened to a slope of {:.3}", scene.water.max_slope());
    render_checked(&gpu, &scene, "steep");

    // Steeper than that, the renderer refuses the scene with a clear error.
    for wave in &mut scene.water.waves {
        wave.amplitude *= 1.2;
    }
    let refused = Renderer::new(&gpu, &scene, RendererOptions::default());
    let message = refused.err().map(|e| e.to_string()).unwrap_or_default();
    assert!(
        message.contains("harbor.toml") && message.contains("deviation"),
        "steeper waves were not refused: '{message}'"
    );
    common::finish(&gpu);
}
