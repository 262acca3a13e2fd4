//! `waterline tradeoff` on a small scene: every method's figures are in
//! tradeoff.json and sensible, the plot and heat maps are written, and the
//! paper's claim holds in numbers: DBS leaves far fewer gaps along the
//! waterline than typical, and the march is more accurate still.

use crate::common;

use std::process::Command;

#[test]
fn tradeoff_reports_every_method() {
    let (_, out) = run_post_scene("tradeoff-post", &["--frames", "2"]);
    for file in [
        "tradeoff.json",
        "pareto.svg",
        "pareto.png",
        "heat-dbs.png",
        "heat-typical.png",
        "truth-reflection.png",
        "reference.png",
        "reference-centre.png",
    ] {
        assert!(out.join(file).is_file(), "tradeoff did not write {file}");
    }
    let text = std::fs::read_to_string(out.join("tradeoff.json")).expect("read");
    let json: serde_json::Value = serde_json::from_str(&text).expect("parses");
    // The file says which layout it has and what wrote it, first.
    assert_eq!(json["schema_version"].as_u64(), Some(1));
    assert_eq!(json["waterline_version"].as_str(), Some(env!("CARGO_PKG_VERSION")));
    let head = format!("{{\n  \"schema_version\": 1,\n  \"waterline_version\": \"{}\",", env!("CARGO_PKG_VERSION"));
    assert!(
        text.starts_with(&head),
        "tradeoff.json does not begin with its versions:\n{}",
        &text[..200.min(text.len())]
    );
    let methods = json["methods"].as_object().expect("methods");
    for name in [
        "typical",
        "dbs",
        "dbp",
        "typical-fade",
        "typical-eye",
        "direction",
        "global",
        "dbs-iter1",
        "dbs-iter2",
        "dbs-iter3",
        "dbs-iter4",
        "secant",
        "march",
        "adaptive",
    ] {
        let m = methods.get(name).unwrap_or_else(|| panic!("no figures for {name}"));
        let number = |path: &[&str]| {
            let v = path.iter().fold(m, |v, k| &v[*k]);
            v.as_f64().unwrap_or_else(|| panic!("{name}.{} is not a number: {v}", path.join(".")))
        };
        assert!(number(&["water_ms"]) > 0.0, "{name}: water_ms");
        let (low, median, high) = (
            number(&["water_ratio_to_dbs", "ci95_low"]),
            number(&["water_ratio_to_dbs", "median"]),
            number(&["water_ratio_to_dbs", "ci95_high"]),
        );
        assert!(0.0 < low && low <= median && median <= high, "{name}: water_ratio_to_dbs {low} {median} {high}");
        if name == "dbs" {
            assert_eq!((low, median, high), (1.0, 1.0, 1.0), "DBS against itself");
        }
        // The time added to typical's, per megapixel, paired round by round.
        let added = number(&["added_water_us_per_megapixel", "median"]);
        assert!(added.is_finite(), "{name}: added_water_us_per_megapixel {added}");
        if name == "typical" {
            assert_eq!(added, 0.0, "typical against itself");
        }
        for stat in ["mean", "p95", "max"] {
            let v = number(&["lookup_error_px", stat]);
            assert!(v.is_finite() && v >= 0.0, "{name}: lookup_error_px.{stat} = {v}");
        }
        for rate in ["gap_rate", "outside_map_rate"] {
            let v = number(&[rate]);
            assert!((0.0..=1.0).contains(&v), "{name}: {rate} = {v}");
        }
        for key in ["flip_mean", "picture_flip_mean", "picture_flip_p95", "centre_flip_mean", "centre_flip_p95"] {
            let flip = number(&[key]);
            assert!((0.0..=1.0).contains(&flip), "{name}: {key} = {flip}");
        }
        assert!(number(&["picture_flip_mean"]) <= number(&["picture_flip_p95"]), "{name}: picture FLIP mean > p95");
        for stat in ["mean", "p95", "max"] {
            let v = number(&["lookup_angle_deg", stat]);
            assert!((0.0..=180.0).contains(&v), "{name}: lookup_angle_deg.{stat} = {v}");
        }
        assert!(heat_map_has_water(&out.join(format!("heat-{name}.png"))), "{name}: the heat map is empty");
    }
    assert!(
        json["band_pixels"].as_u64().unwrap_or(0) > 20,
        "too few pixels along the waterline: {}",
        json["band_pixels"]
    );
    let gap = |name: &str| methods[name]["gap_rate"].as_f64().unwrap_or(f64::NAN);
    assert!(
        gap("dbs") < 0.5 * gap("typical"),
        "DBS gap rate {} is not well below typical's {}",
        gap("dbs"),
        gap("typical")
    );
    // The regions (docs/tradeoff.md, "The regions"): each over the pixels
    // the report counts; the whole water's figure is the picture's; a region
    // under 500 pixels has none.
    let count = |key: &str| json[key].as_u64().unwrap_or_else(|| panic!("{key} is not a count"));
    for (name, m) in methods {
        let figure = |kind: &str, region: &str| &m["regions"][kind][region];
        let pixels = |region: &str| figure("picture_flip", region)["pixels"].as_u64().unwrap_or(u64::MAX);
        assert_eq!(pixels("water"), count("water_pixels"), "{name}: the water region");
        // One viewpoint: no interval between viewpoints.
        assert!(figure("picture_flip", "water")["ci95_low"].is_null(), "{name}: an interval over one viewpoint");
        assert_eq!(pixels("band"), count("band_pixels"), "{name}: the band");
        assert_eq!(pixels("shown"), count("measured_pixels"), "{name}: the shown region");
        assert_eq!(pixels("hidden"), count("hidden_pixels"), "{name}: the hidden region");
        assert!(pixels("shown") + pixels("hidden") <= pixels("water"), "{name}: shown and hidden overlap");
        let water = figure("picture_flip", "water")["mean"].as_f64().unwrap_or(f64::NAN);
        let whole = m["picture_flip_mean"].as_f64().unwrap_or(f64::NAN);
        assert!((water - whole).abs() < 1e-9, "{name}: the water region's FLIP {water} against the picture's {whole}");
        // The lookup's own FLIP, where the method looks up in the map.
        if let Some(flip) = m["flip_mean"].as_f64() {
            let lookup = figure("lookup_flip", "water")["mean"].as_f64().unwrap_or(f64::NAN);
            assert!((lookup - flip).abs() < 1e-9, "{name}: the lookup's FLIP over the water {lookup} against {flip}");
        } else {
            assert_eq!(m["regions"]["lookup_flip"], serde_json::json!({}), "{name}: a lookup figure without a lookup");
        }
        for region in ["band", "shown", "hidden"] {
            let (mean, flat) = (&figure("picture_flip", region)["mean"], &m[format!("{region}_picture_flip_mean")]);
            if pixels(region) < 500 {
                assert!(
                    mean.is_null() && flat.is_null(),
                    "{name}: {region} has a figure over {} pixels",
                    pixels(region)
                );
            } else {
                let v = mean.as_f64().unwrap_or(f64::NAN);
                assert!((0.0..=1.0).contains(&v) && flat.as_f64() == Some(v), "{name}: {region} {mean} / {flat}");
            }
        }
    }
    assert_eq!(json["reference_rays"].as_u64(), Some(16), "the reference's rays per pixel");
    // End to end, against the whole frame traced: DBS's picture is closer
    // to it than typical's, and so is its lookup's angle.
    let figure = |name: &str, key: &str| methods[name][key].as_f64().unwrap_or(f64::NAN);
    for key in ["picture_flip_mean", "centre_flip_mean"] {
        assert!(
            figure("dbs", key) < figure("typical", key),
            "{key}: DBS {} against typical {}",
            figure("dbs", key),
            figure("typical", key)
        );
    }
    let angle = |name: &str| methods[name]["lookup_angle_deg"]["mean"].as_f64().unwrap_or(f64::NAN);
    assert!(angle("dbs") < angle("typical"), "lookup angle: DBS {} against typical {}", angle("dbs"), angle("typical"));
    let error = |name: &str| methods[name]["lookup_error_px"]["mean"].as_f64().unwrap_or(f64::NAN);
    assert!(
        error("dbs") < error("typical"),
        "DBS ({}) is not more accurate than typical ({})",
        error("dbs"),
        error("typical")
    );
    // The bar on harbor, here on the test scene (what it measured:
    // docs/measurements-2026-12-16.md, "Figures the tests print").
    assert!(
        error("march") < 0.25 * error("dbs"),
        "the march ({}) is not four times as accurate as DBS ({})",
        error("march"),
        error("dbs")
    );
}

