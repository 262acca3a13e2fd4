//! glTF and OBJ models as users bring them. Real files written by others
//! (`scripts/fetch-gltf-samples.sh` puts them in `tests/data/gltf/`; see
//! `tests/data/gltf-licences.md`) each stand half in the water, rendered
//! with DBS under validation and compared with committed references (FLIP);
//! at the base of one, DBS's contact-line gap is at most a tenth of
//! typical's. Negative scales, cameras, OBJ materials and full rotations
//! are checked where the answer is known.

use crate::common;

use std::path::{Path, PathBuf};

use glam::DVec3;
use waterline::output::colour_image;
use waterline::scene::{load_model, Scene};
use waterline::Method;

const SIZE: [u32; 2] = [256, 192];
/// As for the bundled scenes' references (tests/reference_images.rs).
const TOLERANCE: f32 = 0.01;

fn sample(file: &str) -> PathBuf {
    let path = common::repo().join("tests/data/gltf").join(file);
    assert!(
        path.is_file(),
        "{} is missing: scripts/setup.sh fetches it (scripts/fetch-gltf-samples.sh)",
        path.display()
    );
    path
}

/// The model's bounds in its own frame.
fn model_bounds(path: &Path) -> (DVec3, DVec3) {
    let model = load_model(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut min = DVec3::splat(f64::INFINITY);
    let mut max = DVec3::splat(f64::NEG_INFINITY);
    for v in model.parts.iter().flat_map(|p| &p.mesh.vertices) {
        let p = DVec3::from(v.position.map(f64::from));
        min = min.min(p);
        max = max.max(p);
    }
    (min, max)
}

/// A scene with `model` scaled to `height` metres and standing with its
/// middle at the water line, 8 m in front of a camera 1.5 m up; `extra` is
/// appended to the object's table.
fn standing_in_water(name: &str, model: &Path, height: f64, extra: &str) -> Scene {
    let (min, max) = model_bounds(model);
    let scale = height / (max.y - min.y);
    let centre = (min + max) * 0.5 * scale;
    let position = [-centre.x, -centre.y, -8.0 - centre.z];
    let text = common::scene_header([0.0, 1.5, 0.0], [0.0, 0.2, -8.0], SIZE)
        + &common::water(common::HARBOR_WAVES)
        + &format!(
            "[[objects]]\nname = \"{name}\"\nmodel = {:?}\nposition = {position:?}\nscale = [{scale}, {scale}, {scale}]\n{extra}",
            model.display().to_string()
        );
    common::inline_scene(name, &text)
}

/// Each real file, at a height that suits it, turned so its front shows.
const SAMPLES: &[(&str, &str, f64, &str)] = &[
    ("cube-classic", "easy-gltf/cube_classic.gltf", 2.0, "rotation_degrees = [0.0, 30.0, 0.0]\n"),
    ("cube-glb", "easy-gltf/cube.glb", 2.0, "rotation_degrees = [0.0, 20.0, 0.0]\n"),
    ("head", "easy-gltf/head.glb", 2.5, ""),
    ("box-textured", "kiss3d/BoxTextured.glb", 2.0, "rotation_degrees = [0.0, 35.0, 0.0]\n"),
    ("box-animated", "kiss3d/BoxAnimated.glb", 2.0, "rotation_degrees = [0.0, 25.0, 0.0]\n"),
    ("fox", "kiss3d/Fox.glb", 2.0, "rotation_degrees = [0.0, 60.0, 0.0]\n"),
    ("morph-cube", "kiss3d/AnimatedMorphCube.glb", 2.0, "rotation_degrees = [10.0, 30.0, 0.0]\n"),
];

#[test]
fn real_gltf_files_stand_in_the_water_as_their_references_show() {
    let bless = std::env::var("WATERLINE_BLESS").map(|v| v == "1").unwrap_or(false);
    let reference_dir = common::repo().join("tests/reference");
    let output_dir = common::repo().join("tests/output");
    let gpu = common::gpu();
    let mut failures = Vec::new();
    for &(name, file, height, extra) in SAMPLES {
        let scene = standing_in_water(name, &sample(file), height, extra);
        let renderer = common::render(&gpu, &scene, Method::DBS, false);
        let colour = renderer.read_colour(&gpu).expect("colour");
        drop(renderer);
        common::assert_finite(&colour);
        let actual = colour_image(&colour);
        let reference_path = reference_dir.join(format!("gltf-{name}-dbs.png"));
        if bless {
            actual.save(&reference_path).expect("write reference");
            continue;
        }
        let Ok(reference) = image::open(&reference_path) else {
            common::write_debug_png(&output_dir.join(format!("gltf-{name}-actual.png")), &actual);
            failures
                .push(format!("{name}: no reference at {} (WATERLINE_BLESS=1 writes it)", reference_path.display()));
            continue;
        };
        let mean = waterline_lab::stats::flip_mean(&reference.to_rgb8(), &actual) as f32;
        println!("{name} ({file}): mean FLIP error {mean:.5} against its reference");
        if mean > TOLERANCE {
            common::write_debug_png(&output_dir.join(format!("gltf-{name}-actual.png")), &actual);
            failures.push(format!("{name}: mean FLIP error {mean:.4} > {TOLERANCE}"));
        }
    }
    common::finish(&gpu);
    assert!(failures.is_empty(), "glTF renders differ from their references:\n{}", failures.join("\n"));
}

#[test]
fn dbs_closes_the_gap_at_the_base_of_a_gltf_model() {
    let scene =
        standing_in_water("box-gap", &sample("kiss3d/BoxTextured.glb"), 2.0, "rotation_degrees = [0.0, 35.0, 0.0]\n");
    let gpu = common::gpu();
    let counts = common::gap_counts(&gpu, &scene, &[Method::TYPICAL, Method::DBS], "box");
    common::finish(&gpu);
    let ((band, typical), (_, dbs)) = (counts[0], counts[1]);
    assert!(band > 100, "the band along the waterline has only {band} pixels");
    assert!(typical > 50, "typical leaves only {typical} gap pixels: the scene does not show the artefact");
    assert!(dbs * 10 <= typical, "DBS samples sky at {dbs} pixels, typical at {typical}: more than a tenth");
}

#[test]
fn a_real_file_with_lines_and_points_is_refused_naming_the_primitive() {
    let path = sample("easy-gltf/complete.glb");
    let e = load_model(&path).expect_err("complete.glb has line and point primitives").to_string();
    assert!(e.contains("complete.glb") && e.contains("meshes[0].primitives[0]: mode Lines"), "{e}");
}

#[test]
fn skins_and_morph_targets_load_in_the_bind_pose() {
    for file in ["kiss3d/Fox.glb", "kiss3d/AnimatedMorphCube.glb"] {
        let model = load_model(&sample(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        let triangles: usize = model.parts.iter().map(|p| p.mesh.triangle_count()).sum();
        assert!(triangles > 10, "{file}: {triangles} triangles");
    }
}

#[test]
fn a_gltf_camera_is_the_scene_camera() {
    // Blender's camera: the node 'Camera' at (7.36, 4.96, 6.93), turned to
    // look at the cube at the origin, its lens under a -90 degree child.
    let model = sample("easy-gltf/cube_classic.gltf");
    let text = common::scene_header([0.0, 1.0, 0.0], [0.0, 0.0, -1.0], SIZE).replace(
        "position = [0.0, 1.0, 0.0]\ntarget = [0.0, 0.0, -1.0]\nfov_y_degrees = 50.0\n",
        "from_geometry = 0\n",
    ) + &common::water("")
        + &format!("[geometry]\nmodel = {:?}\nposition = [0.0, 0.0, 0.0]\n", model.display().to_string());
    assert!(text.contains("from_geometry"), "the header's camera lines changed: {text}");
    let scene = common::inline_scene("gltf-camera", &text);
    let c = scene.camera;
    assert!((c.position - DVec3::new(7.3589, 4.9583, 6.9258)).length() < 1e-3, "{:?}", c.position);
    let forward = (c.target - c.position).normalize();
    let to_cube = (-c.position).normalize();
    assert!(forward.dot(to_cube) > 0.99, "the camera looks along {forward}, the cube is along {to_cube}");
    // Blender's default 50 mm lens on a 36 mm sensor, 16:9: yfov 0.3985 rad.
    assert!((c.fov_y - 0.3985).abs() < 0.01, "yfov {}", c.fov_y);
}

/// Writes a glTF of one asymmetric wedge under a node with `node_scale`,
/// its positions multiplied by `vertex_scale`, and returns its path.
fn wedge(dir: &Path, name: &str, node_scale: [f32; 3], vertex_scale: [f32; 3]) -> PathBuf {
    let corners: [[f32; 3]; 4] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.5, 0.0], [0.2, 0.3, 0.8]];
    let mut bytes = Vec::new();
    for c in corners {
        for k in 0..3 {
            bytes.extend((c[k] * vertex_scale[k]).to_le_bytes());
        }
    }
    // Counter-clockwise seen from outside, for the unmirrored wedge; a
    // mirrored copy of the vertices gets the opposite order.
    let mut faces = [[0u16, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
    if vertex_scale.iter().product::<f32>() < 0.0 {
        faces.iter_mut().for_each(|f| f.swap(1, 2));
    }
    faces.iter().flatten().for_each(|i| bytes.extend(i.to_le_bytes()));
    let min: Vec<f32> =
        (0..3).map(|k| corners.iter().map(|c| c[k] * vertex_scale[k]).fold(f32::MAX, f32::min)).collect();
    let max: Vec<f32> =
        (0..3).map(|k| corners.iter().map(|c| c[k] * vertex_scale[k]).fold(f32::MIN, f32::max)).collect();
    let json = serde_json::json!({
        "asset": { "version": "2.0" },
        "scenes": [{ "nodes": [0] }],
        "nodes": [{ "children": [1], "scale": node_scale }, { "mesh": 0 }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 }, "indices": 1 }] }],
        "buffers": [{ "byteLength": bytes.len(), "uri": format!("data:application/octet-stream;base64,{}",
            base64::Engine::encode(&base64::engine::general_purpose::STANDARD, &bytes)) }],
        "bufferViews": [
            { "buffer": 0, "byteOffset": 0, "byteLength": 48 },
            { "buffer": 0, "byteOffset": 48, "byteLength": 24 }
        ],
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": min, "max": max },
            { "bufferView": 1, "componentType": 5123, "count": 12, "type": "SCALAR" }
        ]
    });
    let path = dir.join(format!("{name}.gltf"));
    std::fs::write(&path, serde_json::to_vec(&json).unwrap()).unwrap();
    path
}

