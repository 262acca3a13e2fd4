//! The sun's glint (`water.wind_speed`, `glint.frag`): the renderer's glint
//! is the reference's, lights the water where the reference does and as
//! much, is absent without wind, and is finite at every sun angle with
//! every wave filter, and a frame may leave it out; the lobe itself is
//! finite and non-negative over every direction and spread.

use crate::common;

use glam::{Vec2, Vec3};
use waterline::frame::Frame;
use waterline::method::WaveFilter;
use waterline::optics;
use waterline::renderer::{Renderer, RendererOptions};
use waterline::scene::Scene;
use waterline::Method;
use waterline_lab::reference;

/// A post in harbor's waves seen from 1.5 m, the sun `elevation` degrees up
/// straight ahead, with a 5 m/s wind (`wind`) or none.
fn scene(name: &str, elevation: f64, wind: bool) -> Scene {
    common::inline_scene(name, &scene_text(elevation, wind))
}

fn scene_text(elevation: f64, wind: bool) -> String {
    let e = elevation.to_radians();
    let sun = format!("direction = [0.0, {:.6}, {:.6}]", e.sin(), -e.cos());
    let mut water = common::water(common::HARBOR_WAVES);
    if wind {
        water = water.replace("typical_k = 1.2\n", "typical_k = 1.2\nwind_speed = 5.0\n");
    }
    common::scene_header([0.0, 1.5, 0.0], [0.0, 0.5, -8.0], [128, 96]).replace("direction = [0.3, 0.8, 0.4]", &sun)
        + "\n[picture]\ntone_mapping = \"aces\"\n"
        + &water
        + &common::object("post", "post", [0.4, 0.0, -5.0], [0.3, 2.0, 0.3], [0.7, 0.3, 0.2])
}

fn luminance(c: Vec3) -> f64 {
    waterline_lab::hdr_flip::luminance(c) as f64
}

#[test]
fn the_glint_is_the_references() {
    let gpu = common::gpu();
    let glinting = scene("glint", 10.0, true);
    let calm = scene("no-glint", 10.0, false);
    let progress = indicatif::ProgressBar::hidden();
    let mut results = Vec::new();
    for (name, drawn) in [("glint", &glinting), ("no glint", &calm)] {
        let mut renderer = Renderer::new(&gpu, drawn, RendererOptions::default()).expect("renderer builds");
        let frame = Frame::at(drawn, Method::DBS, 0.7);
        renderer.render(&gpu, &frame).expect("frame renders");
        let colour = renderer.read_colour(&gpu).expect("colour");
        colour.check_finite().expect("finite");
        let picture = waterline::output::picture_image(&colour, &drawn.picture);
        let radiance = colour.rgb();
        let traced = |s: &Scene| reference::trace_rendered(&gpu, &renderer, s, &frame, 4, &progress).expect("trace");
        let (with, without) = (traced(&glinting), traced(&calm));
        // The water's mean luminance, drawn and traced, over the pixels
        // every ray of which met the water.
        let water: Vec<usize> =
            (0..radiance.len()).filter(|&i| with.seen[i] == waterline_lab::reference::Seen::Water).collect();
        let mean = |c: &[Vec3]| water.iter().map(|&i| luminance(c[i])).sum::<f64>() / water.len() as f64;
        let flips = (common::flip(&with.image(), &picture).0, common::flip(&without.image(), &picture).0);
        println!(
            "{name}: FLIP {:.4} against the glinting reference, {:.4} against the calm one; the water's mean \
             luminance {:.4}, the glinting reference's {:.4}, the calm one's {:.4} ({} pixels)",
            flips.0,
            flips.1,
            mean(&radiance),
            mean(&with.colour),
            mean(&without.colour),
            water.len()
        );
        results.push((flips, mean(&radiance), mean(&with.colour), mean(&without.colour)));
    }
    common::finish(&gpu);
    let [((g_g, g_c), glint_mean, traced_glint, traced_calm), ((c_g, c_c), calm_mean, _, _)] = [results[0], results[1]];
    assert!(g_g < 0.8 * g_c, "the glinting picture is not nearer the glinting reference: {g_g} vs {g_c}");
    assert!(c_c < 0.8 * c_g, "the calm picture is not nearer the calm reference: {c_c} vs {c_g}");
    // The glint brings the water much of its light here, and as much as
    // the reference's does (within a tenth of what it adds).
    assert!(traced_glint > 1.5 * traced_calm, "the reference's glint adds little: {traced_glint} vs {traced_calm}");
    let (added, traced_added) = (glint_mean - calm_mean, traced_glint - traced_calm);
    assert!(
        (added - traced_added).abs() < 0.1 * traced_added,
        "the glint adds {added:.4} to the water's luminance, the reference's {traced_added:.4}"
    );
}

