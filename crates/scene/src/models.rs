//! Reading a scene's model files: each file bounded in size, OBJ models
//! (with their MTL materials) through tobj, glTF through `super::gltf`, and
//! textures through image, with what those let through checked. A model is
//! a list of parts, each one mesh with one material, in the model's frame.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{DMat4, Vec3};

use super::{Mesh, MeshVertex, MAX_MODEL_BYTES, MAX_TEXTURE_BYTES, MAX_TEXTURE_SIDE};
use crate::error::{Error, Result};

/// What a part of a model looks like: its base colour (linear RGB), an
/// optional texture multiplying it (sRGB-encoded, as glTF and MTL store
/// them), and whether it is lit (glTF's KHR_materials_unlit: not lit).
#[derive(Clone, Debug)]
pub struct Material {
    pub colour: Vec3,
    pub texture: Option<Arc<image::RgbaImage>>,
    pub unlit: bool,
}

impl Default for Material {
    fn default() -> Material {
        Material { colour: Vec3::ONE, texture: None, unlit: false }
    }
}

/// One mesh of a model with one material, its vertices in the model's own
/// frame (a glTF node's transforms already applied).
#[derive(Clone, Debug)]
pub struct Part {
    /// What errors and captures call it: `nodes[2] 'wheel' meshes[1].primitives[0]`.
    pub name: String,
    pub mesh: Mesh,
    pub material: Material,
}

/// A camera a model file holds (glTF's cameras on nodes).
#[derive(Clone, Debug)]
pub struct ModelCamera {
    /// Its index in the file's `cameras`.
    pub index: usize,
    pub name: Option<String>,
    /// Camera to model: it looks along its own -z with +y up.
    pub transform: DMat4,
    /// The vertical field of view in radians; None for an orthographic one.
    pub fov_y: Option<f64>,
}

/// A loaded model file.
#[derive(Clone, Debug)]
pub struct Model {
    pub parts: Vec<Part>,
    pub cameras: Vec<ModelCamera>,
    /// The other files it was read from: material libraries, buffers, images.
    pub files: Vec<PathBuf>,
}

/// Whether `path` names a glTF file (`.gltf` or `.glb`) rather than an OBJ.
pub fn is_gltf(path: &Path) -> bool {
    matches!(
        path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref(),
        Some("gltf") | Some("glb")
    )
}

/// Loads a model file, glTF or OBJ by its extension.
pub fn load_model(path: &Path) -> Result<Model> {
    if !path.exists() {
        return Err(Error::input(path, "model file not found"));
    }
    if is_gltf(path) {
        return super::gltf::load_gltf(path);
    }
    let bytes = read_bounded(path, "model file", MAX_MODEL_BYTES)?;
    obj_model_from_bytes(path, bytes)
}

/// Reads and decodes a texture file, checked as every texture is.
pub(super) fn load_texture(path: &Path) -> Result<image::RgbaImage> {
    let bytes = read_bounded(path, "texture", MAX_TEXTURE_BYTES)?;
    Ok(decode_texture(path, bytes)?.to_rgba8())
}

/// Reads `path` whole, if it is a regular file of at most `limit` bytes:
/// a device, a pipe or a directory is refused before anything is read, and
/// a file that grows while it is read stops at the limit.
pub fn read_bounded(path: &Path, what: &str, limit: u64) -> Result<Vec<u8>> {
    use std::io::Read;
    let meta = std::fs::metadata(path).map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
    if !meta.is_file() {
        return Err(Error::input(path, format!("the {what} is not a regular file")));
    }
    if meta.len() > limit {
        return Err(Error::input(
            path,
            format!("the {what} is {} bytes, more than the {limit} waterline reads", meta.len()),
        ));
    }
    let file = std::fs::File::open(path).map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes).map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
    if bytes.len() as u64 > limit {
        return Err(Error::input(path, format!("the {what} grew past the {limit} bytes waterline reads")));
    }
    Ok(bytes)
}

