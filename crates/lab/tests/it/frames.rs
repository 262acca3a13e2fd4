//! One renderer, many frames: a renderer built once for a scene renders
//! any camera a frame gives it as a renderer built for that camera would,
//! and the march's boxes follow the camera.

use crate::common;

use glam::DVec3;
use waterline::frame::Frame;
use waterline::gpu::Gpu;
use waterline::renderer::{Renderer, RendererOptions};
use waterline::scene::{Camera, Scene};
use waterline::Method;
use waterline_lab::stats::flip_mean;

/// The colour and analysis images of `frame`.
fn shot(gpu: &Gpu, renderer: &mut Renderer, frame: &Frame) -> (image::RgbImage, Vec<[f32; 4]>) {
    renderer.render(gpu, frame).expect("frame renders");
    let colour = renderer.read_colour(gpu).expect("colour");
    let analysis = renderer.read_analysis(gpu).expect("analysis").expect("asked for");
    (waterline::output::colour_image(&colour), analysis.texels)
}

/// The harbor at 256x192 and three of its viewpoints: the scene's own, one
/// low and to the side, one high and turned.
fn harbor_and_cameras() -> (Scene, [Camera; 3]) {
    let mut scene = common::bundled("harbor");
    scene.set_size([256, 192]).expect("size");
    let own = scene.camera;
    let low = Camera { position: DVec3::new(-6.0, 0.6, 12.0), target: DVec3::new(2.0, 0.4, -4.0), ..own };
    let high = Camera { position: DVec3::new(8.0, 7.0, 18.0), target: DVec3::new(-3.0, 0.0, -10.0), ..own };
    (scene, [own, low, high])
}

/// How many pixels are water in both analysis images, and how many texels
/// differ at all.
fn analysis_difference(a: &[[f32; 4]], b: &[[f32; 4]]) -> (usize, usize) {
    let water = |t: &[f32; 4]| t.iter().any(|c| *c != 0.0);
    let both = a.iter().zip(b).filter(|(x, y)| water(x) && water(y)).count();
    let differ = a.iter().zip(b).filter(|(x, y)| x != y).count();
    (both, differ)
}

#[test]
fn cameras_rendered_by_one_renderer_match_renderers_built_for_them() {
    let gpu = common::gpu();
    let (scene, cameras) = harbor_and_cameras();
    let options = RendererOptions { analysis: true, ..Default::default() };
    let mut shared = Renderer::new(&gpu, &scene, options.clone()).expect("renderer");
    for method in [Method::DBS, Method::MARCH] {
        for (i, camera) in cameras.iter().enumerate() {
            let frame = Frame::at(&scene, method, 1.25).with_camera(*camera);
            let (colour, analysis) = shot(&gpu, &mut shared, &frame);

            // A renderer built for a scene whose own camera is this one.
            let mut own_scene = scene.clone();
            own_scene.camera = *camera;
            let mut own = Renderer::new(&gpu, &own_scene, options.clone()).expect("renderer");
            let (own_colour, own_analysis) = shot(&gpu, &mut own, &Frame::at(&own_scene, method, 1.25));
            drop(own);

            let flip = flip_mean(&own_colour, &colour);
            let (water, differ) = analysis_difference(&own_analysis, &analysis);
            println!("{method} camera {i}: FLIP {flip:.6}, {water} water pixels, {differ} analysis texels differ");
            assert!(water > 1000, "{method} camera {i}: only {water} water pixels");
            assert!(flip <= 0.001, "{method} camera {i}: FLIP {flip} against a renderer built for the camera");
            assert_eq!(differ, 0, "{method} camera {i}: the analysis output differs");
        }
    }
    // The frames really differ from one another: the cameras are not the same view.
    let (a, _) = shot(&gpu, &mut shared, &Frame::at(&scene, Method::DBS, 1.25).with_camera(cameras[0]));
    let (b, _) = shot(&gpu, &mut shared, &Frame::at(&scene, Method::DBS, 1.25).with_camera(cameras[1]));
    assert!(flip_mean(&a, &b) > 0.05, "two viewpoints gave nearly the same picture");
    drop(shared);
    common::finish(&gpu);
}

