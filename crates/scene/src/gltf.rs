//! glTF 2.0 models (`.gltf` with external or embedded buffers, and `.glb`),
//! parsed and validated by the `gltf` crate, their data read here. Every
//! read is checked before it is made, so that a bad file is an error naming
//! the file and the element (`meshes[2].primitives[0]`, `accessors[5]`),
//! never a panic: buffers that are short, accessors that run past their
//! view, indices past the vertices, non-finite numbers.
//!
//! What is drawn: the default scene's node tree (translation, rotation,
//! scale and matrices; a negative determinant flips the winding back),
//! triangle primitives, indexed or not, the base colour factor and texture
//! (PNG or JPEG), COLOR_0 and KHR_materials_unlit. Cameras on nodes can be
//! the scene's camera. Skins and morph targets are drawn in the bind pose
//! (said once per file). Refused, with the element named: other primitive
//! modes, sparse accessors, quantized positions, required extensions other
//! than KHR_materials_unlit and KHR_lights_punctual (whose lights are read and
//! not used: the scene's sun lights the model), URLs.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{DMat3, DMat4, DVec3, Vec3};
use gltf::accessor::{DataType, Dimensions};
use gltf::mesh::{Mode, Semantic};

use super::models::{decode_texture, read_bounded, Material, Model, ModelCamera, Part};
use super::{Mesh, MeshVertex, MAX_COORDINATE, MAX_MODEL_BYTES, MAX_TEXTURE_BYTES};
use crate::error::{Error, Result};

/// The deepest node tree read (a chain deeper than this is refused, so a
/// hostile file cannot make the walk's stack or matrices grow unbounded).
const MAX_NODE_DEPTH: usize = 256;

/// The required extensions waterline reads: unlit materials are drawn
/// unlit; punctual lights (which Blender's exporter marks required) are
/// read and not used, the scene's sun lighting everything, which is said.
const SUPPORTED_REQUIRED: &[&str] = &["KHR_materials_unlit", "KHR_lights_punctual"];

/// Loads the glTF or GLB file at `path` with the files it names.
pub fn load_gltf(path: &Path) -> Result<Model> {
    let bytes = read_bounded(path, "glTF file", MAX_MODEL_BYTES)?;
    gltf_from_bytes(path, &bytes)
}

