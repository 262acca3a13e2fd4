//! The reference picture (`lab::reference`, the whole frame traced):
//! - where it and the renderer compute the same thing (the sky, objects
//!   seen directly, flat water with nothing beneath it) they agree;
//! - with waves, the lookups that find the true hit are closer to it than
//!   typical, end to end;
//! - it converges: 16 rays per pixel against 64 change each method's
//!   figure by less than the smallest gap between the methods' figures.

use crate::common;

use waterline::frame::Frame;
use waterline::output;
use waterline::renderer::{Renderer, RendererOptions};
use waterline::scene::Scene;
use waterline::Method;
use waterline_lab::reference::{self, Reference, Seen};
use waterline_lab::stats;

/// A wall and a post standing on the water, nothing under it: the
/// refraction is deep water in the renderer and in the reference alike, so
/// that the water differs only by its reflection and Fresnel.
fn dry_scene(name: &str, waves: &str) -> Scene {
    let text = common::scene_header([0.0, 1.5, 0.0], [0.0, 0.4, -8.0], [160, 120])
        + &common::water(waves)
        + &common::object("wall", "wall", [-6.0, 0.0, -10.0], [12.0, 4.0, 1.0], [0.8, 0.7, 0.6])
        + &common::object("post", "post", [1.5, 0.0, -5.0], [0.3, 2.0, 0.3], [0.7, 0.3, 0.2]);
    common::inline_scene(name, &text)
}

/// Each method's picture of the frame at 1.5 s, and the reference traced
/// with each of `rays`.
fn pictures(scene: &Scene, methods: &[Method], rays: &[u32]) -> (Vec<image::RgbImage>, Vec<Reference>) {
    let gpu = common::gpu();
    let mut renderer = Renderer::new(&gpu, scene, RendererOptions { methods: methods.to_vec(), ..Default::default() })
        .expect("renderer builds");
    let mut images = Vec::new();
    let mut references = Vec::new();
    for &method in methods {
        let frame = Frame::at(scene, method, 1.5);
        renderer.render(&gpu, &frame).expect("frame renders");
        images.push(output::colour_image(&renderer.read_colour(&gpu).expect("colour")));
        if references.is_empty() {
            let hidden = indicatif::ProgressBar::hidden();
            for &n in rays {
                references.push(reference::trace_rendered(&gpu, &renderer, scene, &frame, n, &hidden).expect("traced"));
            }
        }
    }
    drop(renderer);
    common::finish(&gpu);
    (images, references)
}

fn pixels_seeing(reference: &Reference, what: &dyn Fn(Seen) -> bool) -> Vec<(u32, u32)> {
    (0..reference.height)
        .flat_map(|y| (0..reference.width).map(move |x| (x, y)))
        .filter(|&(x, y)| what(reference.seen_at(x, y)))
        .collect()
}

fn channel_difference(a: &image::RgbImage, b: &image::RgbImage, (x, y): (u32, u32)) -> u8 {
    let (p, q) = (a.get_pixel(x, y).0, b.get_pixel(x, y).0);
    (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0)
}

/// FLIP of `picture` against `reference`, mean over `pixels`.
fn flip_over(reference: &image::RgbImage, picture: &image::RgbImage, pixels: &[(u32, u32)]) -> f64 {
    let error = stats::flip_error(reference, picture);
    let width = reference.width();
    pixels.iter().map(|&(x, y)| error[(y * width + x) as usize] as f64).sum::<f64>() / pixels.len().max(1) as f64
}

#[test]
fn where_both_compute_the_same_the_reference_and_the_renderer_agree() {
    let scene = dry_scene("reference-flat", "");
    let (images, references) = pictures(&scene, &[Method::DBS], &[1]);
    let (picture, traced) = (&images[0], references[0].image());
    // One ray through each pixel's centre, as the rasterizer samples.
    for (what, pixels) in [
        ("sky", pixels_seeing(&references[0], &|s| s == Seen::Sky)),
        ("objects", pixels_seeing(&references[0], &|s| matches!(s, Seen::Object(_)))),
        ("water", pixels_seeing(&references[0], &|s| s == Seen::Water)),
    ] {
        let differences: Vec<u8> = pixels.iter().map(|&p| channel_difference(&traced, picture, p)).collect();
        let mean = differences.iter().map(|&d| d as f64).sum::<f64>() / differences.len().max(1) as f64;
        let off = differences.iter().filter(|&&d| d > 3).count();
        println!(
            "{what}: {} pixels, mean largest channel difference {mean:.3} levels, {off} differ by more than 3",
            pixels.len()
        );
        assert!(pixels.len() > 1000, "{what}: only {} pixels", pixels.len());
        // The water's reflection is read from a map of about the output's
        // size, filtered: along reflected edges it differs by a texel.
        // (Measured: no pixel of any kind differed by more than 3 levels;
        // the mean differences were 0.09 levels for the sky, 0.01 for the
        // objects, 0.08 for the water.)
        let allowed = if what == "water" { 0.01 } else { 0.002 };
        assert!(
            (off as f64) < allowed * pixels.len() as f64,
            "{what}: {off} of {} pixels differ by more than 3 levels",
            pixels.len()
        );
        assert!(mean < 0.5, "{what}: the mean difference is {mean:.3} levels");
    }
}

const METHODS: [Method; 3] = [Method::TYPICAL, Method::DBS, Method::MARCH];

#[test]
fn with_waves_the_lookups_that_find_the_hit_are_closer_to_the_reference_and_it_converges() {
    let scene = dry_scene("reference-waves", common::HARBOR_WAVES);
    let (images, references) = pictures(&scene, &METHODS, &[1, 16, 64]);
    let water = pixels_seeing(&references[2], &|s| s == Seen::Water);
    assert!(water.len() > 5000, "only {} water pixels", water.len());
    // Per reference, each method's mean FLIP over the water.
    let figures: Vec<Vec<f64>> = references
        .iter()
        .map(|r| {
            let traced = r.image();
            images.iter().map(|picture| flip_over(&traced, picture, &water)).collect()
        })
        .collect();
    for (r, row) in references.iter().zip(&figures) {
        let named: Vec<String> = METHODS.iter().zip(row).map(|(m, f)| format!("{m} {f:.4}")).collect();
        println!("against the reference of {} rays per pixel: {}", r.rays, named.join(", "));
    }
    // End to end, against the supersampled reference: the lookups that find
    // the true hit leave less error than typical's constant.
    let [typical, dbs, march] = [0, 1, 2].map(|i| figures[2][i]);
    assert!(dbs < typical && march < typical, "typical {typical:.4}, DBS {dbs:.4}, march {march:.4}");
    // Convergence: 16 rays against 64 move each method's figure by less than
    // the smallest gap between two methods' figures.
    let smallest_gap = (0..3)
        .flat_map(|i| (i + 1..3).map(move |j| (i, j)))
        .map(|(i, j)| (figures[2][i] - figures[2][j]).abs())
        .fold(f64::INFINITY, f64::min);
    for (i, method) in METHODS.iter().enumerate() {
        let change = (figures[1][i] - figures[2][i]).abs();
        println!("{method}: 16 against 64 rays: {change:.5} (the smallest gap between methods: {smallest_gap:.5})");
        assert!(
            change < smallest_gap,
            "{method}: 16 rays against 64 change its FLIP by {change:.5}, more than the smallest gap {smallest_gap:.5}"
        );
    }
}