/// `--flicker K`: over the K frames after the measured one, each method's
/// frame-to-frame change of the water against the reference's, and its
/// band's sky-object flips against the truth's. Typical's constant offset
/// flips along the waterlines far more often than DBS's lookups do.
#[test]
fn tradeoff_measures_the_flicker() {
    let (stdout, out) = run_post_scene(
        "tradeoff-flicker",
        &["--frames", "2", "--methods", "typical", "--flicker", "3", "--reference-rays", "4"],
    );
    assert!(stdout.contains("flicker x ref"), "the table has no stability columns");
    let json = read_json(&out.join("tradeoff.json"));
    assert_eq!(json["flicker_frames"].as_u64(), Some(3));
    assert_eq!(json["reference_rays"].as_u64(), Some(4));
    let top = |key: &str| json[key].as_f64().unwrap_or(f64::NAN);
    // The waves move: the reference's water changes from frame to frame.
    assert!(top("reference_flicker_levels") > 0.0, "reference_flicker_levels {}", top("reference_flicker_levels"));
    assert!(top("centre_flicker_levels") > 0.0, "centre_flicker_levels {}", top("centre_flicker_levels"));
    assert!((0.0..=1.0).contains(&top("truth_band_flip_rate")), "truth_band_flip_rate {}", top("truth_band_flip_rate"));
    let figure = |name: &str, key: &str| json["methods"][name][key].as_f64().unwrap_or(f64::NAN);
    for name in ["typical", "dbs"] {
        for key in ["flicker_ratio", "centre_flicker_ratio"] {
            assert!(figure(name, key) > 0.0 && figure(name, key).is_finite(), "{name}: {key} {}", figure(name, key));
        }
        assert!((0.0..=1.0).contains(&figure(name, "band_flip_rate")), "{name}: band_flip_rate");
    }
    assert!(
        figure("dbs", "band_flip_rate") < 0.5 * figure("typical", "band_flip_rate"),
        "band flips: DBS {} against typical {}",
        figure("dbs", "band_flip_rate"),
        figure("typical", "band_flip_rate")
    );
}

