//! The benchmark in a short mode: its JSON has every documented field, its
//! files are written, timestamps are monotonic and each frame's passes sum to
//! no more than its wall time. No test here asserts a duration.

use std::process::Command;

fn field<'a>(value: &'a serde_json::Value, path: &str) -> &'a serde_json::Value {
    path.split('.').fold(value, |v, key| {
        v.get(key).unwrap_or_else(|| panic!("bench.json has no field '{path}' (missing '{key}')"))
    })
}

#[test]
fn short_bench_writes_the_documented_report() {
    let out = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bench-short");
    let _ = std::fs::remove_dir_all(&out);
    let output = Command::new(env!("CARGO_BIN_EXE_waterline"))
        .args([
            "bench",
            "--scene",
            "assets/scenes/harbor.toml",
            "--frames",
            "4",
            "--warmup",
            "1",
            "--size",
            "160x120",
            "--validate",
            "--out",
        ])
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run waterline bench");
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "bench failed:\n{stderr}");
    assert!(!stderr.contains("validation error"), "validation errors:\n{stderr}");
    println!("{stdout}");
    for needle in ["fps", "x typical", "x floor", "reflection", "GeForce 6600GT"] {
        assert!(stdout.contains(needle), "the table lacks '{needle}':\n{stdout}");
    }
    for file in ["bench.json", "frames.csv", "frames.svg", "frames.png", "figure7.png"] {
        assert!(out.join(file).is_file(), "bench did not write {file}");
    }

    let text = std::fs::read_to_string(out.join("bench.json")).expect("read bench.json");
    let json: serde_json::Value = serde_json::from_str(&text).expect("bench.json parses");
    // The file says which layout it has and what wrote it, first.
    assert_eq!(field(&json, "schema_version").as_u64(), Some(1));
    assert_eq!(field(&json, "waterline_version").as_str(), Some(env!("CARGO_PKG_VERSION")));
    let head = format!("{{\n  \"schema_version\": 1,\n  \"waterline_version\": \"{}\",", env!("CARGO_PKG_VERSION"));
    assert!(text.starts_with(&head), "bench.json does not begin with its versions:\n{}", &text[..200.min(text.len())]);
    for key in ["device", "driver", "size", "frames", "warmup", "triangles_per_frame.water", "paper_table_1"] {
        field(&json, key);
    }
    assert_eq!(field(&json, "frames").as_u64(), Some(4));
    assert_eq!(field(&json, "size"), &serde_json::json!([160, 120]));
    for method in ["floor", "typical", "dbs", "dbp"] {
        let m = format!("methods.{method}");
        for stat in ["median", "p5", "p95"] {
            let v = field(&json, &format!("{m}.frame_ms.{stat}")).as_f64().expect("a number");
            assert!(v.is_finite() && v > 0.0, "{m}.frame_ms.{stat} = {v}");
        }
        for pass in ["reflection", "refraction", "waves", "water", "objects", "sky"] {
            let v = field(&json, &format!("{m}.passes.{pass}.median_ms")).as_f64().expect("a number");
            assert!(v >= 0.0, "{m}.passes.{pass}.median_ms = {v}");
        }
        for ratio in ["ratio_to_typical", "ratio_to_floor"] {
            let r = field(&json, &format!("{m}.{ratio}.median")).as_f64().expect("a number");
            assert!(r.is_finite() && r > 0.0, "{m}.{ratio} = {r}");
        }
        field(&json, &format!("{m}.fps"));
    }
    assert_eq!(field(&json, "methods.typical.ratio_to_typical.median").as_f64(), Some(1.0));

    // frames.csv: every frame of every method; the passes are non-negative
    // (timestamps monotonic) and sum to no more than the frame's wall time.
    let csv = std::fs::read_to_string(out.join("frames.csv")).expect("read frames.csv");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    assert_eq!(&header[..4], &["round", "method", "wall_ms", "frame_ms"]);
    let mut rows = 0;
    for line in lines {
        let cols: Vec<&str> = line.split(',').collect();
        let number = |i: usize| cols[i].parse::<f64>().unwrap_or_else(|_| panic!("bad number in '{line}'"));
        let (wall, frame) = (number(2), number(3));
        let passes: Vec<f64> = (4..cols.len()).map(number).collect();
        assert!(passes.iter().all(|p| *p >= 0.0), "a pass ran backwards in time: {line}");
        let sum: f64 = passes.iter().sum();
        assert!(sum <= frame + 1e-3, "passes sum to {sum} ms, more than the frame's {frame} ms: {line}");
        assert!(frame <= wall + 1e-3, "GPU frame {frame} ms longer than submit-to-fence {wall} ms: {line}");
        rows += 1;
    }
    assert_eq!(rows, 4 * 4, "frames.csv has {rows} frames, not 4 per method for 4 methods");
}

