//! Displaced water (`water.displacement = "gerstner"`): the normal map is
//! the displaced surface's normal; the surface the GPU draws is the one the
//! reference traces; every method's picture is finite from calm waves to
//! the largest the scene check lets through; and the trade-off's wave
//! sweeps stop where the scene check or the reflection map refuses the
//! waves, naming the limit.

use crate::common;

use glam::{Vec2, Vec3, Vec4};
use waterline::frame::Frame;
use waterline::optics;
use waterline::passes::waves::{wave_constants, WAVE_MAP_SIZE};
use waterline::renderer::{Renderer, RendererOptions};
use waterline::scene::Scene;
use waterline::Method;
use waterline_lab::reference;
use waterline_lab::tradeoff::sweep::{self, SweepKind};
use waterline_lab::tradeoff::TradeoffOptions;

/// A post in the water seen from 1.5 m through a 20 degree view, over
/// `waves` (`common::HARBOR_WAVES` times `factor`), displaced with
/// `choppiness` or flat.
fn scene(name: &str, factor: f64, displaced: Option<f64>) -> Scene {
    // A dense grid, so that the mesh follows the waves far out.
    let mut water = common::water(common::HARBOR_WAVES).replace("grid = [64, 64]", "grid = [256, 256]");
    if let Some(c) = displaced {
        water = water
            .replace("typical_k = 1.2\n", &format!("typical_k = 1.2\ndisplacement = \"gerstner\"\nchoppiness = {c}\n"));
    }
    let text = common::scene_header([0.0, 1.5, 0.0], [0.0, 0.3, -8.0], [128, 96])
        .replace("fov_y_degrees = 50.0", "fov_y_degrees = 20.0")
        + &water
        + &common::object("post", "post", [0.4, 0.0, -5.0], [0.3, 2.0, 0.3], [0.7, 0.3, 0.2]);
    let scene = common::inline_scene(name, &text);
    let water = scene.water.scaled(factor, 1.0);
    scene.with_water(water).expect("the scaled waves pass the scene check")
}

/// The displaced surface's normal at rest position `p` (metres on the
/// tile), from the Gerstner waves' exact derivatives: the tangents
/// dS/dx0 and dS/dz0 of S(x0) = x0 + sum (c a k/|k| cos theta, a sin theta).
fn analytic_normal(waves: &[Vec4], choppiness: f32, p: Vec2, time: f32) -> Vec3 {
    let (mut tangent_x, mut tangent_z) = (Vec3::X, Vec3::Z);
    for w in waves {
        let k = Vec2::new(w.x, w.y);
        let along = k / k.length();
        let theta = k.dot(p) - w.w * time;
        let (s, c) = theta.sin_cos();
        // d/dx0 of (c a along cos, a sin): (-c a along k.x sin, a k.x cos).
        for (tangent, kj) in [(&mut tangent_x, k.x), (&mut tangent_z, k.y)] {
            *tangent +=
                Vec3::new(-choppiness * w.z * along.x * kj * s, w.z * kj * c, -choppiness * w.z * along.y * kj * s);
        }
    }
    tangent_z.cross(tangent_x).normalize()
}

