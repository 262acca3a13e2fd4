//! The OBJ models in `assets/models/` (written by `cargo run --example
//! make_models`) load with tobj the way the renderer loads them, and are
//! clean: triangles only, finite values, unit normals, texture coordinates,
//! no degenerate triangles, and closed models wound outwards.

use std::path::PathBuf;

/// Every model the scenes use, and whether it is a closed solid.
const MODELS: [(&str, bool); 7] = [
    ("post.obj", true),
    ("box.obj", true),
    ("sphere.obj", true),
    ("rock.obj", true),
    ("hull.obj", true),
    ("seafloor.obj", false),
    ("wall.obj", true),
];

fn models_dir() -> PathBuf {
    crate::common::repo().join("assets/models")
}

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[test]
fn every_obj_in_assets_models_is_listed() {
    let mut found: Vec<String> = std::fs::read_dir(models_dir())
        .expect("assets/models exists: run `cargo run --example make_models`")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".obj"))
        .collect();
    found.sort();
    let mut listed: Vec<String> = MODELS.iter().map(|(n, _)| n.to_string()).collect();
    listed.sort();
    assert_eq!(found, listed);
}

#[test]
fn models_load_and_are_clean() {
    for (name, closed) in MODELS {
        let path = models_dir().join(name);
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(text.contains("cargo run --example make_models"), "{name}: header comment naming the generator");
        // Triangles only in the file itself (tobj's GPU options would
        // triangulate anything else silently).
        for line in text.lines().filter(|l| l.starts_with("f ")) {
            let corners = line.split_whitespace().count() - 1;
            assert_eq!(corners, 3, "{name}: non-triangle face `{line}`");
            assert_eq!(line.matches('/').count(), 6, "{name}: not v/vt/vn: `{line}`");
        }

        let (models, _materials) =
            tobj::load_obj(&path, &tobj::GPU_LOAD_OPTIONS).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(!models.is_empty(), "{name}: no meshes");
        let mut triangles = 0;
        let mut volume = 0.0f64;
        for model in &models {
            let m = &model.mesh;
            let n = m.positions.len() / 3;
            assert!(n > 0, "{name}: empty mesh");
            assert_eq!(m.positions.len(), 3 * n);
            assert_eq!(m.normals.len(), 3 * n, "{name}: normals missing");
            assert_eq!(m.texcoords.len(), 2 * n, "{name}: texture coordinates missing");
            assert!(m.face_arities.is_empty(), "{name}: non-triangle faces");
            assert_eq!(m.indices.len() % 3, 0, "{name}: index count");
            assert!(
                m.positions.iter().chain(&m.normals).chain(&m.texcoords).all(|x| x.is_finite()),
                "{name}: NaN or infinite value"
            );
            let p = |i: u32| {
                let i = i as usize * 3;
                [m.positions[i], m.positions[i + 1], m.positions[i + 2]]
            };
            let nrm = |i: u32| {
                let i = i as usize * 3;
                [m.normals[i], m.normals[i + 1], m.normals[i + 2]]
            };
            for i in 0..n as u32 {
                let l = dot(nrm(i), nrm(i)).sqrt();
                assert!((l - 1.0).abs() < 2e-3, "{name}: normal {i} has length {l}");
            }
            for t in m.indices.chunks_exact(3) {
                assert!(t.iter().all(|&i| (i as usize) < n), "{name}: index out of range");
                let [a, b, c] = [p(t[0]), p(t[1]), p(t[2])];
                let face = cross(sub(b, a), sub(c, a));
                assert!(dot(face, face) > 0.0, "{name}: degenerate triangle");
                // Counter-clockwise front faces agree with the vertex normals.
                for &i in t {
                    assert!(dot(face, nrm(i)) > 0.0, "{name}: winding opposes normal");
                }
                volume += dot(a, cross(b, c)) as f64 / 6.0;
                triangles += 1;
            }
            if name == "seafloor.obj" {
                assert!(m.normals.chunks_exact(3).all(|n| n[1] > 0.0), "{name}: normals up");
                assert!(
                    m.positions.chunks_exact(3).all(|p| (-1.0..=0.0).contains(&p[1])),
                    "{name}: heights in [-1, 0]"
                );
            }
        }
        if closed {
            assert!(volume > 0.0, "{name}: closed model wound inwards (volume {volume})");
        }
        let expected = match name {
            "post.obj" => Some(96),
            "box.obj" | "wall.obj" => Some(12),
            "rock.obj" => Some(1280),
            "seafloor.obj" => Some(8192),
            _ => None,
        };
        if let Some(expected) = expected {
            assert_eq!(triangles, expected, "{name}: triangle count");
        }
        assert!(triangles < 10_000, "{name}: {triangles} triangles");
    }
}