/// The refraction lookups against the refracted rays traced, over a floor a
/// metre down seen 20 to 45 degrees below the horizon: there the straight
/// eye ray's path is half as long again as the refracted ray's, which
/// `snell` and the march follow. They read the map nearer to where the true
/// hit shows, attenuate over a path nearer the true one and make a picture
/// nearer the reference's. `snell`, the default, with DBS is DBS's own
/// picture.
#[test]
fn tradeoff_measures_the_refraction_lookups() {
    let (stdout, out) = run_scene(
        "tradeoff-refraction",
        "tests/data/refraction-floor.toml",
        &["--frames", "2", "--methods", "dbs", "--reference-rays", "4"],
    );
    assert!(stdout.contains("the refraction lookups"), "the table has no refraction section");
    let json = read_json(&out.join("tradeoff.json"));
    let figure = |name: &str, key: &str| json["refractions"][name][key].as_f64().unwrap_or(f64::NAN);
    let summary = |name: &str, key: &str| json["refractions"][name][key]["mean"].as_f64().unwrap_or(f64::NAN);
    for name in ["bend", "typical", "snell", "snell-reread", "march"] {
        assert!(summary(name, "lookup_error_px").is_finite(), "{name}: no lookup error");
        assert!(out.join(format!("refraction-{name}.png")).exists(), "{name}: no underwater picture");
    }
    assert!(out.join("refraction-traced.png").exists());
    // The straight eye ray's path is too long, by about half.
    assert!(figure("bend", "path_bias") > 0.2, "bend's path bias {}", figure("bend", "path_bias"));
    for name in ["snell", "snell-reread", "march"] {
        assert!(
            summary(name, "path_error") < 0.25 * summary("bend", "path_error"),
            "{name}'s path error {} against bend's {}",
            summary(name, "path_error"),
            summary("bend", "path_error")
        );
        assert!(
            summary(name, "lookup_error_px") < summary("bend", "lookup_error_px"),
            "{name}'s lookup error {} px against bend's {} px",
            summary(name, "lookup_error_px"),
            summary("bend", "lookup_error_px")
        );
        assert!(
            figure(name, "picture_flip_mean") < figure("bend", "picture_flip_mean"),
            "{name}'s picture FLIP {} against bend's {}",
            figure(name, "picture_flip_mean"),
            figure("bend", "picture_flip_mean")
        );
    }
    // The default refraction with DBS is DBS's own picture.
    let dbs = json["methods"]["dbs"]["picture_flip_mean"].as_f64().unwrap_or(f64::NAN);
    assert!(
        (figure("snell", "picture_flip_mean") - dbs).abs() < 1e-9,
        "snell {} against DBS {dbs}",
        figure("snell", "picture_flip_mean")
    );
    assert_eq!(json["refractions"]["snell"]["shader_model"].as_str(), Some("ps_2_0"));
}

