//! Motion: the animation output is the still renderer frame by frame, the
//! water reaches the horizon from every camera of marina's path, and the
//! camera path behaves as the scene file says.

use crate::common;

use std::path::Path;

use glam::Vec4;
use waterline::animation::{self, AnimationOptions};
use waterline::frame::Frame;
use waterline::output::{self, Staged};
use waterline::renderer::{Renderer, RendererOptions};
use waterline::scene::Scene;
use waterline::views::Views;
use waterline::Method;
use waterline_lab::stats::flip_mean;

fn marina(size: [u32; 2]) -> Scene {
    let mut scene = common::bundled("marina");
    scene.set_size(size).expect("size");
    scene
}

#[test]
fn the_animation_is_the_still_renderer_frame_by_frame() {
    let gpu = common::gpu();
    let scene = marina([192, 108]);
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("motion-animation");
    let _ = std::fs::remove_dir_all(&dir);
    // Four frames, 2.5 s apart: the camera and the boat at four places.
    let options = AnimationOptions {
        methods: vec![Method::DBS],
        frames: 4,
        fps: 0.4,
        start: 0.5,
        scales: Default::default(),
        refraction: Default::default(),
        waves: Default::default(),
    };
    let mut staged = Staged::protecting(&scene.inputs());
    let mut reported = Vec::new();
    animation::render(&gpu, &scene, &options, &dir, &mut staged, &mut |done, total| reported.push((done, total)))
        .expect("the animation renders");
    assert!(!dir.join(animation::frame_name(0)).exists(), "a frame appeared before the run committed");
    staged.commit().expect("commit");
    assert_eq!(reported, [(1, 4), (2, 4), (3, 4), (4, 4)], "progress is reported frame by frame");

    let frames: Vec<image::RgbImage> = (0..options.frames)
        .map(|i| image::open(dir.join(animation::frame_name(i))).expect("a frame PNG").to_rgb8())
        .collect();
    // Each frame is a single render of its time.
    let mut renderer = Renderer::new(&gpu, &scene, RendererOptions::default()).expect("renderer");
    for (i, frame) in frames.iter().enumerate() {
        let time = animation::frame_time(&options, i);
        renderer.render(&gpu, &Frame::at(&scene, Method::DBS, time as f32)).expect("frame");
        let still = output::colour_image(&renderer.read_colour(&gpu).expect("colour"));
        let flip = flip_mean(&still, frame);
        println!("frame {i} (t = {time} s): FLIP mean {flip:.5} against a single render");
        assert!(flip <= 0.005, "frame {i} differs from a single render of t = {time} s: FLIP mean {flip:.5}");
    }
    // And the frames along the path differ from each other.
    for i in 0..frames.len() {
        for j in i + 1..frames.len() {
            let difference = common::mean_abs_difference(&frames[i], &frames[j]);
            assert!(difference > 2.0, "frames {i} and {j} are nearly the same ({difference:.2} of 255)");
        }
    }
    // The animated PNG holds the same frames, to play forever at the rate.
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(dir.join(animation::ANIMATION_NAME)).expect("the APNG"),
    ));
    let mut reader = decoder.read_info().expect("a PNG");
    let control = reader.info().animation_control.expect("an animated PNG");
    assert_eq!((control.num_frames, control.num_plays), (4, 0));
    let mut buffer = vec![0; reader.output_buffer_size().expect("size")];
    for (i, frame) in frames.iter().enumerate() {
        let info = reader.next_frame(&mut buffer).expect("an APNG frame");
        assert_eq!((info.width, info.height), frame.dimensions());
        assert_eq!(&buffer[..info.buffer_size()], frame.as_raw().as_slice(), "APNG frame {i} is not frame-{i:04}.png");
        let control = reader.info().frame_control.expect("frame control");
        assert_eq!((control.delay_num, control.delay_den), (2500, 1000), "2.5 s a frame");
    }
    drop(renderer);
    common::finish(&gpu);
}