/// A glTF file's `bytes`, as read from `path` (which errors name and
/// external buffers and images are found beside).
pub fn gltf_from_bytes(path: &Path, bytes: &[u8]) -> Result<Model> {
    let bad = |message: String| Error::input(path, message);
    // Required extensions first, so that one waterline lacks is named as
    // such rather than as a validation failure.
    let unchecked = gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| bad(describe(&e)))?;
    for required in unchecked.extensions_required() {
        if !SUPPORTED_REQUIRED.contains(&required) {
            return Err(bad(format!(
                "extensionsRequired names {required}, which waterline does not support (it supports {})",
                SUPPORTED_REQUIRED.join(", ")
            )));
        }
    }
    // Fuzzing found two panics in the crates, checked here first:
    // gltf-json 1.4.1's validation reads a primitive's POSITION accessor
    // before it checks that the index is in range.
    let root = unchecked.document.as_json();
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            for (semantic, index) in &primitive.attributes {
                if index.value() >= root.accessors.len() {
                    return Err(bad(format!(
                        "invalid glTF: meshes[{m}].primitives[{p}].attributes[{semantic:?}] = {} names an accessor \
                         past the file's {}",
                        index.value(),
                        root.accessors.len()
                    )));
                }
            }
        }
    }
    // And gltf 1.4.1's `Image::source` unwraps a mimeType and a uri that
    // validation lets be absent.
    for (i, image) in root.images.iter().enumerate() {
        match (&image.buffer_view, &image.uri, &image.mime_type) {
            (Some(_), _, None) => {
                return Err(bad(format!("invalid glTF: images[{i}] is in a bufferView but gives no mimeType")))
            }
            (None, None, _) => {
                return Err(bad(format!("invalid glTF: images[{i}] has neither a uri nor a bufferView")))
            }
            _ => {}
        }
    }
    let blob = unchecked.blob;
    let document = gltf::Document::from_json(unchecked.document.into_json()).map_err(|e| bad(describe(&e)))?;
    let mut reader = Reader { path, base: path.parent().unwrap_or(Path::new(".")), files: Vec::new(), buffers: vec![] };
    for buffer in document.buffers() {
        let at = format!("buffers[{}]", buffer.index());
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => blob
                .clone()
                .ok_or_else(|| bad(format!("{at} is the GLB's binary chunk, which the file does not have")))?,
            gltf::buffer::Source::Uri(uri) => reader.uri(&at, uri, "buffer", MAX_MODEL_BYTES)?,
        };
        if data.len() < buffer.length() {
            return Err(bad(format!(
                "{at} holds {} bytes, fewer than its byteLength of {}",
                data.len(),
                buffer.length()
            )));
        }
        reader.buffers.push(data);
    }

    // The node tree, each node with its world (model) transform.
    let roots: Vec<gltf::Node> = match document.default_scene().or_else(|| document.scenes().next()) {
        Some(scene) => scene.nodes().collect(),
        None => {
            let children: HashSet<usize> = document.nodes().flat_map(|n| n.children().map(|c| c.index())).collect();
            document.nodes().filter(|n| !children.contains(&n.index())).collect()
        }
    };
    let mut placed = Vec::new();
    let mut seen = HashSet::new();
    let mut stack: Vec<(gltf::Node, DMat4, usize)> = roots.into_iter().rev().map(|n| (n, DMat4::IDENTITY, 0)).collect();
    while let Some((node, parent, depth)) = stack.pop() {
        let at = format!("nodes[{}]", node.index());
        if !seen.insert(node.index()) {
            return Err(bad(format!("{at} is reached twice: the node hierarchy is not a tree")));
        }
        if depth > MAX_NODE_DEPTH {
            return Err(bad(format!("{at} is more than {MAX_NODE_DEPTH} nodes deep")));
        }
        let local = DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(f64::from)));
        if !local.is_finite() {
            return Err(bad(format!("{at}: its transform holds a NaN or infinite number")));
        }
        let world = parent * local;
        for child in node.children().collect::<Vec<_>>().into_iter().rev() {
            stack.push((child, world, depth + 1));
        }
        placed.push((node, world));
    }

    let mut parts = Vec::new();
    let mut cameras = Vec::new();
    let mut textures: HashMap<usize, Arc<image::RgbaImage>> = HashMap::new();
    let mut bind_pose = false;
    for (node, world) in &placed {
        let node_name = match node.name() {
            Some(name) => format!("nodes[{}] '{name}'", node.index()),
            None => format!("nodes[{}]", node.index()),
        };
        if let Some(camera) = node.camera() {
            let fov_y = match camera.projection() {
                gltf::camera::Projection::Perspective(p) => Some(f64::from(p.yfov())),
                gltf::camera::Projection::Orthographic(_) => None,
            };
            cameras.push(ModelCamera {
                index: camera.index(),
                name: camera.name().map(str::to_owned),
                transform: *world,
                fov_y,
            });
        }
        let Some(mesh) = node.mesh() else { continue };
        bind_pose |= node.skin().is_some();
        let linear = DMat3::from_mat4(*world);
        let determinant = linear.determinant();
        if determinant.abs() < 1e-12 || !determinant.is_finite() {
            return Err(bad(format!(
                "{node_name}: its transform is singular (a zero scale), so its mesh has no shape"
            )));
        }
        let normal_matrix = linear.inverse().transpose();
        for primitive in mesh.primitives() {
            let at = format!("meshes[{}].primitives[{}]", mesh.index(), primitive.index());
            if primitive.mode() != Mode::Triangles {
                return Err(bad(format!(
                    "{at}: mode {:?} is not supported; waterline draws triangles only",
                    primitive.mode()
                )));
            }
            bind_pose |= primitive.morph_targets().next().is_some();
            let material = primitive.material();
            let base_texture = material.pbr_metallic_roughness().base_color_texture();
            let texcoord_set = base_texture.as_ref().map_or(0, |t| t.tex_coord());

            let positions =
                primitive.get(&Semantic::Positions).ok_or_else(|| bad(format!("{at} has no POSITION attribute")))?;
            let positions = reader.floats(&at, "POSITION", &positions, &[Dimensions::Vec3], true)?;
            let count = positions.len() / 3;
            if let Some(v) = positions.iter().find(|v| f64::from(v.abs()) > MAX_COORDINATE) {
                return Err(bad(format!(
                    "{at}: POSITION holds {v:e}, beyond the {MAX_COORDINATE:.0e} m waterline renders"
                )));
            }
            let attribute = |semantic: Semantic, name: &str, dims: &[Dimensions], float_only: bool| match primitive
                .get(&semantic)
            {
                None => Ok(None),
                Some(accessor) => {
                    let values = reader.floats(&at, name, &accessor, dims, float_only)?;
                    let width = values.len() / accessor.count().max(1);
                    if accessor.count() != count {
                        return Err(bad(format!(
                            "{at}: {name} has {} elements but POSITION has {count}",
                            accessor.count()
                        )));
                    }
                    Ok(Some((values, width)))
                }
            };
            let normals = attribute(Semantic::Normals, "NORMAL", &[Dimensions::Vec3], true)?;
            let texcoords = match base_texture {
                Some(_) => {
                    let name = format!("TEXCOORD_{texcoord_set}");
                    attribute(Semantic::TexCoords(texcoord_set), &name, &[Dimensions::Vec2], false)?
                }
                None => None,
            };
            let colours = attribute(Semantic::Colors(0), "COLOR_0", &[Dimensions::Vec3, Dimensions::Vec4], false)?;
            let indexed = primitive.indices().is_some();
            let indices: Vec<u32> = match primitive.indices() {
                Some(accessor) => {
                    let values = reader.integers(&at, &accessor)?;
                    if let Some(&i) = values.iter().find(|&&i| i as usize >= count) {
                        return Err(bad(format!("{at}: index {i} is past its {count} vertices")));
                    }
                    values
                }
                None => (0..count as u32).collect(),
            };
            if !indices.len().is_multiple_of(3) {
                let what = if indexed { "indices" } else { "vertices (it has no indices)" };
                return Err(bad(format!("{at}: its {} {what} do not make whole triangles", indices.len())));
            }
            if indices.is_empty() {
                continue;
            }

            let mut vertices: Vec<MeshVertex> = (0..count)
                .map(|v| {
                    let p = world.transform_point3(DVec3::new(
                        f64::from(positions[3 * v]),
                        f64::from(positions[3 * v + 1]),
                        f64::from(positions[3 * v + 2]),
                    ));
                    let normal = normals.as_ref().map_or([0.0; 3], |(n, _)| {
                        let n = normal_matrix * DVec3::new(n[3 * v].into(), n[3 * v + 1].into(), n[3 * v + 2].into());
                        n.try_normalize().unwrap_or(DVec3::Y).as_vec3().into()
                    });
                    let texcoord = texcoords.as_ref().map_or([0.0; 2], |(t, _)| [t[2 * v], t[2 * v + 1]]);
                    let colour = colours.as_ref().map_or([1.0; 3], |(c, w)| [c[w * v], c[w * v + 1], c[w * v + 2]]);
                    MeshVertex { position: p.as_vec3().into(), normal, texcoord, colour }
                })
                .collect();
            let mut indices = indices;
            // A mirroring transform turns counter-clockwise triangles
            // clockwise; swapping two corners keeps their front faces front.
            if determinant < 0.0 {
                for t in indices.chunks_exact_mut(3) {
                    t.swap(1, 2);
                }
            }
            if normals.is_none() {
                // glTF asks for flat normals where a primitive gives none.
                (vertices, indices) = flat_shaded(&vertices, &indices);
            }
            let texture = match base_texture {
                None => None,
                Some(info) => {
                    let image = info.texture().source();
                    Some(match textures.get(&image.index()) {
                        Some(t) => t.clone(),
                        None => {
                            let t = Arc::new(reader.image(&image)?);
                            textures.insert(image.index(), t.clone());
                            t
                        }
                    })
                }
            };
            let [r, g, b, _] = material.pbr_metallic_roughness().base_color_factor();
            let colour = Vec3::new(r, g, b);
            if !colour.is_finite() || colour.min_element() < 0.0 || colour.max_element() > 1.0 {
                let index = material.index().map_or("the default material".to_string(), |i| format!("materials[{i}]"));
                return Err(bad(format!("{index}: baseColorFactor {colour} is outside 0..1")));
            }
            parts.push(Part {
                name: format!("{node_name} {at}"),
                mesh: Mesh { path: path.to_path_buf(), vertices, indices },
                material: Material { colour, texture, unlit: material.unlit() },
            });
        }
    }
    if document.lights().is_some_and(|mut lights| lights.next().is_some()) {
        log::warn!("{}: its lights are not used; the scene's sun and ambient light it", path.display());
    }
    if bind_pose {
        log::warn!("{}: its skins and morph targets are drawn in the bind pose", path.display());
    }
    if parts.is_empty() {
        return Err(bad("the file's scene holds no triangles".into()));
    }
    Ok(Model { parts, cameras, files: reader.files })
}

