//! Fuzzing on stable Rust: the scene, OBJ and glTF loaders are fed inputs made by
//! mutating the bundled files (lines dropped, repeated or swapped, numbers
//! replaced by extremes, bytes flipped, the text cut short). Every input
//! must give a scene or an error whose message names the file, never a
//! panic. CI runs a short budget (`PROPTEST_CASES` sets another).

use std::path::{Path, PathBuf};

use proptest::prelude::*;
use waterline::scene::{gltf_from_bytes, obj_from_bytes, Scene};

fn repo() -> PathBuf {
    crate::common::repo()
}

/// Numbers that break naive parsing or arithmetic.
const EXTREMES: &[&str] =
    &["nan", "inf", "-inf", "1e308", "-1e308", "1e-320", "0", "-0.0", "4294967296", "-1", "1e39", "\"x\"", "[]"];

/// One mutation of `text`.
#[derive(Clone, Debug)]
enum Mutation {
    DropLine(usize),
    RepeatLine(usize),
    SwapLines(usize, usize),
    ReplaceNumber(usize, usize),
    FlipByte(usize, u8),
    Truncate(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<usize>().prop_map(Mutation::DropLine),
        any::<usize>().prop_map(Mutation::RepeatLine),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::ReplaceNumber(a, b)),
        (any::<usize>(), any::<u8>()).prop_map(|(a, b)| Mutation::FlipByte(a, b)),
        any::<usize>().prop_map(Mutation::Truncate),
    ]
}

fn apply(bytes: &[u8], mutations: &[Mutation]) -> Vec<u8> {
    let mut bytes = bytes.to_vec();
    for m in mutations {
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
        let n = lines.len().max(1);
        match *m {
            Mutation::DropLine(i) if !lines.is_empty() => {
                lines.remove(i % n);
            }
            Mutation::RepeatLine(i) if !lines.is_empty() => {
                let line = lines[i % n].clone();
                lines.insert(i % n, line);
            }
            Mutation::SwapLines(a, b) if !lines.is_empty() => lines.swap(a % n, b % n),
            Mutation::ReplaceNumber(i, e) => {
                // The i-th run of digits becomes an extreme.
                let mut runs = Vec::new();
                let mut start = None;
                for (k, c) in text.char_indices() {
                    match (c.is_ascii_digit() || c == '.', start) {
                        (true, None) => start = Some(k),
                        (false, Some(s)) => {
                            runs.push((s, k));
                            start = None;
                        }
                        _ => {}
                    }
                }
                if let Some(&(s, k)) = runs.get(i % runs.len().max(1)) {
                    bytes = format!("{}{}{}", &text[..s], EXTREMES[e % EXTREMES.len()], &text[k..]).into_bytes();
                }
                continue;
            }
            Mutation::FlipByte(i, b) if !bytes.is_empty() => {
                let at = i % bytes.len();
                bytes[at] ^= b | 1;
                continue;
            }
            Mutation::Truncate(i) => {
                bytes.truncate(i % (bytes.len() + 1));
                continue;
            }
            _ => continue,
        }
        bytes = (lines.join("\n") + "\n").into_bytes();
    }
    bytes
}

/// Cases per test: 300 in CI, `PROPTEST_CASES` for a longer run.
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(300)
}

