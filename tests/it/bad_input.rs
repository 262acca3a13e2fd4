//! Bad input gets one clear line on stderr that names the file (and for TOML
//! the line) and what is wrong, a non-zero exit code, no panic, and no PNG.
//!
//! Each test runs the built binary on one bad input: a scene or model under
//! `tests/data/bad/` (each differs from `tests/data/bad/valid.toml` in the one
//! place its first line names), a bad command-line value, or a machine
//! without a Vulkan driver. Errors the binary reports itself must be its last
//! stderr line, `waterline: error: <message>`, with exit code 1; clap's own
//! usage errors (exit code 2) only have to be non-zero, not a panic, and name
//! the bad value.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod gltf;
mod outputs;
mod paths;
mod scales;
mod tradeoff;

const VALID: &str = "tests/data/bad/valid.toml";

/// One run of `waterline render ... --out <fresh dir>/<out_file>`.
struct Run {
    dir: PathBuf,
    out: PathBuf,
    output: Output,
}

impl Run {
    fn stderr(&self) -> String {
        String::from_utf8_lossy(&self.output.stderr).into_owned()
    }

    /// What a failed assertion prints: the exit code and the whole stderr.
    fn context(&self) -> String {
        format!("exit code {:?}\n--- stderr ---\n{}--- end ---", self.output.status.code(), self.stderr())
    }
}

/// An empty directory of its own for each test, under the target's tmp dir.
fn fresh_dir(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("bad_input").join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    dir
}

/// Runs `waterline render <args> --out <fresh dir>/<out_file>` from the
/// crate root (so the relative paths in `args` resolve), after `setup` has
/// had a chance to change the command's environment.
fn render_with(test: &str, out_file: &str, args: &[&str], setup: impl FnOnce(&mut Command)) -> Run {
    let dir = fresh_dir(test);
    let out = dir.join(out_file);
    let mut command = Command::new(env!("CARGO_BIN_EXE_waterline"));
    command.current_dir(env!("CARGO_MANIFEST_DIR")).arg("render").args(args).arg("--out").arg(&out);
    setup(&mut command);
    let output = command.output().unwrap_or_else(|e| panic!("cannot run waterline: {e}"));
    Run { dir, out, output }
}

fn render(test: &str, args: &[&str]) -> Run {
    render_with(test, "out.png", args, |_| {})
}

/// Renders the scene file `tests/data/bad/<file>`.
fn render_scene(test: &str, file: &str) -> Run {
    let scene = format!("tests/data/bad/{file}");
    render(test, &["--scene", &scene])
}

/// No panic, and nothing written: neither the `--out` file, nor any PNG or
/// partial PNG in the output directory.
fn assert_no_panic_no_output(run: &Run) {
    let context = run.context();
    assert!(!run.stderr().contains("panicked"), "the binary panicked\n{context}");
    assert_ne!(run.output.status.code(), Some(101), "exit code 101 (a panic)\n{context}");
    assert!(run.output.status.code().is_some(), "killed by a signal\n{context}");
    assert!(!run.out.exists(), "{} was written\n{context}", run.out.display());
    let left: Vec<String> = std::fs::read_dir(&run.dir)
        .unwrap_or_else(|e| panic!("{}: {e}", run.dir.display()))
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".png") || n.ends_with(".partial"))
        .collect();
    assert!(left.is_empty(), "files left in {}: {left:?}\n{context}", run.dir.display());
}

/// An error the binary reports itself: exit code 1, and the last non-empty
/// stderr line (its only `waterline:` line) is `waterline: error: ...`
/// holding every fragment. Returns that line.
fn assert_error(run: &Run, fragments: &[&str]) -> String {
    assert_error_status(run, 1, fragments)
}