#[test]
fn a_negative_node_scale_draws_the_mirror_image_outside_in() {
    // The same mirrored wedge twice: once by a node scale of -1 in x, once
    // with its vertices mirrored in the file. With back faces culled, a
    // winding left unflipped would show the wedge's inside.
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("gltf-negative-scale");
    std::fs::create_dir_all(&dir).unwrap();
    let by_node = wedge(&dir, "by-node", [-1.0, 1.0, 1.0], [1.0, 1.0, 1.0]);
    let by_vertices = wedge(&dir, "by-vertices", [1.0, 1.0, 1.0], [-1.0, 1.0, 1.0]);
    let unmirrored = wedge(&dir, "unmirrored", [1.0, 1.0, 1.0], [1.0, 1.0, 1.0]);
    let gpu = common::gpu();
    let mut images = Vec::new();
    for path in [&by_node, &by_vertices, &unmirrored] {
        let text = common::scene_header([0.0, 1.5, 3.0], [0.0, 0.5, 0.0], SIZE)
            + &common::water("")
            + &format!(
                "[[objects]]\nname = \"wedge\"\nmodel = {:?}\nposition = [0.0, -0.4, 0.0]\nscale = [1.5, 1.5, 1.5]\n\
                 rotation_degrees = [0.0, 200.0, 0.0]\n",
                path.display().to_string()
            );
        let scene = common::inline_scene("wedge", &text);
        let renderer = common::render(&gpu, &scene, Method::DBS, false);
        images.push(colour_image(&renderer.read_colour(&gpu).expect("colour")));
    }
    common::finish(&gpu);
    let same = common::mean_abs_difference(&images[0], &images[1]);
    let other = common::mean_abs_difference(&images[0], &images[2]);
    println!("mirrored by the node against mirrored in the file: {same:.4}; against unmirrored: {other:.4}");
    assert!(same < 0.01, "the node-mirrored wedge differs from the file-mirrored one by {same}");
    assert!(
        other > 10.0 * same.max(0.01),
        "the mirrored and unmirrored wedges look alike ({other}): the test sees nothing"
    );
}