#[test]
fn the_normal_map_is_the_displaced_surfaces_normal() {
    let gpu = common::gpu();
    let choppiness = 0.7;
    let scene = scene("displaced-normals", 1.5, Some(choppiness));
    let mut renderer = Renderer::new(&gpu, &scene, RendererOptions::default()).expect("renderer builds");
    let time = 1.3;
    renderer.render(&gpu, &Frame::at(&scene, Method::DBS, time)).expect("frame renders");
    let normals = renderer.read_normal_map(&gpu).expect("normal map");
    let heights = renderer.read_height_map(&gpu).expect("height map");
    drop(renderer);
    common::finish(&gpu);

    let waves: Vec<Vec4> =
        wave_constants(&scene.water)[..scene.water.waves.len()].iter().map(|w| Vec4::from(*w)).collect();
    let step = (scene.water.tile / WAVE_MAP_SIZE as f64) as f32;
    let (mut worst, mut worst_flat, mut worst_height) = (0.0f32, 0.0f32, 0.0f32);
    for j in (0..WAVE_MAP_SIZE).step_by(7) {
        for i in (0..WAVE_MAP_SIZE).step_by(5) {
            let p = Vec2::new(i as f32, j as f32) * step;
            let gpu_normal = Vec3::from_slice(&normals.at(i, j)[..3]);
            worst = worst.max((gpu_normal - analytic_normal(&waves, choppiness as f32, p, time)).length());
            // The same waves without their horizontal motion: what the test
            // must tell apart.
            worst_flat = worst_flat.max((gpu_normal - analytic_normal(&waves, 0.0, p, time)).length());
            let surface: Vec3 = waves.iter().map(|&w| optics::gerstner(w, choppiness as f32, p, time)).sum();
            let texel = heights.at(i, j);
            worst_height = worst_height.max((Vec3::new(texel[0], texel[1], texel[2]) - surface).length());
            // The normal map's alpha holds the height.
            assert!((normals.at(i, j)[3] - surface.y).abs() < 1e-3, "texel ({i}, {j}): height in alpha");
        }
    }
    println!(
        "normal map against the exact normal: {worst:.2e} (against the unmoved waves' {worst_flat:.2e}); \
         height map: {worst_height:.2e} m"
    );
    // Central differences over 256 texels of a tile of 24 m take a slope
    // sin(k h)/(k h) of the exact one: under 3 % at the shortest wave
    // (1.7 m, 15 texels), so about 0.6 % of a normal tilted by 0.3; half
    // floats add 1e-3.
    assert!(worst < 8e-3, "the normal map is {worst} from the displaced surface's normal");
    assert!(worst_flat > 2.5 * worst, "the test cannot tell the choppy normal ({worst_flat}) from the sines'");
    assert!(worst_height < 1e-5, "the height map is {worst_height} m from the waves");
}

/// The picture of displaced water agrees with the reference traced over
/// the displaced surface better than with one traced over the flat plane,
/// and the flat picture the other way round: the surface the GPU draws is
/// the one the reference meets (both lift the post's waterline with the
/// crests). Without choppiness, so the two share one normal map.
#[test]
fn the_gpu_draws_the_surface_the_reference_traces() {
    let gpu = common::gpu();
    let displaced = scene("displaced-surface", 2.0, Some(0.0));
    let flat = scene("flat-surface", 2.0, None);
    let progress = indicatif::ProgressBar::hidden();
    let mut flips = Vec::new();
    for (name, drawn) in [("displaced", &displaced), ("flat", &flat)] {
        let mut renderer = Renderer::new(&gpu, drawn, RendererOptions::default()).expect("renderer builds");
        let frame = Frame::at(drawn, Method::DBS, 0.7);
        renderer.render(&gpu, &frame).expect("frame renders");
        let picture = waterline::output::colour_image(&renderer.read_colour(&gpu).expect("colour"));
        // Both references read the same normal map (no choppiness) and
        // views (the same slopes), the drawn frame's.
        let against = |traced: &Scene| {
            let r = reference::trace_rendered(&gpu, &renderer, traced, &frame, 4, &progress).expect("reference");
            common::flip(&r.image(), &picture).0
        };
        let (to_displaced, to_flat) = (against(&displaced), against(&flat));
        println!(
            "{name} picture: FLIP {to_displaced:.4} against the displaced reference, {to_flat:.4} against the flat"
        );
        flips.push((to_displaced, to_flat));
    }
    common::finish(&gpu);
    let [(d_d, d_f), (f_d, f_f)] = [flips[0], flips[1]];
    assert!(d_d < 0.9 * d_f, "the displaced picture is not closer to the displaced reference: {d_d} vs {d_f}");
    assert!(f_f < 0.9 * f_d, "the flat picture is not closer to the flat reference: {f_f} vs {f_d}");
}