/// Decodes a texture, refusing one whose header declares more than
/// `MAX_TEXTURE_SIDE` texels a side before any of it is decoded (a small
/// file can declare an image too large for memory).
pub(super) fn decode_texture(path: &Path, bytes: Vec<u8>) -> Result<image::DynamicImage> {
    let cannot = |e: image::ImageError| Error::input(path, format!("cannot read texture: {e}"));
    let reader = image::ImageReader::new(std::io::Cursor::new(&bytes))
        .with_guessed_format()
        .map_err(|e| Error::input(path, format!("cannot read texture: {e}")))?;
    let (width, height) = reader.into_dimensions().map_err(cannot)?;
    if width > MAX_TEXTURE_SIDE || height > MAX_TEXTURE_SIDE {
        return Err(Error::input(
            path,
            format!("texture of {width}x{height} is larger than {MAX_TEXTURE_SIDE} texels per side"),
        ));
    }
    let mut reader = image::ImageReader::new(std::io::Cursor::new(&bytes))
        .with_guessed_format()
        .map_err(|e| Error::input(path, format!("cannot read texture: {e}")))?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_TEXTURE_SIDE);
    limits.max_image_height = Some(MAX_TEXTURE_SIDE);
    // RGBA16 at the largest side, with room for the decoder's own buffers.
    limits.max_alloc = Some(2 * 8 * MAX_TEXTURE_SIDE as u64 * MAX_TEXTURE_SIDE as u64);
    reader.limits(limits);
    reader.decode().map_err(cannot)
}

/// Loads an OBJ with tobj (triangulated, one index per vertex) and checks
/// what tobj lets through: non-finite numbers, an empty model. Its parts'
/// meshes merged, materials dropped: the mesh alone.
pub fn load_obj(path: &Path) -> Result<Mesh> {
    if !path.exists() {
        return Err(Error::input(path, "model file not found"));
    }
    let bytes = read_bounded(path, "model file", MAX_MODEL_BYTES)?;
    obj_from_bytes(path, bytes)
}

/// An OBJ's `bytes`, read from `path` (which errors name and material
/// libraries are found beside), checked as `load_obj` checks them, as one mesh.
pub fn obj_from_bytes(path: &Path, bytes: Vec<u8>) -> Result<Mesh> {
    let model = obj_model_from_bytes(path, bytes)?;
    let mut mesh = Mesh { path: path.to_path_buf(), vertices: Vec::new(), indices: Vec::new() };
    for part in model.parts {
        let base = mesh.vertices.len() as u32;
        mesh.vertices.extend(part.mesh.vertices);
        mesh.indices.extend(part.mesh.indices.iter().map(|&i| base + i));
    }
    Ok(mesh)
}