#[test]
fn obj_materials_and_full_rotations_are_read() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("obj-materials");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("two.obj"),
        "mtllib two.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nusemtl red\nf 1 2 3\nusemtl blue\nf 1 3 4\n",
    )
    .unwrap();
    std::fs::write(dir.join("two.mtl"), "newmtl red\nKd 0.8 0.1 0.1\nnewmtl blue\nKd 0.1 0.2 0.9\n").unwrap();
    let model = load_model(&dir.join("two.obj")).expect("two.obj");
    let colours: Vec<[f32; 3]> = model.parts.iter().map(|p| p.material.colour.to_array()).collect();
    assert_eq!(colours, vec![[0.8, 0.1, 0.1], [0.1, 0.2, 0.9]]);
    assert_eq!(model.files, vec![dir.join("two.mtl")]);

    // Turned 90 degrees about x (pitch): the triangle's +y corner goes to +z.
    let text = common::scene_header([0.0, 3.0, 10.0], [0.0, 0.0, 0.0], SIZE)
        + &common::water("")
        + &format!(
            "[[objects]]\nname = \"two\"\nmodel = {:?}\nposition = [0.0, 1.0, 0.0]\nscale = [1.0, 1.0, 1.0]\n\
             rotation_degrees = [90.0, 0.0, 0.0]\ncolour = [0.5, 1.0, 1.0]\n",
            dir.join("two.obj").display().to_string()
        );
    let scene = common::inline_scene("two", &text);
    assert_eq!(scene.objects.len(), 2, "one object per material");
    assert_eq!(scene.objects[0].colour.to_array(), [0.4, 0.1, 0.1], "the scene's colour tints the material's");
    let b = &scene.objects[0].bounds;
    let flat_at_one = (b.min.y - 1.0).abs() < 1e-6 && (b.max.y - 1.0).abs() < 1e-6;
    assert!((b.max.z - 1.0).abs() < 1e-6 && flat_at_one, "the turned triangle's bounds: {b:?}");
}

