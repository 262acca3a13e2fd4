//! glTF models: each case writes a small valid glTF (a quad standing in the
//! water, its data in `quad.bin`) and a scene naming it into the test's own
//! folder, breaks one thing, and expects one error naming the file and the
//! element. The control renders.

use serde_json::{json, Value};

use super::*;

/// The quad's buffer: four positions (x -1..1, y -1..1) and six u16 indices.
fn quad_buffer() -> Vec<u8> {
    let mut bytes = Vec::new();
    for p in [[-1.0f32, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]] {
        p.iter().for_each(|c| bytes.extend(c.to_le_bytes()));
    }
    for i in [0u16, 1, 2, 0, 2, 3] {
        bytes.extend(i.to_le_bytes());
    }
    bytes
}

fn quad_json() -> Value {
    json!({
        "asset": { "version": "2.0", "generator": "waterline tests" },
        "scene": 0,
        "scenes": [{ "nodes": [0] }],
        "nodes": [{ "mesh": 0, "name": "wall" }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 }, "indices": 1, "material": 0 }] }],
        "materials": [{ "pbrMetallicRoughness": { "baseColorFactor": [0.8, 0.3, 0.2, 1.0] } }],
        "buffers": [{ "uri": "quad.bin", "byteLength": 60 }],
        "bufferViews": [
            { "buffer": 0, "byteOffset": 0, "byteLength": 48 },
            { "buffer": 0, "byteOffset": 48, "byteLength": 12 }
        ],
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
              "min": [-1.0, -1.0, 0.0], "max": [1.0, 1.0, 0.0] },
            { "bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR" }
        ]
    })
}

/// `valid.toml` up to its object: camera, sun, sky and water.
fn valid_head() -> String {
    let valid = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(VALID)).expect("valid.toml");
    valid[..valid.find("[[objects]]").expect("valid.toml has an object")].to_string()
}

/// The unbroken quad, `quad.gltf` and `quad.bin`, in `dir`.
fn write_quad(dir: &Path) {
    std::fs::write(dir.join("quad.gltf"), serde_json::to_vec(&quad_json()).unwrap()).unwrap();
    std::fs::write(dir.join("quad.bin"), quad_buffer()).unwrap();
}

/// `valid.toml` with its object replaced by `model` (in the test's folder)
/// and `extra` appended.
fn scene_naming(model: &str, extra: &str) -> String {
    let head = valid_head();
    format!(
        "{head}[[objects]]\nname = \"wall\"\nmodel = \"{model}\"\nposition = [0.0, 0.0, 14.0]\n\
         scale = [1.0, 1.0, 1.0]\n{extra}"
    )
}

/// Writes the quad (after `edit`), the scene, and renders the scene.
fn render_gltf(test: &str, edit: impl FnOnce(&mut Value, &mut Vec<u8>), extra_scene: &str) -> Run {
    let dir = fresh_dir(test);
    let mut json = quad_json();
    let mut buffer = quad_buffer();
    edit(&mut json, &mut buffer);
    std::fs::write(dir.join("quad.gltf"), serde_json::to_vec_pretty(&json).unwrap()).unwrap();
    std::fs::write(dir.join("quad.bin"), &buffer).unwrap();
    write_and_render(test, &dir, "quad.gltf", extra_scene)
}

fn write_and_render(test: &str, dir: &Path, model: &str, extra_scene: &str) -> Run {
    std::fs::write(dir.join("scene.toml"), scene_naming(model, extra_scene)).unwrap();
    render_scene_in(test, dir)
}