#[test]
fn a_frame_camera_is_checked_like_the_scene_camera() {
    let gpu = common::gpu();
    let (scene, cameras) = harbor_and_cameras();
    let mut renderer = Renderer::new(&gpu, &scene, RendererOptions::default()).expect("renderer");
    let cases = [
        (Camera { position: DVec3::new(0.0, -1.0, 10.0), ..cameras[0] }, "on or under the water"),
        (Camera { position: DVec3::new(0.0, f64::NAN, 10.0), ..cameras[0] }, "NaN"),
        (Camera { fov_y: 80f64.to_radians(), ..cameras[0] }, "wider than"),
        (Camera { target: cameras[0].position, ..cameras[0] }, "no direction"),
    ];
    for (camera, expected) in cases {
        let frame = Frame::at(&scene, Method::DBS, 0.0).with_camera(camera);
        let message = renderer.render(&gpu, &frame).expect_err("a bad camera is refused").to_string();
        assert!(message.contains(expected), "{message}");
        assert!(message.contains("harbor.toml"), "{message}");
    }
    // The frame's own numbers and placement.
    let still = Frame::at(&scene, Method::DBS, 0.0);
    let mut singular: Vec<_> = scene.objects.iter().map(|o| o.transform).collect();
    singular[3] = glam::DMat4::from_scale(DVec3::new(1.0, 0.0, 1.0)) * singular[3];
    let far: Vec<_> =
        scene.objects.iter().map(|o| glam::DMat4::from_translation(DVec3::new(5e3, 0.0, 0.0)) * o.transform).collect();
    let mut nan_k = still.clone();
    nan_k.lookup.typical_k = f64::NAN;
    let mut no_distance = still.clone();
    no_distance.lookup.global_distance = 0.0;
    let frames = [
        (Frame { time: f32::INFINITY, ..still.clone() }, "time is inf"),
        (nan_k, "typical constant is NaN"),
        (no_distance, "must be positive"),
        (Frame { transforms: singular, ..still.clone() }, "not invertible"),
        (Frame { transforms: far, ..still.clone() }, "sky distance"),
    ];
    for (frame, expected) in frames {
        let message = renderer.render(&gpu, &frame).expect_err("a bad frame is refused").to_string();
        assert!(message.contains(expected) && message.contains("harbor.toml"), "{message}");
        assert_eq!(message.lines().count(), 1, "{message}");
    }
    let floor = renderer.render(&gpu, &still.clone().with_shading(waterline::method::Shading::Floor));
    assert!(floor.expect_err("no floor was built").to_string().contains("floor"));
    // The renderer still renders a good frame afterwards.
    renderer.render(&gpu, &still).expect("a good frame");
    drop(renderer);
    // And a renderer's widest field of view is checked when it is built.
    for fov in [f64::NAN, 0.0, 3.5] {
        let options = RendererOptions { max_fov_y: Some(fov), ..Default::default() };
        let message = Renderer::new(&gpu, &scene, options).err().expect("refused").to_string();
        assert!(message.contains("widest field of view"), "{message}");
    }
    common::finish(&gpu);
}

/// Two frames in flight: the second, submitted before the first is waited
/// for, shows what it shows alone. Each slot has its own uniforms.
#[test]
fn frames_in_flight_do_not_mix() {
    let gpu = common::gpu();
    let (scene, cameras) = harbor_and_cameras();
    let options = RendererOptions { analysis: true, ..Default::default() };
    let mut renderer = Renderer::new(&gpu, &scene, options.clone()).expect("renderer");
    let first = Frame::at(&scene, Method::MARCH, 0.25).with_camera(cameras[1]);
    let second = Frame::at(&scene, Method::DBS, 2.5).with_camera(cameras[2]);
    let (a, none) = renderer.submit(&gpu, &first).expect("submitted");
    assert!(none.is_none(), "nothing was in flight before");
    let (b, none) = renderer.submit(&gpu, &second).expect("submitted");
    assert!(none.is_none(), "two slots: the first is still in flight");
    let done = renderer.finish(&gpu).expect("finished");
    assert_eq!(
        done.iter().map(|s| (s.id, s.shading)).collect::<Vec<_>>(),
        [(a, waterline::method::Shading::Lookup(Method::MARCH)), (b, waterline::method::Shading::Lookup(Method::DBS))]
    );
    let colour = waterline::output::colour_image(&renderer.read_colour(&gpu).expect("colour"));
    let analysis = renderer.read_analysis(&gpu).expect("analysis").expect("asked for").texels;

    let mut alone = Renderer::new(&gpu, &scene, options).expect("renderer");
    let (own_colour, own_analysis) = shot(&gpu, &mut alone, &second);
    assert_eq!(flip_mean(&own_colour, &colour), 0.0);
    assert_eq!(analysis_difference(&own_analysis, &analysis).1, 0);
    // A third frame reuses the first's slot, and returns its stats.
    let (_, retired) = renderer.submit(&gpu, &first).expect("submitted");
    let (_, retired_too) = renderer.submit(&gpu, &second).expect("submitted");
    assert!(retired.is_none() && retired_too.is_none(), "finish emptied both slots");
    let (_, retired) = renderer.submit(&gpu, &first).expect("submitted");
    assert_eq!(retired.map(|s| s.shading), Some(waterline::method::Shading::Lookup(Method::MARCH)));
    renderer.finish(&gpu).expect("finished");
    drop((renderer, alone));
    common::finish(&gpu);
}