/// As `assert_error`, with exit status `code` (docs/commands.md, "Exit status").
fn assert_error_status(run: &Run, code: i32, fragments: &[&str]) -> String {
    assert_no_panic_no_output(run);
    let context = run.context();
    assert_eq!(run.output.status.code(), Some(code), "wrong exit code\n{context}");
    let stderr = run.stderr();
    let last = stderr.lines().rev().find(|l| !l.trim().is_empty()).unwrap_or("").to_string();
    assert!(last.starts_with("waterline: error:"), "the last stderr line is not `waterline: error: ...`\n{context}");
    let own_lines = stderr.lines().filter(|l| l.starts_with("waterline:")).count();
    assert_eq!(own_lines, 1, "more than one `waterline:` line\n{context}");
    for fragment in fragments {
        assert!(last.contains(fragment), "the error line lacks {fragment:?}\n{context}");
    }
    last
}

/// A command-line usage error clap reports itself: non-zero (clap uses 2),
/// no panic, nothing written, and stderr names every fragment.
fn assert_usage_error(run: &Run, fragments: &[&str]) {
    assert_no_panic_no_output(run);
    let context = run.context();
    assert!(!run.output.status.success(), "the command succeeded\n{context}");
    let stderr = run.stderr();
    for fragment in fragments {
        assert!(stderr.contains(fragment), "stderr lacks {fragment:?}\n{context}");
    }
}

// ---------------------------------------------------------------------------
// The control: the base the bad scenes differ from renders.

#[test]
fn control_valid_scene_renders() {
    let run = render("control_valid_scene_renders", &["--scene", VALID, "--size", "64x48"]);
    assert!(run.output.status.success(), "valid.toml failed\n{}", run.context());
    assert!(run.out.is_file(), "{} not written\n{}", run.out.display(), run.context());
}

// ---------------------------------------------------------------------------
// 1. The scene file.

#[test]
fn missing_scene_file() {
    let run = render_scene("missing_scene_file", "does-not-exist.toml");
    let line = assert_error(&run, &["tests/data/bad/does-not-exist.toml"]);
    let lower = line.to_lowercase();
    assert!(
        lower.contains("no such file") || lower.contains("not found"),
        "the error does not say the file is missing\n{}",
        run.context()
    );
}

// 2.-4. TOML the parser or the schema rejects: the message has the line.

#[test]
fn malformed_toml_names_the_line() {
    let run = render_scene("malformed_toml_names_the_line", "malformed_toml.toml");
    assert_error(&run, &["malformed_toml.toml", "line 8"]);
}

#[test]
fn unknown_key_names_the_key_and_line() {
    let run = render_scene("unknown_key_names_the_key_and_line", "unknown_key.toml");
    assert_error(&run, &["unknown_key.toml", "line 7", "fov", "unknown field"]);
}

#[test]
fn wrong_type_names_the_line() {
    let run = render_scene("wrong_type_names_the_line", "wrong_type.toml");
    assert_error(&run, &["wrong_type.toml", "line 6", "invalid type"]);
}

// 5.-7. The models an object names.

#[test]
fn missing_model_names_the_obj() {
    let run = render_scene("missing_model_names_the_obj", "missing_model.toml");
    assert_error(&run, &["no-such-model.obj", "not found"]);
}

#[test]
fn malformed_obj_names_the_obj() {
    let run = render_scene("malformed_obj_names_the_obj", "malformed_obj.toml");
    assert_error(&run, &["malformed_face.obj", "malformed"]);
}

#[test]
fn nan_in_obj_is_non_finite() {
    let run = render_scene("nan_in_obj_is_non_finite", "nan_obj.toml");
    assert_error(&run, &["nan_vertex.obj", "non-finite"]);
}

#[test]
fn inf_in_obj_is_non_finite() {
    let run = render_scene("inf_in_obj_is_non_finite", "inf_obj.toml");
    assert_error(&run, &["inf_vertex.obj", "non-finite"]);
}

// 8. NaN and infinities in the scene (TOML has `nan` and `inf` floats).

#[test]
fn nan_camera_position_is_not_finite() {
    let run = render_scene("nan_camera_position_is_not_finite", "nan_camera.toml");
    assert_error(&run, &["nan_camera.toml", "camera.position", "not a finite number"]);
}