/// The wave filters against the reference over the full-resolution
/// normals, on harbor's far water at 256x192 (measured here: far FLIP 0.174
/// unfiltered, 0.155 lean, 0.147 lean-aniso; flicker 1.93, 0.79 and 0.95
/// times the reference's).
#[test]
fn tradeoff_measures_the_wave_filters() {
    let (stdout, out) = run_scene(
        "tradeoff-waves",
        "assets/scenes/harbor.toml",
        &["--size", "256x192", "--frames", "2", "--methods", "dbs", "--refractions", "snell", "--flicker", "1"],
    );
    assert!(stdout.contains("the wave filters"), "the table has no wave filter section");
    let json = read_json(&out.join("tradeoff.json"));
    let figure = |name: &str, key: &str| json["wave_filters"][name][key].as_f64().unwrap_or(f64::NAN);
    for name in ["none", "mean", "lean", "lean-aniso"] {
        for key in ["picture_flip_mean", "far_flip_mean", "near_flip_mean", "far_luminance_ratio", "flicker_ratio"] {
            assert!(figure(name, key).is_finite(), "{name}: no {key}");
        }
        assert!(out.join(format!("waves-{name}.png")).exists(), "{name}: no picture");
    }
    assert!(figure("none", "far_share") > 0.2, "far share {}", figure("none", "far_share"));
    // The unfiltered picture is DBS's own.
    let dbs = json["methods"]["dbs"]["picture_flip_mean"].as_f64().unwrap_or(f64::NAN);
    assert!((figure("none", "picture_flip_mean") - dbs).abs() < 1e-9, "none against DBS {dbs}");
    for name in ["lean", "lean-aniso"] {
        assert!(
            figure(name, "far_flip_mean") < figure("none", "far_flip_mean"),
            "{name}'s far water FLIP {} against the unfiltered {}",
            figure(name, "far_flip_mean"),
            figure("none", "far_flip_mean")
        );
        assert!(
            figure(name, "flicker_ratio") < 0.75 * figure("none", "flicker_ratio"),
            "{name}'s flicker {} against the unfiltered {}",
            figure(name, "flicker_ratio"),
            figure("none", "flicker_ratio")
        );
    }
    assert_eq!(json["wave_filters"]["mean"]["shader_model"].as_str(), Some("ps_2_0"));
    assert_ne!(json["wave_filters"]["lean"]["shader_model"].as_str(), Some("ps_2_0"));
    // Harbor has no glint: nothing to time.
    let glint_cost = json["wave_filters"]["none"].get("glint_water_ratio");
    assert_eq!(glint_cost, Some(&serde_json::Value::Null), "a glint's cost without a glint");
}