/// Objects a frame moves are drawn where it puts them, and transforms equal
/// to the scene's own are the scene's placement.
#[test]
fn moved_objects_move_in_every_pass() {
    let gpu = common::gpu();
    let (scene, _) = harbor_and_cameras();
    let mut renderer =
        Renderer::new(&gpu, &scene, RendererOptions { analysis: true, ..Default::default() }).expect("renderer");
    let still = Frame::at(&scene, Method::MARCH, 0.5);
    let (before, _) = shot(&gpu, &mut renderer, &still);
    // Every object 3 m to the side.
    let moved: Vec<_> =
        scene.objects.iter().map(|o| glam::DMat4::from_translation(DVec3::new(3.0, 0.0, 0.0)) * o.transform).collect();
    let (after, _) = shot(&gpu, &mut renderer, &Frame { transforms: moved.clone(), ..still.clone() });
    assert!(flip_mean(&before, &after) > 0.02, "moving the objects changed nothing");
    // The same placement given explicitly is the scene's own.
    let own: Vec<_> = scene.objects.iter().map(|o| o.transform).collect();
    let (again, _) = shot(&gpu, &mut renderer, &Frame { transforms: own, ..still.clone() });
    assert!(flip_mean(&before, &again) <= 0.001);
    // A wrong count of transforms is refused.
    let err = renderer.render(&gpu, &Frame { transforms: moved[1..].to_vec(), ..still }).expect_err("refused");
    assert!(err.to_string().contains("object transforms"), "{err}");
    drop(renderer);
    common::finish(&gpu);
}

/// A frame that moves the objects shows what a renderer built for a scene
/// that places them there shows: the march finds the moved objects through
/// the boxes around them (read from the frame's uniforms).
#[test]
fn moved_objects_are_marched_as_placed_objects_are() {
    let gpu = common::gpu();
    let (scene, _) = harbor_and_cameras();
    // The boat and two posts, as a game moves a few things: each gets a
    // box of its own. The scene's bounds, and so d_sky, stay the same.
    let offset = glam::DMat4::from_translation(DVec3::new(2.0, 0.0, -1.0));
    let movers = ["boat", "post-2", "post-5"];
    let moved: Vec<_> = scene
        .objects
        .iter()
        .map(|o| if movers.contains(&o.name.as_str()) { offset * o.transform } else { o.transform })
        .collect();
    let options = RendererOptions { analysis: true, ..Default::default() };
    let mut renderer = Renderer::new(&gpu, &scene, options.clone()).expect("renderer");
    let size = renderer.layout().reflection_size;
    let map = size.width.max(size.height) as f32;
    let frame = Frame { transforms: moved.clone(), ..Frame::at(&scene, Method::MARCH, 0.5) };
    let (colour, analysis) = shot(&gpu, &mut renderer, &frame);
    drop(renderer);

    let mut placed = scene.clone();
    let placements = waterline::frame::place_objects(&scene, &moved).expect("placed");
    for (o, p) in placed.objects.iter_mut().zip(placements) {
        o.transform = p.transform;
        o.bounds = p.bounds;
    }
    assert_eq!(placed.bounds(), scene.bounds(), "the same bounds, so the same d_sky");
    let mut own = Renderer::new(&gpu, &placed, options).expect("renderer");
    let (own_colour, own_analysis) = shot(&gpu, &mut own, &Frame::at(&placed, Method::MARCH, 0.5));
    drop(own);
    let flip = flip_mean(&own_colour, &colour);
    // Lookups more than a map pixel apart (uv in the analysis' xy).
    let far: usize = analysis
        .iter()
        .zip(&own_analysis)
        .filter(|(a, b)| ((a[0] - b[0]).abs().max((a[1] - b[1]).abs())) * map > 1.0)
        .count();
    let water = analysis.iter().filter(|t| t.iter().any(|c| *c != 0.0)).count();
    println!("moved against placed: FLIP {flip:.5}, {far} of {water} lookups more than a map pixel apart");
    // Not the same to the bit: the boxes around where the scene placed the
    // movers stay, empty now, and a march that passes one starts earlier,
    // so a few lookups may land elsewhere.
    assert!(flip <= 0.002, "FLIP {flip}");
    assert!((far as f64) < 0.005 * water as f64, "{far} of {water} lookups differ by more than a map pixel");
    common::finish(&gpu);
}