#[test]
fn inf_camera_position_is_not_finite() {
    let run = render_scene("inf_camera_position_is_not_finite", "inf_camera.toml");
    assert_error(&run, &["inf_camera.toml", "camera.position", "not a finite number"]);
}

#[test]
fn inf_water_density_is_not_finite() {
    let run = render_scene("inf_water_density_is_not_finite", "inf_density.toml");
    assert_error(&run, &["inf_density.toml", "line 22", "water.density", "not a finite number"]);
}

// 9. The camera must be above the water.

#[test]
fn camera_on_the_water() {
    let run = render_scene("camera_on_the_water", "camera_on_water.toml");
    assert_error(&run, &["camera_on_water.toml", "on or under the water"]);
}

#[test]
fn camera_under_the_water() {
    let run = render_scene("camera_under_the_water", "camera_under_water.toml");
    assert_error(&run, &["camera_under_water.toml", "on or under the water"]);
}

#[test]
fn camera_under_the_displaced_crests() {
    let run = render_scene("camera_under_the_displaced_crests", "camera_under_crest.toml");
    assert_error(&run, &["camera_under_crest.toml", "under the displaced waves' highest crest", "y = 0.06"]);
}

// 9b. Displaced water.

#[test]
fn unknown_displacement() {
    let run = render_scene("unknown_displacement", "unknown_displacement.toml");
    assert_error(&run, &["unknown_displacement.toml", "line 25", "water.displacement", "\"fft\"", "gerstner"]);
}

#[test]
fn choppiness_of_flat_water() {
    let run = render_scene("choppiness_of_flat_water", "choppiness_flat.toml");
    assert_error(&run, &["choppiness_flat.toml", "line 25", "water.choppiness", "only displaced water"]);
}

#[test]
fn choppiness_above_one() {
    let run = render_scene("choppiness_above_one", "choppiness_range.toml");
    assert_error(&run, &["choppiness_range.toml", "line 26", "water.choppiness = 1.5", "outside 0..1"]);
}

#[test]
fn gerstner_waves_that_fold() {
    let run = render_scene("gerstner_waves_that_fold", "gerstner_folds.toml");
    assert_error(&run, &["gerstner_folds.toml", "water.choppiness", "folds over itself"]);
}

#[test]
fn tone_mapping_unknown() {
    let run = render_scene("tone_mapping_unknown", "tone_mapping_unknown.toml");
    assert_error(&run, &["tone_mapping_unknown.toml", "line 19", "picture.tone_mapping = \"filmic\"", "\"aces\""]);
}

#[test]
fn exposure_out_of_range() {
    let run = render_scene("exposure_out_of_range", "exposure_range.toml");
    assert_error(&run, &["exposure_range.toml", "line 18", "picture.exposure = 64", "outside -30..30"]);
}

#[test]
fn wind_speed_negative() {
    let run = render_scene("wind_speed_negative", "wind_negative.toml");
    assert_error(&run, &["wind_negative.toml", "line 25", "water.wind_speed = -3", "outside 0..30"]);
}

// 10. Output sizes.

#[test]
fn size_option_zero_width() {
    let run = render("size_option_zero_width", &["--scene", VALID, "--size", "0x768"]);
    assert_error(&run, &["--size", "0x768", "outside"]);
}

#[test]
fn size_option_absurd() {
    let run = render("size_option_absurd", &["--scene", VALID, "--size", "100000x100000"]);
    assert_error(&run, &["--size", "100000x100000", "outside"]);
}

#[test]
fn size_option_malformed() {
    let run = render("size_option_malformed", &["--scene", VALID, "--size", "abc"]);
    assert_usage_error(&run, &["--size", "abc"]);
}

#[test]
fn size_zero_in_scene_file() {
    let run = render_scene("size_zero_in_scene_file", "zero_size.toml");
    assert_error(&run, &["zero_size.toml", "camera.size", "outside"]);
}

// 11. Impossible parameters.

#[test]
fn negative_water_density() {
    let run = render_scene("negative_water_density", "negative_density.toml");
    assert_error(&run, &["negative_density.toml", "line 22", "water.density", "negative"]);
}