/// An OBJ as a model: one part per material of its `.mtl` (the diffuse
/// colour `Kd` and texture `map_Kd`), shapes without a material in a part
/// of their own.
pub fn obj_model_from_bytes(path: &Path, bytes: Vec<u8>) -> Result<Model> {
    // A material library is read as any input is, bounded, so that one
    // naming a device cannot hang the load.
    let dir = path.parent().unwrap_or(Path::new(".")).to_path_buf();
    // tobj takes the library reader as `Fn`: what it reads is kept in cells.
    let files = std::cell::RefCell::new(Vec::new());
    let library_problem = std::cell::RefCell::new(None);
    let (models, materials) = tobj::load_obj_buf(&mut std::io::Cursor::new(bytes), &tobj::GPU_LOAD_OPTIONS, |mtl| {
        let mtl_path = dir.join(mtl);
        files.borrow_mut().push(mtl_path.clone());
        match read_bounded(&mtl_path, "material library", MAX_MODEL_BYTES) {
            Ok(text) => tobj::load_mtl_buf(&mut std::io::Cursor::new(text)),
            Err(e) => {
                *library_problem.borrow_mut() = Some(e);
                Err(tobj::LoadError::OpenFileFailed)
            }
        }
    })
    .map_err(|e| Error::input(path, format!("malformed OBJ: {e}")))?;
    let mut files = files.into_inner();
    let library_problem = library_problem.into_inner();
    // A library that cannot be read leaves its shapes without materials:
    // tobj goes on, and so does the model, with the library's problem said.
    let materials = match (materials, library_problem) {
        (Ok(materials), _) => materials,
        (Err(_), Some(problem)) => {
            log::warn!("{}: its material library is not used: {problem}", path.display());
            Vec::new()
        }
        (Err(e), None) => {
            log::warn!("{}: its material library is not used: {e}", path.display());
            Vec::new()
        }
    };
    let mut by_material: HashMap<Option<usize>, Mesh> = HashMap::new();
    let mut order = Vec::new();
    for model in &models {
        let m = &model.mesh;
        if let Some(bad) = m.positions.iter().chain(&m.normals).chain(&m.texcoords).find(|v| !v.is_finite()) {
            return Err(Error::input(
                path,
                format!("malformed OBJ: model '{}' holds the non-finite number {bad}", model.name),
            ));
        }
        let count = m.positions.len() / 3;
        if m.indices.iter().any(|&i| i as usize >= count) {
            return Err(Error::input(
                path,
                format!("malformed OBJ: model '{}' has a face index past its vertices", model.name),
            ));
        }
        let material = m.material_id.filter(|&id| id < materials.len());
        let mesh = by_material.entry(material).or_insert_with(|| {
            order.push(material);
            Mesh { path: path.to_path_buf(), vertices: Vec::new(), indices: Vec::new() }
        });
        let base = mesh.vertices.len() as u32;
        let has_normals = m.normals.len() == m.positions.len();
        let has_texcoords = m.texcoords.len() / 2 == count;
        for v in 0..count {
            mesh.vertices.push(MeshVertex {
                position: [m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]],
                normal: if has_normals {
                    [m.normals[3 * v], m.normals[3 * v + 1], m.normals[3 * v + 2]]
                } else {
                    [0.0; 3]
                },
                texcoord: if has_texcoords { [m.texcoords[2 * v], m.texcoords[2 * v + 1]] } else { [0.0; 2] },
                colour: [1.0; 3],
            });
        }
        if !has_normals {
            smooth_normals(&mut mesh.vertices[base as usize..], &m.indices);
        }
        mesh.indices.extend(m.indices.iter().map(|&i| base + i));
    }
    let mut parts = Vec::new();
    let mut textures: HashMap<PathBuf, Arc<image::RgbaImage>> = HashMap::new();
    for material in order {
        let mesh = by_material.remove(&material).expect("every material in the order has a mesh");
        if mesh.indices.is_empty() {
            continue;
        }
        let (name, material) = match material {
            None => ("(no material)".to_string(), Material::default()),
            Some(id) => {
                let m = &materials[id];
                let colour = match m.diffuse {
                    Some(kd) if kd.iter().all(|c| c.is_finite() && (0.0..=super::MAX_COLOUR as f32).contains(c)) => {
                        Vec3::from(kd)
                    }
                    Some(kd) => {
                        return Err(Error::input(
                            path,
                            format!(
                                "material '{}': Kd = {kd:?} is not a colour (finite, 0..{})",
                                m.name,
                                super::MAX_COLOUR
                            ),
                        ))
                    }
                    None => Vec3::ONE,
                };
                let texture = match &m.diffuse_texture {
                    None => None,
                    Some(t) => {
                        let texture_path = dir.join(t.trim());
                        if !texture_path.exists() {
                            return Err(Error::input(
                                path,
                                format!(
                                    "material '{}': map_Kd {}: texture file not found",
                                    m.name,
                                    texture_path.display()
                                ),
                            ));
                        }
                        files.push(texture_path.clone());
                        Some(match textures.get(&texture_path) {
                            Some(t) => t.clone(),
                            None => {
                                let image = Arc::new(load_texture(&texture_path)?);
                                textures.insert(texture_path, image.clone());
                                image
                            }
                        })
                    }
                };
                (format!("material '{}'", m.name), Material { colour, texture, unlit: false })
            }
        };
        parts.push(Part { name, mesh, material });
    }
    if parts.is_empty() {
        return Err(Error::input(path, "malformed OBJ: no faces"));
    }
    Ok(Model { parts, cameras: Vec::new(), files })
}

/// Area-weighted vertex normals for a model that has none.
pub(super) fn smooth_normals(vertices: &mut [MeshVertex], indices: &[u32]) {
    let mut sums = vec![Vec3::ZERO; vertices.len()];
    for t in indices.chunks_exact(3) {
        let p = |i: u32| Vec3::from(vertices[i as usize].position);
        let n = (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0]));
        for &i in t {
            sums[i as usize] += n;
        }
    }
    for (v, n) in vertices.iter_mut().zip(sums) {
        v.normal = n.try_normalize().unwrap_or(Vec3::Y).into();
    }
}