/// A wall 10 m high across the whole view, 6 m out, hides the sun (10
/// degrees up behind it) from all the water before it: the reference's
/// glint is none there. The renderer's glint does not know of shadows
/// (`glint.frag` says why), so it shows: the figure is printed.
#[test]
fn an_object_between_the_water_and_the_sun_hides_the_references_glint() {
    let gpu = common::gpu();
    let wall = common::object("wall", "wall", [0.0, -1.0, -6.0], [200.0, 11.0, 1.0], [0.5, 0.5, 0.5]);
    let with_wall = |name: &str, wind: bool| common::inline_scene(name, &(scene_text(10.0, wind) + &wall));
    let (glinting, calm) = (with_wall("walled glint", true), with_wall("walled calm", false));
    let progress = indicatif::ProgressBar::hidden();
    let mut water_means = Vec::new();
    let mut traced_glint = 0.0;
    for drawn in [&glinting, &calm] {
        let mut renderer = Renderer::new(&gpu, drawn, RendererOptions::default()).expect("renderer builds");
        let frame = Frame::at(drawn, Method::DBS, 0.7);
        renderer.render(&gpu, &frame).expect("frame renders");
        let radiance = renderer.read_colour(&gpu).expect("colour").rgb();
        let traced = reference::trace_rendered(&gpu, &renderer, drawn, &frame, 1, &progress).expect("trace");
        let water: Vec<usize> = (0..radiance.len()).filter(|&i| traced.seen[i] == reference::Seen::Water).collect();
        assert!(water.len() > 1000, "only {} water pixels before the wall", water.len());
        water_means.push(water.iter().map(|&i| luminance(radiance[i])).sum::<f64>() / water.len() as f64);
        traced_glint += traced.glint.iter().map(|&g| luminance(g)).sum::<f64>();
    }
    common::finish(&gpu);
    println!(
        "behind a wall: the water's mean luminance {:.4} with wind, {:.4} without",
        water_means[0], water_means[1]
    );
    assert_eq!(traced_glint, 0.0, "the reference's glint shows through the wall");
    assert!(water_means[0] > water_means[1], "the renderer's glint is gone without its shadow test");
}

/// A frame that asks for no glint (`Frame::with_glint(false)`, as the
/// trade-off does to time the glint) draws the paper's water: the windless
/// scene's picture, bit for bit, with every wave filter; and with the glint
/// the picture differs, and its main view counts the glint's draw of the
/// water grid.
#[test]
fn a_frame_without_the_glint_is_the_windless_scenes() {
    let gpu = common::gpu();
    let (glinting, calm) = (scene("glint off", 10.0, true), scene("windless", 10.0, false));
    let mut with_wind = Renderer::new(&gpu, &glinting, RendererOptions::default()).expect("renderer builds");
    let mut windless = Renderer::new(&gpu, &calm, RendererOptions::default()).expect("renderer builds");
    for waves in WaveFilter::every() {
        let frame = Frame::at(&glinting, Method::DBS, 0.7).with_waves(waves);
        let off = with_wind.render(&gpu, &frame.clone().with_glint(false)).expect("frame renders");
        let off_colour = with_wind.read_colour(&gpu).expect("colour").rgb();
        let on = with_wind.render(&gpu, &frame).expect("frame renders");
        let on_colour = with_wind.read_colour(&gpu).expect("colour").rgb();
        let plain = windless.render(&gpu, &frame).expect("frame renders");
        let plain_colour = windless.read_colour(&gpu).expect("colour").rgb();
        assert!(off_colour == plain_colour, "{waves}: the frame without its glint is not the windless scene's");
        assert!(on_colour != plain_colour, "{waves}: the glint changed nothing");
        assert_eq!(off.water_triangles, plain.water_triangles, "{waves}: the water's triangles");
        assert_eq!(on.water_triangles, 2 * plain.water_triangles, "{waves}: the glint's draw of the grid uncounted");
    }
    drop((with_wind, windless));
    common::finish(&gpu);
}