/// A glTF of one triangle (0,0,0) (1,0,0) (0,1,0) facing +z, with a
/// COLOR_0, texture coordinates, a JPEG base colour texture of `texel` and
/// an unlit material, no indices; `edit` changes it before it is written.
fn triangle(dir: &Path, name: &str, texel: [u8; 3], edit: impl FnOnce(&mut serde_json::Value)) -> PathBuf {
    let mut jpeg = Vec::new();
    image::RgbImage::from_pixel(8, 8, image::Rgb(texel))
        .write_to(&mut std::io::Cursor::new(&mut jpeg), image::ImageFormat::Jpeg)
        .expect("encode a JPEG");
    let mut bytes = Vec::new();
    let floats: [f32; 24] = [
        0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, // POSITION
        1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, // COLOR_0: red, green, blue corners
        0.0, 0.0, 1.0, 0.0, 0.0, 1.0, // TEXCOORD_0
    ];
    floats.iter().for_each(|f| bytes.extend(f.to_le_bytes()));
    let image_offset = bytes.len();
    bytes.extend(&jpeg);
    let mut json = serde_json::json!({
        "asset": { "version": "2.0" },
        "extensionsUsed": ["KHR_materials_unlit"],
        "scenes": [{ "nodes": [0] }],
        "nodes": [{ "mesh": 0 }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0, "COLOR_0": 1, "TEXCOORD_0": 2 }, "material": 0 }] }],
        "materials": [{
            "pbrMetallicRoughness": { "baseColorFactor": [0.5, 1.0, 1.0, 1.0], "baseColorTexture": { "index": 0 } },
            "extensions": { "KHR_materials_unlit": {} }
        }],
        "textures": [{ "source": 0 }],
        "images": [{ "bufferView": 3, "mimeType": "image/jpeg" }],
        "buffers": [{ "byteLength": bytes.len(), "uri": format!("data:application/octet-stream;base64,{}",
            base64::Engine::encode(&base64::engine::general_purpose::STANDARD, &bytes)) }],
        "bufferViews": [
            { "buffer": 0, "byteOffset": 0, "byteLength": 36 },
            { "buffer": 0, "byteOffset": 36, "byteLength": 36 },
            { "buffer": 0, "byteOffset": 72, "byteLength": 24 },
            { "buffer": 0, "byteOffset": image_offset, "byteLength": jpeg.len() }
        ],
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 0.0] },
            { "bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3" },
            { "bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC2" }
        ]
    });
    edit(&mut json);
    let path = dir.join(format!("{name}.gltf"));
    std::fs::write(&path, serde_json::to_vec(&json).unwrap()).unwrap();
    path
}