#[test]
fn paired_ratio_interval_brackets_the_median() {
    use waterline_lab::stats::{paired_ratio, summary};
    let ratios: Vec<f64> = (0..101).map(|i| 1.0 + (i as f64 - 50.0) * 0.001).collect();
    let r = paired_ratio(&ratios);
    assert!((r.median - 1.0).abs() < 1e-12);
    assert!(r.ci95_low < r.median && r.median < r.ci95_high);
    // For n = 101, j = floor(50.5 - 9.85) = 40: the interval spans the 40th
    // to the 62nd smallest value.
    assert!((r.ci95_low - 0.989).abs() < 1e-9 && (r.ci95_high - 1.011).abs() < 1e-9, "{r:?}");
    let s = summary(&[3.0, 1.0, 2.0, 5.0, 4.0]);
    assert_eq!((s.median, s.mean), (3.0, 3.0));
    assert!((s.p5 - 1.2).abs() < 1e-12 && (s.p95 - 4.8).abs() < 1e-12);
}

/// `--water-repeats N` draws the water N times a frame and reports it per
/// draw: N times the water column and the other passes fit in the frame.
#[test]
fn repeated_water_is_reported_per_draw() {
    let out = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bench-repeats");
    let _ = std::fs::remove_dir_all(&out);
    let output = Command::new(env!("CARGO_BIN_EXE_waterline"))
        .args(["bench", "--scene", "assets/scenes/harbor.toml", "--methods", "dbs", "--frames", "3"])
        .args(["--warmup", "1", "--water-repeats", "3", "--size", "160x120", "--validate", "--out"])
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run waterline bench");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "bench failed:\n{stderr}");
    assert!(!stderr.contains("validation error"), "validation errors:\n{stderr}");
    let csv = std::fs::read_to_string(out.join("frames.csv")).expect("read frames.csv");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let water = header.iter().position(|h| *h == "water_ms").expect("a water column");
    let mut rows = 0;
    for line in lines {
        let cols: Vec<f64> = line.split(',').skip(2).map(|c| c.parse().expect("a number")).collect();
        let frame = cols[1];
        let passes: f64 = cols[2..].iter().sum::<f64>() + 2.0 * cols[water - 2];
        assert!(cols[water - 2] > 0.0, "no water time: {line}");
        assert!(
            passes <= frame + 1e-3,
            "three water draws and the rest, {passes} ms, exceed the frame's {frame}: {line}"
        );
        rows += 1;
    }
    assert_eq!(rows, 2 * 3, "floor and dbs, 3 frames each");
    // The water really is drawn three times: its triangles count thrice
    // against a run that draws it once.
    let water_triangles = |dir: &std::path::Path| {
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("bench.json")).expect("read")).expect("parses");
        field(&json, "triangles_per_frame.water").as_u64().expect("a count")
    };
    let once = out.with_file_name("bench-repeats-once");
    let status = Command::new(env!("CARGO_BIN_EXE_waterline"))
        .args(["bench", "--scene", "assets/scenes/harbor.toml", "--methods", "dbs", "--frames", "2"])
        .args(["--warmup", "0", "--size", "160x120", "--out"])
        .arg(&once)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .status()
        .expect("run waterline bench");
    assert!(status.success());
    assert_eq!(water_triangles(&out), 3 * water_triangles(&once));
    for bad in ["0", "1001", "x"] {
        let status = Command::new(env!("CARGO_BIN_EXE_waterline"))
            .args(["bench", "--scene", "assets/scenes/harbor.toml", "--water-repeats", bad])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("run waterline bench")
            .status;
        assert_eq!(status.code(), Some(2), "--water-repeats {bad} is a usage error");
    }
}

/// `--path` spreads the measured rounds along marina's paths: the report
/// says over what span, the frames differ in what they draw as the camera
/// and the boat move, and a scene without paths is refused.
#[test]
fn the_bench_along_a_path() {
    let out = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bench-path");
    let _ = std::fs::remove_dir_all(&out);
    let run = |scene: &str, out: &std::path::Path| {
        Command::new(env!("CARGO_BIN_EXE_waterline"))
            .args(["bench", "--scene", scene, "--path", "--frames", "5", "--warmup", "1", "--size", "160x90"])
            .args(["--methods", "typical,dbs", "--validate", "--out"])
            .arg(out)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("run waterline bench")
    };
    let output = run("assets/scenes/marina.toml", &out);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "bench --path failed:\n{}", String::from_utf8_lossy(&output.stderr));
    assert!(stdout.contains("along the path: round r at t = 0.000 + r x 2.5000 s"), "{stdout}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("bench.json")).expect("read")).expect("parses");
    assert_eq!(field(&json, "path.start").as_f64(), Some(0.0));
    assert_eq!(field(&json, "path.end").as_f64(), Some(10.0));
    // Each round's methods ran at one path time: every method has a frame per round.
    let csv = std::fs::read_to_string(out.join("frames.csv")).expect("frames.csv");
    for method in ["floor", "typical", "dbs"] {
        let rounds: Vec<&str> = csv
            .lines()
            .skip(1)
            .filter(|l| l.split(',').nth(1) == Some(method))
            .map(|l| l.split(',').next().unwrap())
            .collect();
        assert_eq!(rounds.len(), 5, "{method} has {} measured frames", rounds.len());
    }

    let still = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bench-path-still");
    let _ = std::fs::remove_dir_all(&still);
    let output = run("assets/scenes/harbor.toml", &still);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("--path") && stderr.contains("no camera or object path"), "{stderr}");
    assert!(!still.exists(), "a refused bench wrote {}", still.display());
}