/// With every wave filter, the sun from below the horizon to the zenith,
/// in a 5 m/s wind and in none (the lobe at its floor, the sharpest): every
/// picture finite, within the half-float target's range.
#[test]
fn the_glint_is_finite_at_every_sun_angle() {
    let gpu = common::gpu();
    let mut checked = 0;
    for (elevation, wind) in [-5.0, 0.0, 0.01, 12.0, 60.0, 89.9].into_iter().map(|e| (e, "5.0")).chain([
        (0.01, "0.0"),
        (3.0, "0.0"),
        (12.0, "0.0"),
    ]) {
        let text = scene_text(elevation, true).replace("wind_speed = 5.0", &format!("wind_speed = {wind}"));
        let s = common::inline_scene(&format!("sun at {elevation}, wind {wind}"), &text);
        let mut renderer = Renderer::new(&gpu, &s, RendererOptions::default()).expect("renderer builds");
        for waves in WaveFilter::every() {
            let frame = Frame::at(&s, Method::DBS, 0.3).with_waves(waves);
            renderer.render(&gpu, &frame).expect("frame renders");
            let colour = renderer.read_colour(&gpu).expect("colour");
            colour.check_finite().unwrap_or_else(|e| panic!("sun at {elevation} deg, wind {wind}, {waves}: {e}"));
            checked += 1;
        }
    }
    common::finish(&gpu);
    assert_eq!(checked, 9 * WaveFilter::every().count());
}

/// The lobe over every pair of directions (the sphere, its poles and the
/// horizon included), mean slopes up to 10 and variances from none to 100:
/// finite, never negative, and zero with the sun below the horizon.
#[test]
fn the_lobe_is_finite_and_non_negative_everywhere() {
    let mut directions = Vec::new();
    for i in 0..=24 {
        let elevation = (-90.0 + 7.5 * i as f32).to_radians();
        for j in 0..12 {
            let azimuth = (30.0 * j as f32).to_radians();
            directions.push(Vec3::new(
                elevation.cos() * azimuth.cos(),
                elevation.sin(),
                elevation.cos() * azimuth.sin(),
            ));
        }
    }
    directions.extend([Vec3::Y, -Vec3::Y, Vec3::X, Vec3::new(1.0, 1e-7, 0.0).normalize()]);
    let slopes = [Vec2::ZERO, Vec2::new(0.1, -0.05), Vec2::new(10.0, 0.0), Vec2::new(-3.0, 7.0)];
    let variances = [0.0, 1e-12, optics::MIN_GLINT_VARIANCE, 0.01, 1.0, 100.0];
    let mut count = 0;
    for &to_eye in &directions {
        for &to_sun in &directions {
            for &slope in &slopes {
                for &v in &variances {
                    let lobe = optics::sun_glint(to_eye, to_sun, slope, Vec2::new(v, v * 0.5 + 1e-9));
                    assert!(
                        lobe.is_finite() && (0.0..=optics::MAX_GLINT_LOBE).contains(&lobe),
                        "{to_eye} {to_sun} {slope} {v}: {lobe}"
                    );
                    if to_sun.y < 0.0 {
                        assert_eq!(lobe, 0.0, "the sun below the horizon lights the water: {to_sun}");
                    }
                    count += 1;
                }
            }
        }
    }
    assert!(count > 2_000_000);
    // The lobe integrates the slope density: looking straight down with
    // the sun straight up and no shadowing to speak of, it is the density
    // at the flat slope over 4, 1 / (8 pi var).
    let v = 0.01;
    let peak = optics::sun_glint(Vec3::Y, Vec3::Y, Vec2::ZERO, Vec2::splat(v));
    assert!((peak - 1.0 / (8.0 * std::f32::consts::PI * v)).abs() < 1e-3 * peak, "{peak}");
}
