//! The window (`waterline view`) under Xvfb on lavapipe, validation on:
//! scripted runs exit cleanly, what the window shows is the headless
//! renderer's picture, a resize keeps it running, and keys do what they say.
//! Each test runs the built binary under `xvfb-run` (scripts/setup.sh
//! installs it).

use crate::common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use waterline::frame::Frame;
use waterline::output::colour_image;
use waterline::renderer::{Renderer, RendererOptions};
use waterline::Method;
use waterline_lab::stats::flip_mean;
use waterline_view::SCRIPTED_FRAME_SECONDS;

fn dir(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("window").join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a test folder");
    dir
}

/// `xvfb-run -a` picks a free display number racily: one server at a time.
static ONE_SERVER_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// `waterline view ARGS --validate` under a fresh Xvfb server.
fn view(args: &[&str]) -> Output {
    let _alone = ONE_SERVER_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let xvfb = Path::new("/usr/bin/xvfb-run");
    assert!(xvfb.exists(), "xvfb-run is missing: run scripts/setup.sh (it installs xvfb)");
    Command::new(xvfb)
        .args(["-a", "-s", "-screen 0 1280x1024x24", env!("CARGO_BIN_EXE_waterline"), "view", "--validate"])
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run waterline view under xvfb-run")
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

fn assert_clean(output: &Output) -> String {
    let text = stderr(output);
    assert_eq!(output.status.code(), Some(0), "view failed:\n{text}");
    assert!(!text.contains("validation error"), "validation errors:\n{text}");
    assert!(text.contains("waterline: viewed "), "no closing line:\n{text}");
    text
}

/// The headless picture of `scene` at `time` with `method`, from `camera`
/// or, without one, from where its path has the camera.
fn headless(
    scene_name: &str,
    size: [u32; 2],
    method: Method,
    time: f64,
    camera: Option<waterline::scene::Camera>,
) -> image::RgbImage {
    let gpu = common::gpu();
    let mut scene = common::bundled(scene_name);
    scene.set_size(size).expect("size");
    let mut renderer = Renderer::new(&gpu, &scene, RendererOptions::default()).expect("renderer");
    let mut frame = Frame::at(&scene, method, time as f32);
    if let Some(camera) = camera {
        frame.camera = camera;
    }
    renderer.render(&gpu, &frame).expect("frame");
    let image = colour_image(&renderer.read_colour(&gpu).expect("colour"));
    drop(renderer);
    common::finish(&gpu);
    image
}

#[test]
fn thirty_frames_of_harbor_and_of_marina_exit_cleanly() {
    for scene in ["harbor", "marina"] {
        let path = format!("assets/scenes/{scene}.toml");
        let output = view(&["--scene", &path, "--frames", "30", "--size", "256x144"]);
        let text = assert_clean(&output);
        assert!(text.contains("viewed 30 frames"), "{scene}:\n{text}");
    }
}

/// Frame 12 of marina as the window shows it (read back from the swapchain
/// image) against the headless renderer at the same time, where the path
/// has the camera and the boat.
#[test]
fn the_window_shows_the_headless_picture() {
    let out = dir("screenshot");
    let shot = out.join("frame-12.png");
    let output = view(&[
        "--scene",
        "assets/scenes/marina.toml",
        "--frames",
        "14",
        "--size",
        "256x144",
        "--screenshot-at",
        "12",
        shot.to_str().expect("a UTF-8 path"),
    ]);
    assert_clean(&output);
    let shown = image::open(&shot).expect("the screenshot").to_rgb8();
    assert_eq!(shown.dimensions(), (256, 144));
    let time = 12.0 * SCRIPTED_FRAME_SECONDS;
    let expected = headless("marina", [256, 144], Method::DBS, time, None);
    let flip = flip_mean(&expected, &shown);
    println!("window frame 12 against headless render at t = {time:.4} s: FLIP mean {flip:.5}");
    assert!(flip <= 0.01, "FLIP mean {flip:.5} between the window and the headless render");
}

/// A resize the script asks for mid-run: the swapchain and the targets are
/// rebuilt, the run goes on validation-clean, and later frames have the new size.
#[test]
fn a_resize_during_the_run_keeps_it_running() {
    let out = dir("resize");
    let script = out.join("script.txt");
    std::fs::write(&script, "5 resize 200x120\n").expect("a script");
    let shot = out.join("after.png");
    let output = view(&[
        "--scene",
        "assets/scenes/harbor.toml",
        "--frames",
        "20",
        "--size",
        "256x144",
        "--script",
        script.to_str().expect("UTF-8"),
        "--screenshot-at",
        "18",
        shot.to_str().expect("UTF-8"),
    ]);
    let text = assert_clean(&output);
    assert!(text.contains("resized to 200x120"), "no resize:\n{text}");
    assert_eq!(image::open(&shot).expect("the screenshot").to_rgb8().dimensions(), (200, 120));
}

/// Keys through the script, as the window's own key events go: Tab moves to
/// the next method, P pauses the path and W then flies forward, and C shows
/// typical and DBS side by side, each half its own method's frame.
#[test]
fn keys_switch_methods_fly_and_compare() {
    let out = dir("keys");
    let script = out.join("script.txt");
    std::fs::write(&script, "2 key Tab\n3 key KeyP\n4 key KeyW down\n10 key KeyW up\n11 key KeyC\n").expect("a script");
    let shot = out.join("compare.png");
    let output = view(&[
        "--scene",
        "assets/scenes/marina.toml",
        "--frames",
        "14",
        "--size",
        "256x144",
        "--script",
        script.to_str().expect("UTF-8"),
        "--screenshot-at",
        "12",
        shot.to_str().expect("UTF-8"),
    ]);
    let text = assert_clean(&output);
    assert!(text.contains("method dbs -> dbp"), "Tab did not switch the method:\n{text}");
    assert!(text.contains("camera path paused"), "P did not pause the path:\n{text}");
    assert!(text.contains("comparing typical | dbs"), "C did not compare:\n{text}");
    // Paused at frame 3 (t = 3/60 s on the path), then 6 frames of W at 4 m/s.
    let paused = common::bundled("marina").camera_at(3.0 * SCRIPTED_FRAME_SECONDS);
    let last = text.lines().find(|l| l.contains("waterline: viewed")).expect("the closing line");
    let at = last.rsplit_once(" at (").expect("a position").1.trim_end_matches(')');
    let position: Vec<f64> = at.split(", ").map(|v| v.parse().expect("a number")).collect();
    let moved = (glam::DVec3::new(position[0], position[1], position[2]) - paused.position).length();
    let expected = 6.0 * SCRIPTED_FRAME_SECONDS * waterline_view::fly::SPEED;
    assert!((moved - expected).abs() < 0.01, "W flew {moved:.3} m, not {expected:.3} m:\n{text}");
    // The comparison: the left half is typical's frame, the right half DBS's,
    // of the camera where W left it at the scene time of frame 12.
    let shown = image::open(&shot).expect("the screenshot").to_rgb8();
    assert_eq!(shown.dimensions(), (256, 144));
    let time = 12.0 * SCRIPTED_FRAME_SECONDS;
    let mut camera = paused;
    let forward = (camera.target - camera.position).normalize();
    let heading = glam::DVec3::new(forward.x, 0.0, forward.z).normalize();
    camera.position += heading * expected;
    camera.target = camera.position + forward;
    let halves: Vec<image::RgbImage> = [Method::TYPICAL, Method::DBS]
        .into_iter()
        .map(|method| headless("marina", [256, 144], method, time, Some(camera)))
        .collect();
    let expected_image = image::RgbImage::from_fn(256, 144, |x, y| *halves[usize::from(x >= 128)].get_pixel(x, y));
    let flip = flip_mean(&expected_image, &shown);
    println!("side by side against typical | DBS rendered headless: FLIP mean {flip:.5}");
    assert!(flip <= 0.01, "the comparison differs from typical | DBS: FLIP mean {flip:.5}");
}

/// Without a display, or with a bad script or screenshot frame, `view`
/// fails with one line and its status, and writes nothing.
#[test]
fn view_refuses_what_it_cannot_do() {
    let out = dir("refusals");
    let script = out.join("bad-script.txt");
    std::fs::write(&script, "1 key Tab\n2 key NoSuchKey\n").expect("a script");
    let shot = out.join("shot.png");
    let run = |args: &[&str], display: bool| {
        let mut command = Command::new(env!("CARGO_BIN_EXE_waterline"));
        command.arg("view").args(args).current_dir(env!("CARGO_MANIFEST_DIR"));
        if !display {
            command.env_remove("DISPLAY").env_remove("WAYLAND_DISPLAY");
        }
        command.output().expect("run waterline view")
    };
    let harbor = "assets/scenes/harbor.toml";
    let cases: [(&[&str], bool, i32, &str); 3] = [
        (
            &["--scene", harbor, "--frames", "2", "--screenshot-at", "1", shot.to_str().unwrap()],
            false,
            3,
            "cannot open a window",
        ),
        (
            &["--scene", harbor, "--frames", "2", "--script", script.to_str().unwrap()],
            false,
            1,
            "bad-script.txt: line 2: unknown key",
        ),
        (
            &["--scene", harbor, "--frames", "3", "--screenshot-at", "5", shot.to_str().unwrap()],
            false,
            1,
            "--screenshot-at 5",
        ),
    ];
    for (args, display, code, fragment) in cases {
        let output = run(args, display);
        let text = stderr(&output);
        assert_eq!(output.status.code(), Some(code), "{args:?}:\n{text}");
        let last = text.lines().rev().find(|l| !l.trim().is_empty()).unwrap_or("");
        assert!(last.starts_with("waterline: error:") && last.contains(fragment), "{args:?}: {last}");
        assert!(!shot.exists(), "{args:?} wrote a screenshot");
    }
}
