//! The bundled scenes against reference images, compared with NVIDIA's FLIP
//! metric (as wgpu's tests do). A mean FLIP error above `TOLERANCE` fails and
//! writes `tests/output/<name>-actual.png` and `<name>-difference.png`.
//! A missing reference fails; `WATERLINE_BLESS=1` writes the references.

use crate::common;

use std::path::PathBuf;

use waterline::output::colour_image;
use waterline::Method;

/// Mean FLIP error allowed. Lavapipe renders the same image bit for bit from
/// run to run; the margin admits small driver differences (another LLVM) but
/// not a changed lookup: harbor's typical and DBS references must differ by
/// more than three times it (`the_metric_tells_dbs_from_typical`).
const TOLERANCE: f32 = 0.01;
const SIZE: [u32; 2] = [256, 192];

#[test]
fn bundled_scenes_match_their_reference_images() {
    let bless = std::env::var("WATERLINE_BLESS").map(|v| v == "1").unwrap_or(false);
    let reference_dir = common::repo().join("tests/reference");
    let output_dir = common::repo().join("tests/output");
    let gpu = common::gpu();
    let mut failures = Vec::new();
    for name in ["harbor", "pillars", "grazing"] {
        let mut scene = common::bundled(name);
        scene.set_size(SIZE).expect("size");
        for method in Method::paper() {
            let renderer = common::render(&gpu, &scene, method, false);
            let colour = renderer.read_colour(&gpu).expect("colour");
            drop(renderer);
            let actual = colour_image(&colour);
            let file = format!("{name}-{method}");
            let reference_path: PathBuf = reference_dir.join(format!("{file}.png"));
            if bless {
                actual.save(&reference_path).expect("write reference");
                continue;
            }
            let Ok(reference) = image::open(&reference_path) else {
                common::write_debug_png(&output_dir.join(format!("{file}-actual.png")), &actual);
                failures.push(format!(
                    "{file}: no reference at {} (WATERLINE_BLESS=1 writes it)",
                    reference_path.display()
                ));
                continue;
            };
            let reference = reference.to_rgb8();
            if reference.dimensions() != actual.dimensions() {
                failures.push(format!(
                    "{file}: reference is {:?}, render is {:?}",
                    reference.dimensions(),
                    actual.dimensions()
                ));
                continue;
            }
            let (mean, heat) = common::flip(&reference, &actual);
            println!("{file}: mean FLIP error {mean:.5} (tolerance {TOLERANCE})");
            if mean > TOLERANCE {
                common::write_debug_png(&output_dir.join(format!("{file}-actual.png")), &actual);
                common::write_debug_png(&output_dir.join(format!("{file}-difference.png")), &heat);
                failures.push(format!("{file}: mean FLIP error {mean:.4} > {TOLERANCE}"));
            }
        }
    }
    common::finish(&gpu);
    assert!(failures.is_empty(), "reference images differ:\n{}", failures.join("\n"));
}

#[test]
fn the_metric_tells_dbs_from_typical() {
    // Guard for the tolerance: the two methods' harbor references differ by
    // far more than it.
    let dir = common::repo().join("tests/reference");
    let dbs = image::open(dir.join("harbor-dbs.png")).expect("harbor-dbs reference").to_rgb8();
    let typical = image::open(dir.join("harbor-typical.png")).expect("harbor-typical reference").to_rgb8();
    let (mean, _) = common::flip(&dbs, &typical);
    println!("harbor: DBS against typical, mean FLIP error {mean:.4}");
    assert!(mean > 3.0 * TOLERANCE, "DBS and typical differ by only {mean}");
}