/// `--methods` measures the methods named, and DBS, which the costs are
/// reported against; a typical method brings its sweep.
#[test]
fn tradeoff_measures_the_methods_asked_for() {
    let (_, out) = run_post_scene("tradeoff-methods", &["--frames", "2", "--methods", "march,typical"]);
    let json = read_json(&out.join("tradeoff.json"));
    let mut names: Vec<&str> = json["methods"].as_object().expect("methods").keys().map(|k| k.as_str()).collect();
    names.sort();
    assert_eq!(names, ["dbs", "march", "typical", "typical-k0.30", "typical-k0.60", "typical-k2.40"]);
    assert!(!out.join("heat-secant.png").exists(), "a method not asked for has a heat map");
}

fn heat_map_has_water(path: &std::path::Path) -> bool {
    let image = image::open(path).expect("heat map opens").to_rgb8();
    image.pixels().filter(|p| p.0 != [0, 0, 0]).count() > 1000
}

/// `--viewpoints K` measures the error at K times along marina's paths:
/// a viewpoint each in the report with its own camera, per method the mean
/// over them and the worst, and each viewpoint's images in its own folder.
#[test]
fn tradeoff_over_viewpoints_along_a_path() {
    let (stdout, out) = run_scene(
        "tradeoff-viewpoints",
        "assets/scenes/marina.toml",
        &["--viewpoints", "3", "--size", "128x72", "--frames", "2", "--methods", "typical,dbs"],
    );
    assert!(stdout.contains("along the path, 3 viewpoints from t = 0.00 s to 10.00 s"), "{stdout}");
    let json = read_json(&out.join("tradeoff.json"));
    let viewpoints = json["viewpoints"].as_array().expect("viewpoints");
    let times: Vec<f64> = viewpoints.iter().map(|v| v["time"].as_f64().expect("time")).collect();
    assert_eq!(times, [0.0, 5.0, 10.0]);
    let cameras: Vec<&serde_json::Value> = viewpoints.iter().map(|v| &v["camera"]).collect();
    assert!(cameras[0] != cameras[1] && cameras[1] != cameras[2], "the camera moves: {cameras:?}");
    // The pooled pixel count is the viewpoints' together.
    let water: u64 = viewpoints.iter().map(|v| v["water_pixels"].as_u64().expect("count")).sum();
    assert_eq!(json["water_pixels"].as_u64(), Some(water));
    for method in ["typical", "dbs"] {
        let path = &json["path"][method];
        let per: Vec<f64> =
            viewpoints.iter().map(|v| v["methods"][method]["lookup_error_px_mean"].as_f64().expect("px")).collect();
        let mean = per.iter().sum::<f64>() / per.len() as f64;
        let worst = per.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        assert!((path["lookup_error_px_mean"].as_f64().expect("mean") - mean).abs() < 1e-9, "{method}: {path}");
        assert_eq!(path["worst_lookup_error_px_mean"].as_f64(), Some(worst), "{method}: {path}");
        let at = path["worst_lookup_time"].as_f64().expect("time");
        assert_eq!(per[times.iter().position(|&t| t == at).expect("a viewpoint's time")], worst);
        for (i, _) in times.iter().enumerate() {
            let dir = out.join(format!("viewpoint-{i:02}"));
            assert!(heat_map_has_water(&dir.join(format!("heat-{method}.png"))), "{}", dir.display());
        }
    }
    // The method that looks up at the distance does better than the constant
    // shift over the path, as at one viewpoint.
    let px = |m: &str| json["path"][m]["lookup_error_px_mean"].as_f64().expect("px");
    assert!(px("dbs") < px("typical"), "dbs {} px against typical {} px", px("dbs"), px("typical"));
    // The regions pool the viewpoints' pixels, with an interval over them.
    for method in ["typical", "dbs"] {
        let f = &json["methods"][method]["regions"]["picture_flip"]["water"];
        assert_eq!(f["pixels"].as_u64(), Some(water), "{method}: {f}");
        let (low, mean, high) = (f["ci95_low"].as_f64(), f["mean"].as_f64(), f["ci95_high"].as_f64());
        assert!(matches!((low, mean, high), (Some(l), Some(m), Some(h)) if l <= m && m <= h), "{method}: {f}");
    }
}

