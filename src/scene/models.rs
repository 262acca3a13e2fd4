//! Reading a scene's files: each one bounded in size, OBJ models through
//! tobj and textures through image, with what those let through checked.

use std::path::Path;

use glam::Vec3;

use super::{Mesh, MeshVertex, MAX_MODEL_BYTES, MAX_TEXTURE_SIDE};
use crate::error::{Error, Result};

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
/// what tobj lets through: non-finite numbers, an empty model.
pub fn load_obj(path: &Path) -> Result<Mesh> {
    if !path.exists() {
        return Err(Error::input(path, "model file not found"));
    }
    let bytes = read_bounded(path, "model file", MAX_MODEL_BYTES)?;
    obj_from_bytes(path, bytes)
}

/// An OBJ's `bytes`, read from `path` (which errors name and material
/// libraries are found beside), checked as `load_obj` checks them.
pub fn obj_from_bytes(path: &Path, bytes: Vec<u8>) -> Result<Mesh> {
    // Materials are not used; a material library is still read as any
    // input is, bounded, so that one naming a device cannot hang the load.
    let dir = path.parent().unwrap_or(Path::new(".")).to_path_buf();
    let (models, _materials) = tobj::load_obj_buf(&mut std::io::Cursor::new(bytes), &tobj::GPU_LOAD_OPTIONS, |mtl| {
        let mtl_path = dir.join(mtl);
        match read_bounded(&mtl_path, "material library", MAX_MODEL_BYTES) {
            Ok(text) => tobj::load_mtl_buf(&mut std::io::Cursor::new(text)),
            Err(_) => Err(tobj::LoadError::OpenFileFailed),
        }
    })
    .map_err(|e| Error::input(path, format!("malformed OBJ: {e}")))?;
    let mut vertices = Vec::new();
    let mut indices = Vec::new();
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
        let base = vertices.len() as u32;
        let has_normals = m.normals.len() == m.positions.len();
        let has_texcoords = m.texcoords.len() / 2 == count;
        for v in 0..count {
            vertices.push(MeshVertex {
                position: [m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]],
                normal: if has_normals {
                    [m.normals[3 * v], m.normals[3 * v + 1], m.normals[3 * v + 2]]
                } else {
                    [0.0; 3]
                },
                texcoord: if has_texcoords { [m.texcoords[2 * v], m.texcoords[2 * v + 1]] } else { [0.0; 2] },
            });
        }
        if !has_normals {
            smooth_normals(&mut vertices[base as usize..], &m.indices);
        }
        indices.extend(m.indices.iter().map(|&i| base + i));
    }
    if indices.is_empty() {
        return Err(Error::input(path, "malformed OBJ: no faces"));
    }
    Ok(Mesh { path: path.to_path_buf(), vertices, indices })
}

/// Area-weighted vertex normals for a model that has none.
fn smooth_normals(vertices: &mut [MeshVertex], indices: &[u32]) {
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