/// One line from the crate's error: the first validation problem with its
/// element, and how many more there are.
fn describe(e: &gltf::Error) -> String {
    match e {
        gltf::Error::Validation(problems) => {
            let (element, problem) = &problems[0];
            let more = match problems.len() {
                1 => String::new(),
                n => format!(" (and {} more problems)", n - 1),
            };
            format!("invalid glTF: {element}: {problem}{more}")
        }
        gltf::Error::Binary(e) => format!("malformed GLB: {e:?}"),
        gltf::Error::Deserialize(e) => format!("malformed glTF JSON: {e}"),
        other => format!("cannot read glTF: {}", other.to_string().replace('\n', " ")),
    }
}

/// Flat normals: each triangle its own three vertices, with its face normal.
fn flat_shaded(vertices: &[MeshVertex], indices: &[u32]) -> (Vec<MeshVertex>, Vec<u32>) {
    let mut flat = Vec::with_capacity(indices.len());
    for t in indices.chunks_exact(3) {
        let p = |i: u32| Vec3::from(vertices[i as usize].position);
        let n = (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0])).try_normalize().unwrap_or(Vec3::Y);
        for &i in t {
            flat.push(MeshVertex { normal: n.into(), ..vertices[i as usize] });
        }
    }
    let indices = (0..flat.len() as u32).collect();
    (flat, indices)
}