/// `--fit-k LO,HI`: typical also at constants over the range, the one whose
/// picture is closest over the shown region on the even viewpoints chosen,
/// and its figures given over the odd ones.
#[test]
fn tradeoff_fits_k_on_half_the_viewpoints_and_judges_it_on_the_other() {
    let (stdout, out) = run_scene(
        "tradeoff-fit-k",
        "assets/scenes/marina.toml",
        &[
            "--viewpoints",
            "4",
            "--size",
            "192x108",
            "--frames",
            "2",
            "--methods",
            "typical,dbs",
            "--fit-k",
            "0.1,2",
            "--reference-rays",
            "1",
            "--refractions",
            "snell",
            "--waves",
            "none",
        ],
    );
    assert!(stdout.contains("the typical lookups at the k fitted"), "{stdout}");
    let json = read_json(&out.join("tradeoff.json"));
    let fitted = &json["fitted_k"]["typical"];
    let list = |key: &str| -> Vec<u64> {
        fitted[key].as_array().expect("a list").iter().map(|v| v.as_u64().expect("an index")).collect()
    };
    assert_eq!((list("fit_viewpoints"), list("judge_viewpoints")), (vec![0, 2], vec![1, 3]));
    // The grid's nine constants and the sweep's four, in order of k; the one
    // chosen is the least error among them.
    let tried: Vec<(f64, f64)> = fitted["tried"]
        .as_array()
        .expect("tried")
        .iter()
        .map(|t| (t["k"].as_f64().expect("k"), t["fit_shown_picture_flip"].as_f64().unwrap_or(f64::NAN)))
        .collect();
    assert_eq!(tried.len(), 13, "{tried:?}");
    assert!(tried.windows(2).all(|w| w[0].0 < w[1].0), "{tried:?}");
    assert!((tried[0].0 - 0.1).abs() < 1e-9 && tried.iter().any(|t| (t.0 - 2.0).abs() < 1e-9), "{tried:?}");
    let k = fitted["k"].as_f64().expect("k");
    let best = tried.iter().filter(|t| t.1.is_finite()).min_by(|a, b| a.1.total_cmp(&b.1)).expect("a finite error");
    assert_eq!(k, best.0, "k {k} is not the least error of {tried:?}");
    assert!(json["methods"][fitted["variant"].as_str().expect("variant")]["typical_k"].as_f64() == Some(k));
    // The grid's variants are marked, the sweep's not.
    let fit_only = |name: &str| json["methods"][name]["fit_only"].as_bool().unwrap_or(false);
    assert!(fit_only("typical-k0.100") && !fit_only("typical") && !fit_only("typical-k0.30") && !fit_only("dbs"));
    // Judged over the odd viewpoints' pixels only.
    let viewpoints = json["viewpoints"].as_array().expect("viewpoints");
    let judged = |key: &str| viewpoints[1][key].as_u64().unwrap_or(0) + viewpoints[3][key].as_u64().unwrap_or(0);
    assert_eq!(fitted["shown_picture_flip"]["pixels"].as_u64(), Some(judged("measured_pixels")));
    assert_eq!(fitted["water_picture_flip"]["pixels"].as_u64(), Some(judged("water_pixels")));
    for region in ["shown", "water"] {
        let f = fitted[format!("{region}_picture_flip")]["mean"].as_f64().unwrap_or(f64::NAN);
        assert!((0.0..=1.0).contains(&f), "{region}: {f}");
    }
}

