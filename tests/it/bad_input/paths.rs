//! Camera and object paths, through the animation output (`--frames`):
//! each bad path is refused before any frame is written, and the output
//! folder is not made; bad animation arguments; a device lost mid-animation.

use super::*;

/// `waterline render --scene tests/data/bad/<file> --frames 3 --fps 2 --out <fresh dir>/anim`.
fn animate_scene(test: &str, file: &str) -> Run {
    let scene = format!("tests/data/bad/{file}");
    render_with(test, "anim", &["--scene", &scene, "--frames", "3", "--fps", "2"], |_| {})
}

#[test]
fn a_path_that_dips_under_the_water_between_keyframes_is_refused() {
    let run = animate_scene("path_dip", "path_dip.toml");
    // Every keyframe is above the water; the spline between 1 and 2 is not.
    let line = assert_error(
        &run,
        &["path_dip.toml", "line 12", "camera.path[1].time = 1 .. camera.path[2].time = 2", "under the water"],
    );
    assert!(line.contains("at t = 1."), "the error gives the sampled time: {line}");
}

#[test]
fn camera_keyframes_out_of_order_are_refused() {
    let run = animate_scene("path_order", "path_order.toml");
    assert_error(&run, &["path_order.toml", "camera.path[2].time = 1.5 is not after camera.path[1].time = 2"]);
}

#[test]
fn a_keyframe_wider_than_the_reflection_map_can_cover_is_refused() {
    let run = animate_scene("path_fov", "path_fov.toml");
    assert_error(
        &run,
        &[
            "path_fov.toml",
            "camera.path[0].time = 0 .. camera.path[1].time = 2 widens to camera.path[1].fov_y_degrees = 140.0",
            "beyond the 80 deg",
        ],
    );
}

#[test]
fn a_nan_in_a_camera_keyframe_is_refused() {
    let run = animate_scene("path_nan", "path_nan.toml");
    assert_error(&run, &["path_nan.toml", "line 14", "camera.path[1].target", "not a finite number"]);
}

#[test]
fn object_keyframes_out_of_order_are_refused() {
    let run = animate_scene("object_path_order", "object_path_order.toml");
    assert_error(
        &run,
        &["object_path_order.toml", "objects[0] ('boat').path[1].time = 0 is not after", "must increase"],
    );
}

#[test]
fn bad_animation_arguments_are_refused_before_anything_is_written() {
    for (test, args, fragment) in [
        ("frames_zero", ["--frames", "0", "--fps", "30"], "--frames 0"),
        ("fps_zero", ["--frames", "3", "--fps", "0"], "--fps 0"),
        ("fps_nan", ["--frames", "3", "--fps", "NaN"], "--fps NaN"),
    ] {
        let run = render_with(test, "anim", &[&["--scene", VALID][..], &args[..]].concat(), |_| {});
        assert_error(&run, &[fragment]);
    }
    // A .png --out is a file, not the folder an animation needs.
    let run = render_with("frames_into_png", "anim.png", &["--scene", VALID, "--frames", "2"], |_| {});
    assert_error(&run, &["anim.png", "folder"]);
    // Three methods cannot stand side by side.
    let run = render("compare_three", &["--scene", VALID, "--compare", "typical,dbs,dbp"]);
    assert_error(&run, &["--compare takes two methods"]);
}

/// The device lost partway through an animation: one line, status 3, and
/// neither the frames written so far nor the animated PNG are left.
#[test]
fn a_device_lost_mid_animation_leaves_nothing() {
    let run = render_with("device_lost_mid_animation", "anim", &["--scene", VALID, "--frames", "6"], |command| {
        // A frame makes two submissions or so: this falls in the middle of the run.
        command.env("WATERLINE_FAULT", "device-lost-after:12");
    });
    // Progress lines come before it; the error is the last line.
    assert_no_panic_no_output(&run);
    let context = run.context();
    assert_eq!(run.output.status.code(), Some(3), "wrong exit code\n{context}");
    let stderr = run.stderr();
    let last = stderr.lines().rev().find(|l| !l.trim().is_empty()).unwrap_or("");
    assert!(last.starts_with("waterline: error:") && last.contains("device lost"), "{context}");
    assert!(stderr.contains("waterline: frame 1/6"), "the run was not under way when the device went\n{context}");
}
