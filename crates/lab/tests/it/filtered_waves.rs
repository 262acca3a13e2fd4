//! The filtered waves (`WaveFilter`): the slope moments' mip chain is
//! finite at every level, whatever the waves' amplitude, each level the box
//! average of the one above; every filter's picture is finite; and with the
//! sun off and a white sky, the water's mean radiance stays within the
//! reference's (traced over the full-resolution normals) to the tolerance
//! measured here, for every filter.

use crate::common;

use waterline::frame::Frame;
use waterline::method::WaveFilter;
use waterline::renderer::{Renderer, RendererOptions};
use waterline::scene::Scene;
use waterline::Method;
use waterline_lab::reference::{self, Seen};

/// Waves from none to the steepest the scene check lets a narrow camera
/// render (slopes up to 0.52, 28 degrees).
const AMPLITUDES: [(&str, f64); 4] = [("still", 0.0), ("harbor", 1.0), ("rough", 4.0), ("steep", 8.0)];

fn waves(scale: f64) -> String {
    if scale == 0.0 {
        return String::new();
    }
    format!(
        "[[water.waves]]\namplitude = {}\nwavelength = 4.0\ndirection_degrees = 20.0\n\
         [[water.waves]]\namplitude = {}\nwavelength = 1.5\ndirection_degrees = 110.0\n",
        0.02 * scale,
        0.008 * scale
    )
}

/// A narrow, square view (20 degrees), so that steep waves stay within
/// what the reflection map covers.
fn wavy_scene(name: &str, scale: f64) -> Scene {
    let text = common::scene_header([0.0, 1.5, 0.0], [0.0, 0.2, -8.0], [96, 96])
        .replace("fov_y_degrees = 50.0", "fov_y_degrees = 20.0")
        + &common::water(&waves(scale))
        + &common::object("post", "post", [1.5, 0.0, -5.0], [0.3, 2.0, 0.3], [0.7, 0.3, 0.2]);
    common::inline_scene(name, &text)
}

#[test]
fn every_level_of_the_slope_moments_is_finite_and_the_mean_of_the_one_above() {
    let gpu = common::gpu();
    for (name, scale) in AMPLITUDES {
        let scene = wavy_scene(&format!("filtered-{name}"), scale);
        let mut renderer = Renderer::new(&gpu, &scene, RendererOptions::default()).expect("renderer builds");
        for time in [0.0, 1.7] {
            for waves in WaveFilter::every() {
                let frame = Frame::at(&scene, Method::DBS, time).with_waves(waves);
                renderer.render(&gpu, &frame).expect("frame renders");
                renderer.read_colour(&gpu).expect("colour").check_finite().expect("a finite picture");
            }
            let levels: Vec<_> = (0..renderer.slope_moment_levels())
                .map(|level| renderer.read_slope_moments(&gpu, level).expect("a level"))
                .collect();
            assert_eq!(levels.len(), 9, "256 texels down to 1: nine levels");
            let mut widest = 0.0f32;
            for (level, image) in levels.iter().enumerate() {
                image.check_finite().unwrap_or_else(|e| panic!("{name}, level {level}: {e}"));
                for t in &image.texels {
                    // Half floats round the moments; the variance they leave
                    // is never below rounding of the squares.
                    for axis in 0..2 {
                        let variance = t[2 + axis] - t[axis] * t[axis];
                        assert!(variance >= -2e-3 * t[2 + axis].max(1e-4), "{name}, level {level}: {t:?}");
                        widest = widest.max(variance);
                    }
                }
                if level == 0 {
                    continue;
                }
                let above = &levels[level - 1];
                for y in 0..image.height {
                    for x in 0..image.width {
                        let mut mean = [0.0f32; 4];
                        for (i, j) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                            let t = above.at(2 * x + i, 2 * y + j);
                            mean.iter_mut().zip(t).for_each(|(m, v)| *m += v / 4.0);
                        }
                        let t = image.at(x, y);
                        for c in 0..4 {
                            let tolerance = 2e-3 * mean[c].abs() + 1e-4 * (1.0 + scale as f32);
                            assert!(
                                (t[c] - mean[c]).abs() <= tolerance,
                                "{name}, level {level} ({x}, {y})[{c}]: {} against the mean above {}",
                                t[c],
                                mean[c]
                            );
                        }
                    }
                }
            }
            // Still water has no slope at any level; waves leave the coarsest
            // level with their whole variance.
            if scale == 0.0 {
                assert_eq!(widest, 0.0, "still water's slopes vary");
            } else {
                let coarsest = levels.last().expect("levels").at(0, 0);
                assert!(coarsest[2] > 0.0 && coarsest[3] > 0.0, "{name}: {coarsest:?}");
            }
        }
        drop(renderer);
    }
    common::finish(&gpu);
}