/// The file's data as it is read: its buffers, and the files it named.
struct Reader<'a> {
    path: &'a Path,
    base: &'a Path,
    files: Vec<PathBuf>,
    buffers: Vec<Vec<u8>>,
}

impl Reader<'_> {
    fn bad(&self, message: String) -> Error {
        Error::input(self.path, message)
    }

    /// A buffer's or an image's `uri`: a base64 data URI, or a file beside
    /// the glTF (percent-decoded), bounded to `limit` bytes.
    fn uri(&mut self, at: &str, uri: &str, what: &str, limit: u64) -> Result<Vec<u8>> {
        if let Some(data) = uri.strip_prefix("data:") {
            let Some((header, payload)) = data.split_once(',') else {
                return Err(self.bad(format!("{at}: the data URI has no ',' before its data")));
            };
            if !header.ends_with(";base64") {
                return Err(self.bad(format!("{at}: the data URI is not base64, which glTF requires")));
            }
            use base64::Engine;
            return base64::engine::general_purpose::STANDARD
                .decode(payload)
                .map_err(|e| self.bad(format!("{at}: the data URI's base64 is malformed: {e}")));
        }
        if uri.contains("://") {
            return Err(self
                .bad(format!("{at}: uri '{uri}' is a URL; waterline reads files beside the glTF and data URIs only")));
        }
        let relative = percent_decode(uri).ok_or_else(|| self.bad(format!("{at}: uri '{uri}' is malformed")))?;
        let file = self.base.join(relative);
        if !file.is_file() {
            return Err(self.bad(format!("{at}: the {what} file {} is not found", file.display())));
        }
        let bytes = read_bounded(&file, what, limit)?;
        self.files.push(file);
        Ok(bytes)
    }

    /// The bytes of `view`, checked to lie inside its buffer.
    fn view(&self, view: &gltf::buffer::View) -> Result<&[u8]> {
        let buffer = &self.buffers[view.buffer().index()];
        let end = view.offset().checked_add(view.length()).filter(|&end| end <= buffer.len());
        match end {
            Some(end) => Ok(&buffer[view.offset()..end]),
            None => Err(self.bad(format!(
                "bufferViews[{}] runs past the end of buffers[{}] ({} bytes)",
                view.index(),
                view.buffer().index(),
                buffer.len()
            ))),
        }
    }

    /// Each element of `accessor` as its components' values, its layout
    /// checked against the view it reads.
    fn elements(&self, at: &str, name: &str, accessor: &gltf::Accessor) -> Result<Vec<f64>> {
        let element = format!("{at}: {name} (accessors[{}])", accessor.index());
        if accessor.sparse().is_some() {
            return Err(self.bad(format!("{element} is sparse; waterline does not read sparse accessors")));
        }
        let Some(view) = accessor.view() else {
            return Err(self.bad(format!("{element} has no bufferView")));
        };
        let bytes = self.view(&view)?;
        let width = accessor.dimensions().multiplicity();
        let size = accessor.data_type().size();
        let element_size = width * size;
        let stride = view.stride().unwrap_or(element_size);
        if stride < element_size {
            return Err(self.bad(format!(
                "{element}: bufferViews[{}] has a byteStride of {stride}, less than the {element_size} bytes of an element",
                view.index()
            )));
        }
        let count = accessor.count();
        if count == 0 {
            return Ok(Vec::new());
        }
        let end = (count - 1)
            .checked_mul(stride)
            .and_then(|n| n.checked_add(accessor.offset()))
            .and_then(|n| n.checked_add(element_size));
        if end.is_none_or(|end| end > bytes.len()) {
            return Err(self.bad(format!(
                "{element}: its {count} elements run past the end of bufferViews[{}] ({} bytes)",
                view.index(),
                bytes.len()
            )));
        }
        let normalized = accessor.normalized();
        let mut values = Vec::with_capacity(count * width);
        for k in 0..count {
            let start = accessor.offset() + k * stride;
            for c in 0..width {
                let b = &bytes[start + c * size..start + (c + 1) * size];
                values.push(component(accessor.data_type(), b, normalized));
            }
        }
        Ok(values)
    }

    /// A vertex attribute's values as f32, of one of `dims`; `float_only`
    /// refuses integer types (quantized positions and normals).
    fn floats(
        &self,
        at: &str,
        name: &str,
        accessor: &gltf::Accessor,
        dims: &[Dimensions],
        float_only: bool,
    ) -> Result<Vec<f32>> {
        let element = format!("{at}: {name} (accessors[{}])", accessor.index());
        if !dims.contains(&accessor.dimensions()) {
            return Err(self.bad(format!("{element} is {:?}, not {dims:?}", accessor.dimensions())));
        }
        let data_type = accessor.data_type();
        // Texture coordinates and colours may be normalized integers; glTF
        // requires them to be normalized, so they are read that way.
        let allowed = data_type == DataType::F32
            || (!float_only && matches!(data_type, DataType::U8 | DataType::U16) && accessor.normalized());
        if !allowed {
            return Err(self.bad(format!(
                "{element} is {data_type:?}{}; waterline reads {}",
                if accessor.normalized() { " normalized" } else { "" },
                if float_only {
                    "32-bit floats here (no KHR_mesh_quantization)"
                } else {
                    "floats or normalized u8/u16"
                }
            )));
        }
        let values = self.elements(at, name, accessor)?;
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err(self.bad(format!("{element} holds the non-finite number {v}")));
        }
        Ok(values.into_iter().map(|v| v as f32).collect())
    }

    /// An index accessor's values: scalar u8, u16 or u32.
    fn integers(&self, at: &str, accessor: &gltf::Accessor) -> Result<Vec<u32>> {
        let element = format!("{at}: indices (accessors[{}])", accessor.index());
        let unsigned = matches!(accessor.data_type(), DataType::U8 | DataType::U16 | DataType::U32);
        if accessor.dimensions() != Dimensions::Scalar || !unsigned || accessor.normalized() {
            return Err(self.bad(format!(
                "{element} is {:?} {:?}, not scalar unsigned integers",
                accessor.dimensions(),
                accessor.data_type()
            )));
        }
        Ok(self.elements(at, "indices", accessor)?.into_iter().map(|v| v as u32).collect())
    }

    /// A base colour image: in a buffer view of the file, or a file or data
    /// URI; PNG or JPEG, decoded as every texture is (bounded in size).
    fn image(&mut self, image: &gltf::Image) -> Result<image::RgbaImage> {
        let at = format!("images[{}]", image.index());
        let (bytes, from) = match image.source() {
            gltf::image::Source::View { view, .. } => (self.view(&view)?.to_vec(), self.path.to_path_buf()),
            gltf::image::Source::Uri { uri, .. } => {
                let bytes = self.uri(&at, uri, "image", MAX_TEXTURE_BYTES)?;
                let from = if uri.starts_with("data:") {
                    self.path.to_path_buf()
                } else {
                    self.files.last().cloned().unwrap()
                };
                (bytes, from)
            }
        };
        match decode_texture(&from, bytes) {
            Ok(decoded) => Ok(decoded.to_rgba8()),
            Err(Error::Input { path, message }) => {
                Err(Error::input(self.path, format!("{at} ({}): {message}", path.display())))
            }
            Err(other) => Err(other),
        }
    }
}