#[test]
fn every_method_is_finite_at_every_amplitude_the_check_lets_through() {
    let gpu = common::gpu();
    let methods: Vec<Method> = Method::paper().chain([Method::MARCH]).collect();
    let base = scene("displaced-amplitudes", 1.0, Some(0.8));
    let mut measured = Vec::new();
    for factor in [0.0, 0.5, 1.0, 1.5, 2.0, 100.0] {
        let water = base.water.scaled(factor, 1.0);
        let scene = match base.with_water(water) {
            Ok(scene) => scene,
            Err(e) => {
                // x100 folds over itself.
                assert!(factor > 2.0 && e.to_string().contains("folds over itself"), "x{factor}: {e}");
                continue;
            }
        };
        let options = RendererOptions { methods: methods.clone(), ..Default::default() };
        let mut renderer = match Renderer::new(&gpu, &scene, options) {
            Ok(renderer) => renderer,
            Err(e) => {
                // x2: the reflection map cannot cover the waves' deviation.
                assert!(factor > 1.5 && e.to_string().contains("beyond the 80 deg"), "x{factor}: {e}");
                continue;
            }
        };
        for &method in &methods {
            for time in [0.0, 2.9] {
                renderer.render(&gpu, &Frame::at(&scene, method, time)).expect("frame renders");
                let colour = renderer.read_colour(&gpu).expect("colour");
                colour.check_finite().unwrap_or_else(|e| panic!("x{factor}, {method}, t = {time}: {e}"));
            }
        }
        renderer.read_normal_map(&gpu).expect("normals").check_finite().expect("finite normals");
        renderer.read_height_map(&gpu).expect("heights").check_finite().expect("finite heights");
        measured.push(factor);
    }
    common::finish(&gpu);
    // Up to the largest the checks let through: x1.5 (its slope bound 0.45,
    // a deviation of 53 degrees on a half-angle of 13).
    assert_eq!(measured, [0.0, 0.5, 1.0, 1.5], "the amplitudes rendered");
}

fn sweep_options() -> TradeoffOptions {
    let mut options = TradeoffOptions::new(vec![Method::DBS], 2, 1, 0.5);
    options.reference_rays = 1;
    options.refractions = vec![waterline::method::Refraction::default()];
    options.wave_filters = vec![waterline::method::WaveFilter::default()];
    options
}

#[test]
fn the_sweeps_stop_at_the_limit_and_name_it() {
    let gpu = common::gpu();
    let base = scene("displaced-sweep", 1.0, Some(0.5));
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("displaced-sweep");
    let mut staged = waterline::output::Staged::protecting(&base.inputs());
    let options = sweep_options();
    // Steeper waves: the reflection map's coverage is the limit.
    let (_, slopes) =
        sweep::run(&gpu, &base, &options, SweepKind::Slopes, &[1.0, 1.5, 2.5, 4.0], &out, &mut staged).expect("sweep");
    println!("{}", slopes.table());
    assert_eq!(slopes.points.len(), 2, "x1 and x1.5 are measured, x2.5 refused");
    let limit = slopes.limit.as_deref().expect("a limit");
    assert!(limit.starts_with("x2.5: ") && limit.contains("beyond the 80 deg the reflection map can cover"), "{limit}");
    assert!(slopes.points[1].waves.rms_slope > 1.4 * slopes.points[0].waves.rms_slope);
    // Higher waves of the same slopes: the camera, 1.5 m up, is the limit.
    let (_, amplitudes) =
        sweep::run(&gpu, &base, &options, SweepKind::Amplitudes, &[1.0, 4.0, 40.0], &out, &mut staged).expect("sweep");
    println!("{}", amplitudes.table());
    assert_eq!(amplitudes.points.len(), 2);
    let limit = amplitudes.limit.as_deref().expect("a limit");
    assert!(limit.starts_with("x40: ") && limit.contains("highest crest"), "{limit}");
    let (one, four) = (&amplitudes.points[0].waves, &amplitudes.points[1].waves);
    assert!(
        (four.rms_slope / one.rms_slope - 1.0).abs() < 0.05,
        "the slopes stay: {} vs {}",
        one.rms_slope,
        four.rms_slope
    );
    assert!((four.crest_m / one.crest_m - 4.0).abs() < 1e-9);
    for point in slopes.points.iter().chain(&amplitudes.points) {
        let dbs = &point.methods["dbs"];
        assert!(dbs.picture_flip_mean.is_finite() && dbs.picture_flip_mean > 0.0, "{:?}", point.waves);
    }
    // A sweep whose first factor is refused already is an error.
    let err = sweep::run(&gpu, &base, &options, SweepKind::Amplitudes, &[40.0], &out, &mut staged).unwrap_err();
    assert!(err.to_string().contains("the first factor, 40, is refused already"), "{err}");
    drop(staged);
    common::finish(&gpu);
}