/// `--scales`: every method at every reflection-map scale, each scale's own
/// report in `scale-<s>/`, their costs timed side by side against typical's
/// at scale 1, and the Pareto front over method x scale.
#[test]
fn tradeoff_measures_every_method_at_every_scale() {
    let (_, out) = run_post_scene(
        "tradeoff-scales",
        &["--frames", "3", "--methods", "typical", "--scales", "0.25,1", "--reference-rays", "1"],
    );
    for file in
        ["scales.json", "pareto-scales.svg", "pareto-scales.png", "scale-0.25/tradeoff.json", "scale-1/tradeoff.json"]
    {
        assert!(out.join(file).is_file(), "tradeoff --scales did not write {file}");
    }
    let json = read_json(&out.join("scales.json"));
    assert_eq!(json["schema_version"].as_u64(), Some(1));
    let points = json["points"].as_array().expect("points");
    let point = |method: &str, scale: f64| {
        points
            .iter()
            .find(|p| p["method"] == method && p["reflection_scale"].as_f64() == Some(scale))
            .unwrap_or_else(|| panic!("no point for {method} at {scale}"))
    };
    assert_eq!(points.len(), 4, "typical and DBS at two scales");
    // The baseline against itself, paired round by round.
    assert_eq!(point("typical", 1.0)["added_us_per_megapixel"]["median"].as_f64(), Some(0.0));
    let pixels = |p: &serde_json::Value| {
        p["reflection_map_size"].as_array().expect("size").iter().map(|v| v.as_u64().unwrap_or(0)).product::<u64>()
    };
    let (small, full) = (pixels(point("dbs", 0.25)), pixels(point("dbs", 1.0)));
    assert!(small * 3 < full && small * 5 > full, "the map at 0.25 has {small} pixels against {full}");
    for p in points {
        let flip = p["picture_flip_mean"].as_f64().unwrap_or(f64::NAN);
        assert!((0.0..=1.0).contains(&flip), "picture_flip_mean {flip}");
    }
    assert!(points.iter().any(|p| p["on_front"] == true), "nothing on the Pareto front");
    // DBS is closer to the reference than typical at each scale.
    for scale in [0.25, 1.0] {
        let flip = |m: &str| point(m, scale)["picture_flip_mean"].as_f64().unwrap_or(f64::NAN);
        assert!(flip("dbs") < flip("typical"), "at {scale}: DBS {} against typical {}", flip("dbs"), flip("typical"));
    }
}

/// A scale outside 1/64..4 in `--scales` is refused before any work, naming
/// the option and the range.
#[test]
fn tradeoff_refuses_a_scale_out_of_range() {
    let out = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("tradeoff-bad-scale");
    let _ = std::fs::remove_dir_all(&out);
    let mut command = Command::new(env!("CARGO_BIN_EXE_waterline"));
    command
        .args(["tradeoff", "--scene", "tests/data/tradeoff-post.toml", "--scales", "0.5,9", "--out"])
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"));
    let output = common::output_past_one_crash(&mut command);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    let last = stderr.lines().last().unwrap_or("");
    assert!(last.starts_with("waterline: error:") && last.contains("--scales") && last.contains("1/64..4"), "{stderr}");
    assert!(!out.exists(), "tradeoff made its output directory");
}

/// The screen-space methods in the trade-off: their pictures are judged
/// against the reference like every method's, the share of water pixels
/// their march had no answer for is reported, and the figures of a lookup
/// in the reflection map, which they do not make, are left empty (null).
#[test]
fn tradeoff_reports_the_screen_space_methods() {
    let (_, out) =
        run_post_scene("tradeoff-ssr", &["--frames", "2", "--methods", "ssr,ssr-dbs", "--reference-rays", "1"]);
    let json = read_json(&out.join("tradeoff.json"));
    let figure = |name: &str, key: &str| json["methods"][name][key].clone();
    for name in ["ssr", "ssr-dbs"] {
        let miss = figure(name, "ssr_miss_rate").as_f64().unwrap_or(f64::NAN);
        assert!(miss > 0.0 && miss < 1.0, "{name}: ssr_miss_rate {miss}");
        let flip = figure(name, "picture_flip_mean").as_f64().unwrap_or(f64::NAN);
        assert!((0.0..=1.0).contains(&flip), "{name}: picture_flip_mean {flip}");
        for key in ["flip_mean", "reflection_flip_mean", "outside_map_rate"] {
            assert!(
                figure(name, key).is_null(),
                "{name}: {key} is {} for a method that reads no map",
                figure(name, key)
            );
        }
        assert!(figure(name, "lookup_error_px")["mean"].is_null(), "{name}: lookup_error_px");
    }
    // Both march the same depth: the same pixels have no answer.
    assert_eq!(figure("ssr", "ssr_miss_rate"), figure("ssr-dbs", "ssr_miss_rate"));
    // The methods that read the map have no screen-space coverage.
    assert!(figure("dbs", "ssr_miss_rate").is_null());
    let reflection = figure("dbs", "reflection_flip_mean").as_f64().unwrap_or(f64::NAN);
    assert!((0.0..=1.0).contains(&reflection), "dbs: reflection_flip_mean {reflection}");
}