/// The sun off, the sky white, nothing above or under the water: every
/// reflection is 1 and every refraction deep water's colour, so the water
/// shows the Fresnel average alone.
fn white_sky_scene() -> Scene {
    let text = format!(
        r#"
[camera]
position = [0.0, 1.5, 0.0]
target = [0.0, 0.9, -8.0]
fov_y_degrees = 50.0
size = [192, 108]

[sun]
direction = [0.3, 0.8, 0.4]
colour = [0.0, 0.0, 0.0]
ambient = [0.25, 0.3, 0.35]

[sky]
zenith = [1.0, 1.0, 1.0]
horizon = [1.0, 1.0, 1.0]
{}"#,
        common::water(&waves(1.0))
    );
    common::inline_scene("filtered-white-sky", &text)
}

/// The water's mean radiance with each filter over the reference's, within
/// this: measured here (lavapipe, 64 rays) 0.9995 with none, 0.9975 with
/// mean (the mean slope's Fresnel) and 0.9998 with lean and lean-aniso.
const ENERGY_TOLERANCE: f64 = 0.01;

#[test]
fn with_a_white_sky_the_water_keeps_the_reference_energy() {
    let scene = white_sky_scene();
    let gpu = common::gpu();
    let mut renderer = Renderer::new(&gpu, &scene, RendererOptions::default()).expect("renderer builds");
    let frame = Frame::at(&scene, Method::DBS, 1.5);
    renderer.render(&gpu, &frame).expect("frame renders");
    let traced = reference::trace_rendered(&gpu, &renderer, &scene, &frame, 64, &indicatif::ProgressBar::hidden())
        .expect("traced");
    let water: Vec<usize> = (0..traced.seen.len()).filter(|&i| traced.seen[i] == Seen::Water).collect();
    assert!(water.len() > 5000, "{} water pixels", water.len());
    let luminance = |c: [f32; 3]| 0.2126 * c[0] as f64 + 0.7152 * c[1] as f64 + 0.0722 * c[2] as f64;
    let reference_mean =
        water.iter().map(|&i| luminance(traced.colour[i].to_array())).sum::<f64>() / water.len() as f64;
    let mut report = Vec::new();
    for waves in WaveFilter::every() {
        renderer.render(&gpu, &frame.clone().with_waves(waves)).expect("frame renders");
        let colour = renderer.read_colour(&gpu).expect("colour");
        colour.check_finite().expect("finite");
        let mean = water
            .iter()
            .map(|&i| {
                let t = colour.texels[i];
                luminance([t[0].clamp(0.0, 1.0), t[1].clamp(0.0, 1.0), t[2].clamp(0.0, 1.0)])
            })
            .sum::<f64>()
            / water.len() as f64;
        report.push((waves, mean / reference_mean));
    }
    drop(renderer);
    common::finish(&gpu);
    println!("mean water luminance over the reference's (64 rays): {report:?}");
    for (waves, ratio) in report {
        assert!((ratio - 1.0).abs() <= ENERGY_TOLERANCE, "{waves}: {ratio:.4} of the reference's energy");
    }
}