/// The valid scene of `tests/data/bad/` (one post), so that a case is fast.
fn valid_scene() -> (PathBuf, Vec<u8>) {
    let path = repo().join("tests/data/bad/valid.toml");
    let bytes = std::fs::read(&path).expect("read valid.toml");
    (path, bytes)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_scenes_give_a_scene_or_an_error(mutations in proptest::collection::vec(mutation(), 1..4)) {
        let (path, bytes) = valid_scene();
        let mutated = apply(&bytes, &mutations);
        let text = String::from_utf8_lossy(&mutated);
        match Scene::from_toml(&path, &text) {
            Ok(scene) => prop_assert!(!scene.objects.is_empty() || !text.contains("[[objects]]")),
            Err(e) => {
                let message = e.to_string();
                prop_assert!(!message.is_empty());
                prop_assert!(message.contains("valid.toml") || message.contains("assets/models/"), "{message}");
            }
        }
    }

    /// A scene with a camera path and a moving boat: mutated, it loads or
    /// is refused naming the file; one that loads has its camera above the
    /// water, finite, at every time the loader samples, and every moving
    /// object's transform finite there.
    #[test]
    fn mutated_paths_give_a_scene_or_an_error(mutations in proptest::collection::vec(mutation(), 1..4)) {
        let path = repo().join("tests/data/paths.toml");
        let bytes = std::fs::read(&path).expect("read paths.toml");
        let mutated = apply(&bytes, &mutations);
        let text = String::from_utf8_lossy(&mutated);
        match Scene::from_toml(&path, &text) {
            Ok(scene) => {
                if let Some(camera_path) = &scene.camera_path {
                    let times: Vec<f64> = camera_path.keys.iter().map(|k| k.time).collect();
                    for (_, t) in waterline::scene::path::sample_times(&times) {
                        let camera = scene.camera_at(t);
                        prop_assert!(camera.problem(scene.water.height, scene.water.crest()).is_none(), "t = {t}: {camera:?}");
                    }
                }
                for object in scene.objects.iter().filter(|o| o.path.is_some()) {
                    let object_path = object.path.as_ref().expect("a path");
                    let times: Vec<f64> = object_path.keys.iter().map(|k| k.time).collect();
                    for (_, t) in waterline::scene::path::sample_times(&times) {
                        prop_assert!(object_path.at(t).is_finite(), "{} at t = {t}", object.name);
                    }
                }
            }
            Err(e) => {
                let message = e.to_string();
                prop_assert!(message.contains("paths.toml") || message.contains("assets/models/"), "{message}");
            }
        }
    }

    #[test]
    fn mutated_objs_give_a_mesh_or_an_error(
        model in prop_oneof![Just("post"), Just("sphere"), Just("hull"), Just("rock")],
        mutations in proptest::collection::vec(mutation(), 1..4),
    ) {
        let path = repo().join("assets/models").join(format!("{model}.obj"));
        let bytes = std::fs::read(&path).expect("read the model");
        let mutated = apply(&bytes, &mutations);
        match obj_from_bytes(Path::new(&path), mutated) {
            Ok(mesh) => {
                prop_assert!(mesh.indices.iter().all(|&i| (i as usize) < mesh.vertices.len()));
                prop_assert!(mesh.vertices.iter().all(|v| v.position.iter().all(|c| c.is_finite())));
            }
            Err(e) => prop_assert!(e.to_string().contains(&format!("{model}.obj")), "{e}"),
        }
    }

    /// Real glTF files (`scripts/fetch-gltf-samples.sh`), their JSON and
    /// GLB chunks mutated: a model or an error naming the file, never a
    /// panic; a model's indices stay within its vertices.
    #[test]
    fn mutated_gltf_files_give_a_model_or_an_error(
        file in prop_oneof![Just("easy-gltf/cube_classic.gltf"), Just("kiss3d/BoxTextured.glb"), Just("easy-gltf/cube.glb")],
        mutations in proptest::collection::vec(mutation(), 1..4),
    ) {
        let path = repo().join("tests/data/gltf").join(file);
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e} (scripts/setup.sh fetches it)", path.display()));
        let mutated = apply(&bytes, &mutations);
        match gltf_from_bytes(&path, &mutated) {
            Ok(model) => {
                for part in &model.parts {
                    prop_assert!(part.mesh.indices.iter().all(|&i| (i as usize) < part.mesh.vertices.len()));
                    prop_assert!(part.mesh.vertices.iter().all(|v| v.position.iter().all(|c| c.is_finite())));
                }
            }
            Err(e) => {
                let name = Path::new(file).file_name().unwrap().to_string_lossy().into_owned();
                prop_assert!(e.to_string().contains(&name), "{e}");
            }
        }
    }
}