/// Runs `waterline tradeoff` on the post scene (one warm-up frame, under
/// validation) with `args`, into a fresh folder `name`; fails the test if
/// it fails. Returns what it printed and the folder.
fn run_post_scene(name: &str, args: &[&str]) -> (String, std::path::PathBuf) {
    run_scene(name, "tests/data/tradeoff-post.toml", args)
}

/// The sun and the picture on harbor-sunset (the sun low ahead, a 5 m/s
/// wind, ACES): every method's picture has an HDR-FLIP beside its FLIP,
/// the table says how the pictures were shown, and each wave filter
/// reports the glint's pixels, their HDR-FLIP and their light against the
/// reference's, which the renderer's glint matches within a fifth.
#[test]
fn tradeoff_measures_the_glint_in_hdr() {
    let (stdout, out) = run_scene(
        "tradeoff-glint",
        "assets/scenes/harbor-sunset.toml",
        &["--size", "128x96", "--frames", "2", "--methods", "dbs", "--refractions", "snell", "--waves", "none,lean"],
    );
    assert!(stdout.contains("HDR-FLIP"), "the table has no HDR-FLIP");
    assert!(stdout.contains("aces at +0 stops"), "the table does not say how the pictures were shown");
    let json = read_json(&out.join("tradeoff.json"));
    assert_eq!(json["picture"].as_str(), Some("aces at +0 stops"));
    for name in ["typical", "dbs"] {
        let hdr = json["methods"][name]["picture_hdr_flip_mean"].as_f64().unwrap_or(f64::NAN);
        assert!(hdr > 0.0 && hdr < 1.0, "{name}: picture_hdr_flip_mean {hdr}");
    }
    for waves in ["none", "lean"] {
        let figure = |key: &str| json["wave_filters"][waves][key].as_f64().unwrap_or(f64::NAN);
        assert!(figure("glint_share") > 0.05, "{waves}: glint_share {}", figure("glint_share"));
        assert!(figure("glint_hdr_flip_mean") > 0.0 && figure("glint_hdr_flip_mean") < 1.0, "{waves}: glint HDR-FLIP");
        let energy = figure("glint_luminance_ratio");
        assert!((0.8..1.25).contains(&energy), "{waves}: the glint's light over the reference's {energy}");
        // The glint's cost is reported (measured, so not asserted).
        for key in ["glint_water_ratio", "glint_frame_ratio"] {
            let median = json["wave_filters"][waves][key]["median"].as_f64().unwrap_or(f64::NAN);
            assert!(median > 0.0 && median.is_finite(), "{waves}: {key} {median}");
        }
    }
    assert!(stdout.contains("water glint x off"), "the table has no column for the glint's cost");
}

fn run_scene(name: &str, scene: &str, args: &[&str]) -> (String, std::path::PathBuf) {
    let out = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&out);
    let mut command = Command::new(env!("CARGO_BIN_EXE_waterline"));
    command
        .args(["tradeoff", "--scene", scene, "--warmup", "1", "--validate"])
        .args(args)
        .arg("--out")
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"));
    let output = common::output_past_one_crash(&mut command);
    let stdout = String::from_utf8_lossy(&output.stdout).to_string();
    assert!(
        output.status.success(),
        "tradeoff failed ({}):\n{}",
        output.status,
        String::from_utf8_lossy(&output.stderr)
    );
    println!("{stdout}");
    (stdout, out)
}

fn read_json(path: &std::path::Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}