#[test]
fn jpeg_textures_vertex_colours_unlit_materials_and_unindexed_triangles_are_read() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("gltf-features");
    std::fs::create_dir_all(&dir).unwrap();
    let model = load_model(&triangle(&dir, "triangle", [200, 40, 40], |_| {})).expect("the triangle loads");
    assert_eq!(model.parts.len(), 1);
    let part = &model.parts[0];
    assert_eq!(part.mesh.triangle_count(), 1, "three vertices without indices are one triangle");
    let colours: Vec<[f32; 3]> = part.mesh.vertices.iter().map(|v| v.colour).collect();
    assert_eq!(colours, vec![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], "COLOR_0");
    // No NORMAL: the flat normal glTF asks for, +z for this winding.
    assert!(part.mesh.vertices.iter().all(|v| v.normal == [0.0, 0.0, 1.0]), "{:?}", part.mesh.vertices[0].normal);
    assert!(part.material.unlit, "KHR_materials_unlit");
    assert_eq!(part.material.colour.to_array(), [0.5, 1.0, 1.0]);
    let texture = part.material.texture.as_ref().expect("the JPEG base colour texture");
    let [r, g, b, _] = texture.get_pixel(4, 4).0;
    assert!(r.abs_diff(200) < 8 && g.abs_diff(40) < 8 && b.abs_diff(40) < 8, "the JPEG decodes to ({r}, {g}, {b})");

    let lit = load_model(&triangle(&dir, "lit", [200, 40, 40], |json| {
        json["materials"][0].as_object_mut().unwrap().remove("extensions");
    }))
    .expect("the lit triangle loads");
    assert!(!lit.parts[0].material.unlit);
}

#[test]
fn an_unlit_gltf_material_shows_its_colour_unshaded() {
    // A white, unlit triangle facing the camera shows the texture's colour
    // as it is, whatever the sun; the same triangle lit is shaded.
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("gltf-unlit");
    std::fs::create_dir_all(&dir).unwrap();
    let white_corners = |json: &mut serde_json::Value| {
        json["meshes"][0]["primitives"][0]["attributes"].as_object_mut().unwrap().remove("COLOR_0");
        json["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = serde_json::json!([1.0, 1.0, 1.0, 1.0]);
    };
    let unlit = triangle(&dir, "unlit", [128, 128, 128], white_corners);
    let lit = triangle(&dir, "lit", [128, 128, 128], |json| {
        white_corners(json);
        json["materials"][0].as_object_mut().unwrap().remove("extensions");
    });
    let gpu = common::gpu();
    let mut centre = Vec::new();
    for path in [&unlit, &lit] {
        let text = common::scene_header([0.0, 1.0, 3.0], [0.0, 1.0, 0.0], [64, 64])
            + &common::water("")
            + &format!(
                "[[objects]]\nname = \"triangle\"\nmodel = {:?}\nposition = [-1.0, 0.5, 0.0]\nscale = [3.0, 3.0, 3.0]\n",
                path.display().to_string()
            );
        let scene = common::inline_scene("unlit", &text);
        let renderer = common::render(&gpu, &scene, Method::DBS, false);
        let colour = renderer.read_colour(&gpu).expect("colour");
        centre.push(colour.texels[(36 * 64 + 24) as usize]);
    }
    common::finish(&gpu);
    // sRGB 128 is 0.2158 linear; the JPEG may move it by a level or two.
    let [r, g, b, _] = centre[0];
    println!("unlit centre {:?}, lit centre {:?}", centre[0], centre[1]);
    assert!((r - 0.2158).abs() < 0.01 && (g - r).abs() < 0.005 && (b - r).abs() < 0.005, "unlit: {:?}", centre[0]);
    assert!((centre[1][0] - r).abs() > 0.02, "the lit triangle looks the same as the unlit one: {:?}", centre[1]);
}

#[test]
fn an_obj_material_texture_is_read() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("obj-texture");
    std::fs::create_dir_all(&dir).unwrap();
    image::RgbImage::from_pixel(4, 4, image::Rgb([10, 200, 30])).save(dir.join("green.png")).unwrap();
    std::fs::write(
        dir.join("t.obj"),
        "mtllib t.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl g\nf 1/1 2/2 3/3\n",
    )
    .unwrap();
    std::fs::write(dir.join("t.mtl"), "newmtl g\nKd 1 1 1\nmap_Kd green.png\n").unwrap();
    let model = load_model(&dir.join("t.obj")).expect("t.obj");
    let texture = model.parts[0].material.texture.as_ref().expect("map_Kd");
    assert_eq!(texture.get_pixel(1, 1).0, [10, 200, 30, 255]);
    assert!(model.files.contains(&dir.join("green.png")), "{:?}", model.files);
}
