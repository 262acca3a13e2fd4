//! Writes the Wavefront OBJ models used by the scenes into `assets/models/`.
//!
//! Run with `cargo run --release -p waterline-lab --example make_models`.
//! It uses `glam` for vector maths, but not the `waterline` library, so it
//! works whatever state the library is in.
//!
//! Conventions for every model: Y up, metres, unit-ish sizes (scenes scale
//! them), triangles only, counter-clockwise winding seen from outside (front
//! face), positions/normals/texture coordinates written with 4 decimals and
//! each pool (`v`, `vt`, `vn`) deduplicated separately, so faces index them
//! independently (`f v/vt/vn`).
//!
//! Before writing, every mesh is checked (see `check.rs`): no degenerate
//! triangles after rounding, vertex normals agree with the face winding, the
//! triangles form a consistently oriented manifold, and closed models are
//! watertight with a positive signed volume (outward winding).
//! Afterwards the triangle total of each scene in `assets/scenes/` is printed
//! (from its `model = "..."` lines).
//!
//! Files: `mesh.rs` (mesh type, OBJ writer), `noise.rs` (value noise),
//! `shapes.rs` (box, post, spheres, rock, seafloor), `hull.rs` (boat hull),
//! `check.rs` (the checks).

mod check;
mod hull;
mod mesh;
mod noise;
mod shapes;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::DVec3;

use mesh::Mesh;

fn main() {
    // The repository root, two folders above this crate.
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = root.join("assets/models");
    std::fs::create_dir_all(&dir).expect("create assets/models");

    let models: Vec<(&str, &str, Mesh, bool)> = vec![
        ("post", "vertical cylinder, radius 0.5, y 0..1, 24 segments, capped", shapes::make_post(24), true),
        (
            "box",
            "unit cube, -0.5..0.5 on each axis, hard normals",
            shapes::make_box(DVec3::splat(-0.5), DVec3::splat(0.5)),
            true,
        ),
        (
            "sphere",
            "UV sphere, radius 1, centred at the origin, 48 segments x 24 rings, smooth normals",
            shapes::make_sphere(48, 24),
            true,
        ),
        (
            "rock",
            "icosphere (3 subdivisions) radius ~1 with +-25% radial value noise, flattened in y",
            shapes::make_rock(),
            true,
        ),
        (
            "hull",
            "boat hull, length 1 along z (bow at +z), beam ~0.35, keel ~0.2 below the waterline y = 0, decked",
            hull::make_hull(),
            true,
        ),
        ("seafloor", "heightfield, x and z -0.5..0.5, 64 x 64 quads, y in [-1, 0]", shapes::make_seafloor(64), false),
        (
            "wall",
            "thin vertical slab, x -0.5..0.5, y 0..1, z -0.05..0.05",
            shapes::make_box(DVec3::new(-0.5, 0.0, -0.05), DVec3::new(0.5, 1.0, 0.05)),
            true,
        ),
    ];

    let mut counts: HashMap<String, usize> = HashMap::new();
    let mut total_bytes = 0;
    println!("{:<10} {:>9} {:>9} {:>9}", "model", "triangles", "positions", "bytes");
    for (name, description, mesh, closed) in &models {
        let w = mesh::write_obj(name, description, mesh);
        check::check(name, mesh, &w, *closed);
        let path = dir.join(format!("{name}.obj"));
        std::fs::write(&path, &w.text).unwrap_or_else(|e| panic!("write {}: {e}", path.display()));
        total_bytes += w.text.len();
        println!("{:<10} {:>9} {:>9} {:>9}", name, w.triangles, w.positions, w.text.len());
        counts.insert(format!("{name}.obj"), w.triangles);
    }
    println!("{:<10} {:>29}", "total", total_bytes);

    scene_totals(&root.join("assets/scenes"), &counts);
}

/// Prints each scene's triangle total, summing the models named on its
/// `model = "..."` lines (a line scan, not a TOML parse).
fn scene_totals(dir: &Path, counts: &HashMap<String, usize>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        let (mut objects, mut triangles) = (0, 0);
        for line in text.lines() {
            let line = line.trim();
            if let Some(rest) = line.strip_prefix("model") {
                let Some(value) = rest.trim_start().strip_prefix('=') else {
                    continue;
                };
                let value = value.trim().trim_matches('"');
                let name = Path::new(value).file_name().unwrap().to_string_lossy().into_owned();
                match counts.get(&name) {
                    Some(n) => {
                        objects += 1;
                        triangles += n;
                    }
                    None => println!("  {}: unknown model {value}", file.display()),
                }
            }
        }
        println!(
            "scene {}: {objects} objects, {triangles} geometry triangles",
            file.file_name().unwrap().to_string_lossy()
        );
    }
}