#[test]
fn ior_below_one() {
    let run = render_scene("ior_below_one", "low_ior.toml");
    assert_error(&run, &["low_ior.toml", "line 23", "water.ior", "0.5"]);
}

#[test]
fn zero_field_of_view() {
    let run = render_scene("zero_field_of_view", "zero_fov.toml");
    assert_error(&run, &["zero_fov.toml", "line 5", "camera.fov_y_degrees"]);
}

#[test]
fn time_nan() {
    let run = render("time_nan", &["--scene", VALID, "--size", "64x48", "--time", "nan"]);
    assert_error(&run, &["--time", "not a finite number"]);
}

#[test]
fn time_inf() {
    let run = render("time_inf", &["--scene", VALID, "--size", "64x48", "--time=-inf"]);
    assert_error(&run, &["--time", "not a finite number"]);
}

#[test]
fn unknown_method() {
    let run = render("unknown_method", &["--scene", VALID, "--size", "64x48", "--method", "foo"]);
    assert_usage_error(&run, &["--method", "foo"]);
}

/// `--refraction` with a lookup that does not exist: a usage error naming
/// it and the ones there are.
#[test]
fn unknown_refraction() {
    let run = render("unknown_refraction", &["--scene", VALID, "--size", "64x48", "--refraction", "foo"]);
    assert_usage_error(&run, &["--refraction", "foo", "snell"]);
}

/// `--waves` with a wave filter that does not exist: a usage error naming
/// the option, the value and the filters there are.
#[test]
fn unknown_wave_filter() {
    let run = render("unknown_wave_filter", &["--scene", VALID, "--size", "64x48", "--waves", "foo"]);
    assert_usage_error(&run, &["--waves", "foo", "lean-aniso"]);
}

// 12. No Vulkan driver at all: the loader finds no ICD.

#[test]
fn no_vulkan_device() {
    let run = render_with(
        "no_vulkan_device",
        "out.png",
        &["--scene", "assets/scenes/harbor.toml", "--size", "64x48"],
        |command| {
            command
                .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
                .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
                .env_remove("WATERLINE_VALIDATE");
        },
    );
    assert_error_status(&run, 3, &["no Vulkan device"]);
}

// 13. The output must be a PNG.

#[test]
fn out_not_png() {
    let run = render_with("out_not_png", "out.txt", &["--scene", VALID, "--size", "64x48"], |_| {});
    assert_error(&run, &["--out", "out.txt", ".png"]);
}

#[test]
fn out_without_extension() {
    let run = render_with("out_without_extension", "out", &["--scene", VALID, "--size", "64x48"], |_| {});
    assert_error(&run, &["--out", ".png"]);
}

#[test]
fn a_field_of_view_the_reflection_map_cannot_cover() {
    let run = render_scene("wide_field_of_view", "wide_fov.toml");
    assert_error(&run, &["wide_fov.toml", "deviation", "field of view"]);
}

#[test]
fn finite_coordinates_beyond_f32s_range() {
    let run = render_scene("huge_scale", "huge_scale.toml");
    assert_error(&run, &["huge_scale.toml", "beyond the"]);
}

// 14. Hostile input: nothing read without bound, one line per error.

#[test]
fn a_scene_path_that_is_a_device_is_not_read() {
    for (test, path) in [("scene_is_dev_zero", "/dev/zero"), ("scene_is_a_directory", "tests/data")] {
        let run = render(test, &["--scene", path]);
        assert_error(&run, &[path, "not a regular file"]);
    }
}

#[test]
fn a_material_library_that_is_a_device_is_not_read() {
    let run = render("mtl_device", &["--scene", "tests/data/bad/mtl_device.toml", "--size", "64x48"]);
    assert!(run.output.status.success(), "mtl_device.toml failed\n{}", run.context());
}

#[test]
fn an_empty_model_path_names_the_field() {
    let run = render_scene("empty_model", "empty_model.toml");
    assert_error(&run, &["empty_model.toml", "objects[0] ('post').model is empty"]);
}