#[test]
fn the_water_covers_the_view_below_the_horizon_at_every_frame_of_marinas_path() {
    let gpu = common::gpu();
    // marina's camera path over its water and sea floor alone: nothing above
    // the water stands in front of it.
    let mut scene = marina([160, 90]);
    let h = scene.water.height;
    scene.objects.retain(|o| o.bounds.max.y < h);
    assert!(!scene.objects.is_empty(), "the sea floor stays");
    let mut renderer =
        Renderer::new(&gpu, &scene, RendererOptions { analysis: true, ..Default::default() }).expect("renderer");
    let (start, end) = scene.time_span().expect("marina moves");
    let frames = 25;
    let mut lowest = f64::INFINITY;
    for i in 0..frames {
        let time = start + (end - start) * i as f64 / (frames - 1) as f64;
        let frame = Frame::at(&scene, Method::DBS, time as f32);
        lowest = lowest.min(frame.camera.position.y - h);
        renderer.render(&gpu, &frame).expect("frame");
        let analysis = renderer.read_analysis(&gpu).expect("analysis").expect("asked for");
        let views = renderer.views();
        let (width, height) = (views.output_size.width, views.output_size.height);
        let inverse = views.view_proj.inverse();
        let mut missing = 0;
        let mut beyond_horizon = 0;
        for y in 0..height {
            for x in 0..width {
                let ndc = glam::Vec2::new(
                    (x as f32 + 0.5) / width as f32 * 2.0 - 1.0,
                    (y as f32 + 0.5) / height as f32 * 2.0 - 1.0,
                );
                let near = inverse * Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
                let dir = (near.truncate() / near.w).normalize();
                let water = analysis.at(x, y).iter().any(|c| *c != 0.0);
                // Within a thousandth of a radian of the horizon a pixel may go either way.
                if dir.y < -1e-3 && !water {
                    missing += 1;
                }
                if dir.y > 1e-3 && water {
                    beyond_horizon += 1;
                }
            }
        }
        assert_eq!(missing, 0, "t = {time:.2} s: {missing} pixels below the horizon show no water");
        assert_eq!(beyond_horizon, 0, "t = {time:.2} s: {beyond_horizon} pixels above the horizon show water");
        assert!(water_rows_agree(views), "t = {time:.2} s");
    }
    assert!(lowest < 1.0, "the path comes low over the water ({lowest:.2} m at the lowest frame)");
    drop(renderer);
    common::finish(&gpu);
}

/// The horizon row the projected grid is given lies where eye rays turn level.
fn water_rows_agree(views: &Views) -> bool {
    let Some([_, last]) = views.water_rows() else { return false };
    if last.abs() >= 1.0 {
        return true;
    }
    let inverse = views.view_proj.as_dmat4().inverse();
    let q = inverse * glam::DVec4::new(0.3, last as f64, 1.0, 1.0);
    (q.truncate() / q.w).normalize().y.abs() < 1e-5
}

#[test]
fn the_scene_file_path_is_what_frames_show() {
    let scene = marina([64, 36]);
    let path = scene.camera_path.as_ref().expect("marina's camera path");
    // At its keyframes, the camera is where the file puts it.
    for key in &path.keys {
        let camera = scene.camera_at(key.time);
        assert!((camera.position - key.position).length() < 1e-9 && (camera.target - key.target).length() < 1e-9);
    }
    // Held before the start and after the end.
    let (start, end) = path.span();
    assert_eq!(scene.camera_at(start - 5.0), scene.camera_at(start));
    assert_eq!(scene.camera_at(end + 5.0), scene.camera_at(end));
    // The boat moves, and only the boat: every other object's transform is its own.
    let (a, b) = (scene.transforms_at(1.0), scene.transforms_at(6.0));
    for (i, object) in scene.objects.iter().enumerate() {
        if object.path.is_some() {
            assert_ne!(a[i], b[i], "{} does not move", object.name);
        } else {
            assert_eq!((a[i], b[i]), (object.transform, object.transform), "{} moved", object.name);
        }
    }
    // The sky distance is from the bounds over the whole path: they hold every
    // sampled camera's foot on the water and the boat wherever it goes.
    let bounds = scene.bounds();
    for i in 0..=100 {
        let t = start + (end - start) * i as f64 / 100.0;
        let c = scene.camera_at(t).position;
        assert!(c.x >= bounds.min.x && c.x <= bounds.max.x && c.z >= bounds.min.z && c.z <= bounds.max.z, "t = {t}");
    }
}

#[test]
fn a_dip_between_keyframes_is_refused_where_it_is_sampled() {
    let text = std::fs::read_to_string(common::repo().join("tests/data/bad/path_dip.toml")).expect("path_dip.toml");
    // The camera's four keyframes (the file's first positions) are all above the water...
    let keys: Vec<f64> = text
        .lines()
        .filter(|l| l.starts_with("position = "))
        .take(4)
        .map(|l| l.split(',').nth(1).expect("y").trim().parse::<f64>().expect("a number"))
        .collect();
    assert!(keys.len() == 4 && keys.iter().all(|&y| y > 0.1), "{keys:?}");
    // ...the spline between them is not: the same file with the water lowered
    // a metre loads, and its path dips below y = 0 between keyframes 1 and 2.
    let lowered = text.replace("[water]\nheight = 0.0", "[water]\nheight = -1.0");
    let scene = Scene::from_toml(&common::repo().join("tests/data/bad/path_dip.toml"), &lowered).expect("loads");
    let path = scene.camera_path.as_ref().expect("a path");
    let lowest = (0..=1000).map(|i| path.at(1.0 + i as f64 / 1000.0).position.y).fold(f64::INFINITY, f64::min);
    assert!(lowest < 0.0, "the path between keyframes 1 and 2 stays at {lowest} m or above");
    let message =
        Scene::from_toml(&common::repo().join("tests/data/bad/path_dip.toml"), &text).expect_err("refused").to_string();
    assert!(message.contains("camera.path[1].time = 1 .. camera.path[2].time = 2"), "{message}");
}