/// One component's value; normalized integers map to 0..1 (or -1..1).
fn component(data_type: DataType, b: &[u8], normalized: bool) -> f64 {
    match data_type {
        DataType::I8 => {
            let v = f64::from(b[0] as i8);
            if normalized {
                (v / 127.0).max(-1.0)
            } else {
                v
            }
        }
        DataType::U8 => {
            let v = f64::from(b[0]);
            if normalized {
                v / 255.0
            } else {
                v
            }
        }
        DataType::I16 => {
            let v = f64::from(i16::from_le_bytes([b[0], b[1]]));
            if normalized {
                (v / 32767.0).max(-1.0)
            } else {
                v
            }
        }
        DataType::U16 => {
            let v = f64::from(u16::from_le_bytes([b[0], b[1]]));
            if normalized {
                v / 65535.0
            } else {
                v
            }
        }
        DataType::U32 => f64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        DataType::F32 => f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
    }
}

/// A relative URI's `%XX` escapes decoded; None for a malformed escape or
/// bytes that are not UTF-8.
fn percent_decode(uri: &str) -> Option<String> {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uris_are_percent_decoded() {
        assert_eq!(percent_decode("a%20b.bin").as_deref(), Some("a b.bin"));
        assert_eq!(percent_decode("plain.bin").as_deref(), Some("plain.bin"));
        assert_eq!(percent_decode("bad%2"), None);
        assert_eq!(percent_decode("bad%zz"), None);
    }

    #[test]
    fn normalized_components_map_to_unit_range() {
        assert_eq!(component(DataType::U8, &[255], true), 1.0);
        assert_eq!(component(DataType::I8, &[0x80], true), -1.0);
        assert_eq!(component(DataType::U16, &[0xff, 0xff], true), 1.0);
        assert_eq!(component(DataType::U16, &[2, 1], false), 258.0);
    }
}