/// The water reaches the horizon: a scene that still gives it a rectangle
/// is told to remove the key, not silently drawn without it.
#[test]
fn the_water_rectangle_keys_are_refused() {
    let run = render_scene("water_extent", "water_extent.toml");
    assert_error(&run, &["water_extent.toml", "water.extent", "reaches the horizon", "remove water.centre"]);
}

#[test]
fn an_absurd_typical_constant_is_refused() {
    let run = render_scene("absurd_typical_k", "absurd_typical_k.toml");
    assert_error(&run, &["absurd_typical_k.toml", "line 24", "water.typical_k", "outside"]);
}

#[test]
fn a_colour_beyond_range_names_the_field() {
    let run = render_scene("huge_colour", "huge_colour.toml");
    assert_error(&run, &["huge_colour.toml", "line 10", "sun.colour", "above"]);
}

#[test]
fn control_characters_in_a_name_stay_on_one_line() {
    let run = render_scene("control_name", "control_name.toml");
    let line = assert_error(&run, &["control_name.toml", "po\\nst\\u{1b}[31m", "zero component"]);
    assert!(!run.stderr().contains('\u{1b}'), "an escape sequence reached the terminal: {line}");
}

#[test]
fn a_negative_time_is_a_time() {
    let run = render("negative_time", &["--scene", VALID, "--size", "64x48", "--time", "-1.5"]);
    assert!(run.output.status.success(), "--time -1.5 failed\n{}", run.context());
}

#[test]
fn the_output_never_replaces_the_scene() {
    let dir = fresh_dir("out_is_the_scene");
    let scene = dir.join("scene.png");
    std::fs::copy(VALID, &scene).expect("copy the scene");
    let before = std::fs::read(&scene).expect("read");
    let output = Command::new(env!("CARGO_BIN_EXE_waterline"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["render", "--scene"])
        .arg(&scene)
        .arg("--out")
        .arg(&scene)
        .output()
        .expect("run waterline");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("that is the scene file"), "{stderr}");
    assert_eq!(std::fs::read(&scene).expect("read"), before, "the scene was overwritten");
}

#[test]
fn a_size_beyond_memory_is_refused_before_anything_is_made() {
    let run = render_with("size_beyond_memory", "out.png", &["--scene", VALID, "--size", "4096x4096"], |command| {
        command.env("WATERLINE_HOST_MEMORY_BYTES", "200000000");
    });
    assert_error(&run, &["4096x4096", "GiB", "available"]);
}