/// `waterline render --scene <dir>/scene.toml --out <dir>/out.png`.
fn render_scene_in(test: &str, dir: &Path) -> Run {
    let out = dir.join("out.png");
    let output = Command::new(env!("CARGO_BIN_EXE_waterline"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .arg("render")
        .arg("--scene")
        .arg(dir.join("scene.toml"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap_or_else(|e| panic!("{test}: cannot run waterline: {e}"));
    Run { dir: dir.to_path_buf(), out, output }
}

#[test]
fn control_a_gltf_quad_renders() {
    let run = render_gltf("gltf_control", |_, _| {}, "");
    assert!(run.output.status.success(), "the control failed\n{}", run.context());
    assert!(run.out.is_file(), "{} not written\n{}", run.out.display(), run.context());
}

#[test]
fn malformed_gltf_json_is_refused() {
    let dir = fresh_dir("gltf_malformed_json");
    let text = serde_json::to_string(&quad_json()).unwrap();
    std::fs::write(dir.join("quad.gltf"), &text[..text.len() / 2]).unwrap();
    std::fs::write(dir.join("quad.bin"), quad_buffer()).unwrap();
    let run = write_and_render("gltf_malformed_json", &dir, "quad.gltf", "");
    assert_error(&run, &["quad.gltf", "malformed glTF JSON"]);
}

#[test]
fn a_truncated_glb_is_refused() {
    let dir = fresh_dir("gltf_truncated_glb");
    // A GLB header that promises more than the file holds.
    let mut glb = Vec::new();
    glb.extend(b"glTF");
    glb.extend(2u32.to_le_bytes());
    glb.extend(4096u32.to_le_bytes());
    glb.extend(200u32.to_le_bytes());
    glb.extend(b"JSON");
    glb.extend(b"{\"asset\":");
    std::fs::write(dir.join("quad.glb"), &glb).unwrap();
    let run = write_and_render("gltf_truncated_glb", &dir, "quad.glb", "");
    assert_error(&run, &["quad.glb", "GLB"]);
}

#[test]
fn a_missing_gltf_buffer_is_refused() {
    let run = render_gltf("gltf_missing_buffer", |json, _| json["buffers"][0]["uri"] = json!("gone.bin"), "");
    assert_error(&run, &["quad.gltf", "buffers[0]", "gone.bin", "not found"]);
}

#[test]
fn a_short_gltf_buffer_is_refused() {
    let run = render_gltf("gltf_short_buffer", |_, buffer| buffer.truncate(40), "");
    assert_error(&run, &["quad.gltf", "buffers[0] holds 40 bytes, fewer than its byteLength of 60"]);
}

#[test]
fn a_gltf_accessor_past_its_view_is_refused() {
    let run = render_gltf("gltf_accessor_range", |json, _| json["accessors"][0]["count"] = json!(40), "");
    assert_error(
        &run,
        &["quad.gltf", "meshes[0].primitives[0]: POSITION (accessors[0])", "run past the end of bufferViews[0]"],
    );
}

#[test]
fn a_nan_in_gltf_positions_is_refused() {
    let run = render_gltf("gltf_nan", |_, buffer| buffer[4..8].copy_from_slice(&f32::NAN.to_le_bytes()), "");
    assert_error(&run, &["quad.gltf", "meshes[0].primitives[0]: POSITION", "non-finite number NaN"]);
}

#[test]
fn a_gltf_index_past_the_vertices_is_refused() {
    let run = render_gltf("gltf_index", |_, buffer| buffer[50..52].copy_from_slice(&7u16.to_le_bytes()), "");
    assert_error(&run, &["quad.gltf", "meshes[0].primitives[0]: index 7 is past its 4 vertices"]);
}

#[test]
fn a_gltf_primitive_of_lines_is_refused() {
    let run = render_gltf("gltf_mode", |json, _| json["meshes"][0]["primitives"][0]["mode"] = json!(1), "");
    assert_error(&run, &["quad.gltf", "meshes[0].primitives[0]: mode Lines is not supported"]);
}

#[test]
fn a_gltf_index_to_nothing_is_refused() {
    let run = render_gltf("gltf_bad_index", |json, _| json["meshes"][0]["primitives"][0]["indices"] = json!(9), "");
    assert_error(&run, &["quad.gltf", "invalid glTF", "meshes[0].primitives[0].indices"]);
}

#[test]
fn a_missing_gltf_image_is_refused() {
    let run = render_gltf(
        "gltf_missing_image",
        |json, _| {
            json["images"] = json!([{ "uri": "gone.png" }]);
            json["textures"] = json!([{ "source": 0 }]);
            json["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = json!({ "index": 0 });
        },
        "",
    );
    assert_error(&run, &["quad.gltf", "images[0]", "gone.png", "not found"]);
}

#[test]
fn a_required_gltf_extension_waterline_lacks_is_refused() {
    let run = render_gltf(
        "gltf_extension",
        |json, _| {
            json["extensionsUsed"] = json!(["KHR_draco_mesh_compression"]);
            json["extensionsRequired"] = json!(["KHR_draco_mesh_compression"]);
        },
        "",
    );
    assert_error(&run, &["quad.gltf", "extensionsRequired names KHR_draco_mesh_compression"]);
}

#[test]
fn a_gltf_camera_the_file_lacks_is_refused() {
    const TEST: &str = "gltf_no_camera";
    let dir = fresh_dir(TEST);
    write_quad(&dir);
    let head = valid_head();
    let head = head.replace("position = [0.0, 3.0, 22.0]\ntarget = [0.0, 0.8, 0.0]\n", "from_geometry = 2\n");
    let scene = format!("{head}[geometry]\nmodel = \"quad.gltf\"\n");
    std::fs::write(dir.join("scene.toml"), scene).unwrap();
    let run = render_scene_in(TEST, &dir);
    assert_error(&run, &["scene.toml", "camera.from_geometry = Index(2)", "has no such camera", "it has: none"]);
}

#[test]
fn an_object_given_two_rotations_is_refused() {
    let run = render_gltf(
        "gltf_two_rotations",
        |_, _| {},
        "rotation_y_degrees = 10.0\nrotation_degrees = [0.0, 10.0, 0.0]\n",
    );
    assert_error(&run, &["scene.toml", "objects[0] ('wall').rotation_y_degrees and", "both given"]);
}

#[test]
fn a_skinned_model_named_twice_is_said_once_to_be_drawn_in_its_bind_pose() {
    const TEST: &str = "gltf_bind_pose";
    let dir = fresh_dir(TEST);
    let fox = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gltf/kiss3d/Fox.glb");
    assert!(fox.is_file(), "{} is missing: scripts/setup.sh fetches it", fox.display());
    let second = format!(
        "\n[[objects]]\nname = \"fox-2\"\nmodel = {:?}\nposition = [2.0, 0.0, 12.0]\nscale = [0.01, 0.01, 0.01]\n",
        fox.display().to_string()
    );
    let head = valid_head();
    let scene = format!(
        "{head}[[objects]]\nname = \"fox-1\"\nmodel = {:?}\nposition = [0.0, 0.0, 14.0]\nscale = [0.01, 0.01, 0.01]\n{second}",
        fox.display().to_string()
    );
    std::fs::write(dir.join("scene.toml"), scene).unwrap();
    let run = render_scene_in(TEST, &dir);
    assert!(run.output.status.success(), "the foxes failed\n{}", run.context());
    let said = run.stderr().lines().filter(|l| l.contains("Fox.glb") && l.contains("bind pose")).count();
    assert_eq!(said, 1, "the bind pose is said {said} times\n{}", run.context());
}

/// Two panics fuzzing found in the gltf crates, refused before they are
/// reached: an image in a buffer view with no mimeType, and a POSITION
/// naming an accessor the file does not have.
#[test]
fn gltf_inputs_that_panicked_the_gltf_crate_are_refused() {
    let run = render_gltf(
        "gltf_image_mime",
        |json, _| {
            json["images"] = json!([{ "bufferView": 0 }]);
            json["textures"] = json!([{ "source": 0 }]);
            json["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = json!({ "index": 0 });
        },
        "",
    );
    assert_error(&run, &["quad.gltf", "images[0] is in a bufferView but gives no mimeType"]);
    let run = render_gltf(
        "gltf_position_index",
        |json, _| json["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = json!(7),
        "",
    );
    assert_error(&run, &["quad.gltf", "meshes[0].primitives[0].attributes", "names an accessor past the file's 2"]);
}

#[test]
fn a_rotation_beside_a_path_is_refused_naming_the_key_given() {
    const TEST: &str = "gltf_rotation_path";
    let dir = fresh_dir(TEST);
    write_quad(&dir);
    let head = valid_head();
    for key in ["rotation_y_degrees = 10.0", "rotation_degrees = [0.0, 10.0, 0.0]"] {
        let object = format!(
            "[[objects]]\nname = \"wall\"\nmodel = \"quad.gltf\"\nscale = [1.0, 1.0, 1.0]\n{key}\n\
             [[objects.path]]\ntime = 0.0\nposition = [0.0, 0.0, 14.0]\n"
        );
        std::fs::write(dir.join("scene.toml"), format!("{head}{object}")).unwrap();
        let run = render_scene_in(TEST, &dir);
        let named = key.split(' ').next().unwrap();
        assert_error(
            &run,
            &["scene.toml", &format!("objects[0] ('wall').{named} is given beside objects[0] ('wall').path")],
        );
    }
}