/// A run that fails after some of its outputs were written leaves none of
/// them, and none of the folders it made: here the layers are staged into
/// a new folder, then the image cannot be (its folder is a file).
#[test]
fn a_failed_run_leaves_nothing_behind() {
    let dir = fresh_dir("failed_run_leaves_nothing");
    let layers = dir.join("new").join("layers");
    let blocker = dir.join("a-file");
    std::fs::write(&blocker, b"not a folder").expect("write");
    let output = Command::new(env!("CARGO_BIN_EXE_waterline"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["render", "--scene", VALID, "--size", "64x48", "--layers"])
        .arg(&layers)
        .arg("--out")
        .arg(blocker.join("out.png"))
        .output()
        .expect("run waterline");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    let left: Vec<_> = std::fs::read_dir(&dir).expect("read").map(|e| e.expect("entry").file_name()).collect();
    assert_eq!(left, [std::ffi::OsString::from("a-file")], "left behind: {left:?} ({stderr})");
}

// 15. Faults mid-run, through the test hook `WATERLINE_FAULT`.

/// The device lost at each queue submission of a render in turn, from
/// building the renderer to the last readback: each ends with one line,
/// exit status 3 and nothing written; past the last submission the render
/// succeeds.
#[test]
fn a_device_lost_at_any_submission_leaves_nothing() {
    for n in 0..60 {
        let test = format!("device_lost_after_{n}");
        let dir = fresh_dir(&test);
        let layers = dir.join("layers");
        let out = dir.join("out.png");
        let output = Command::new(env!("CARGO_BIN_EXE_waterline"))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(["render", "--scene", VALID, "--size", "64x48", "--layers"])
            .arg(&layers)
            .arg("--out")
            .arg(&out)
            .env("WATERLINE_FAULT", format!("device-lost-after:{n}"))
            .output()
            .expect("run waterline");
        let stderr = String::from_utf8_lossy(&output.stderr);
        if output.status.success() {
            assert!(out.is_file() && layers.join("normal-map.png").is_file(), "{stderr}");
            // Every submission before this one was lost in turn.
            println!("{n} submissions lost one by one, then the render succeeded");
            assert!(n > 5, "only {n} submissions before the render succeeded");
            return;
        }
        assert_eq!(output.status.code(), Some(3), "submission {n}: {stderr}");
        let last = stderr.lines().rev().find(|l| !l.trim().is_empty()).unwrap_or("");
        assert!(last.starts_with("waterline: error:") && last.contains("device lost"), "submission {n}: {stderr}");
        let left: Vec<_> = std::fs::read_dir(&dir).expect("read").collect();
        assert!(left.is_empty(), "submission {n}: left behind {left:?}");
    }
    panic!("the render never succeeded within 60 submissions");
}

/// The device out of memory at a creation mid-benchmark: status 1, one
/// line, and no output folder.
#[test]
fn out_of_device_memory_mid_bench_leaves_nothing() {
    for n in [5, 60, 150] {
        let dir = fresh_dir(&format!("bench_out_of_memory_{n}"));
        let out = dir.join("bench");
        let output = Command::new(env!("CARGO_BIN_EXE_waterline"))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(["bench", "--scene", VALID, "--size", "64x48", "--frames", "2", "--warmup", "0", "--out"])
            .arg(&out)
            .env("WATERLINE_FAULT", format!("out-of-memory-after:{n}"))
            .output()
            .expect("run waterline");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(1), "creation {n}: {stderr}");
        assert!(stderr.contains("out of device memory"), "creation {n}: {stderr}");
        assert!(!out.exists(), "creation {n}: the output folder was made");
    }
}

/// A texture whose header declares more texels than a scene may use is
/// refused from its header, before any of it is decoded.
#[test]
fn a_texture_declaring_too_many_texels_is_not_decoded() {
    let run = render_scene("png_bomb", "png_bomb.toml");
    assert_error(&run, &["png_bomb.png", "100000x100000", "larger than"]);
}

/// No output replaces an input: a layer would land on the scene's texture
/// (named as a layer is), so the run is refused and the texture kept.
#[test]
fn a_layer_never_replaces_an_input() {
    let dir = fresh_dir("layer_replaces_input");
    let texture = dir.join("normal-map.png");
    image::RgbImage::from_pixel(4, 4, image::Rgb([200, 100, 50])).save(&texture).expect("write the texture");
    let before = std::fs::read(&texture).expect("read");
    let model = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/models/post.obj");
    let valid = std::fs::read_to_string(VALID).expect("read valid.toml");
    let scene = dir.join("scene.toml");
    let text = valid
        .replace("model = \"../../../assets/models/post.obj\"", &format!("model = {:?}", model.display().to_string()))
        + "texture = \"normal-map.png\"\n";
    std::fs::write(&scene, text).expect("write the scene");
    let output = Command::new(env!("CARGO_BIN_EXE_waterline"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["render", "--size", "64x48", "--scene"])
        .arg(&scene)
        .arg("--layers")
        .arg(&dir)
        .arg("--out")
        .arg(dir.join("out.png"))
        .output()
        .expect("run waterline");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("normal-map.png") && stderr.contains("may not replace an input"), "{stderr}");
    assert_eq!(std::fs::read(&texture).expect("read"), before, "the texture was overwritten");
    let mut left: Vec<_> = std::fs::read_dir(&dir).expect("read").map(|e| e.expect("entry").file_name()).collect();
    left.sort();
    assert_eq!(left, ["normal-map.png", "scene.toml"], "left behind: {left:?}");
}
