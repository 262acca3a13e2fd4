//! The scene file's objects placed: each `[[objects]]` entry and the
//! `[geometry]` file become one scene object per part of their model (a
//! glTF primitive, or an OBJ material), all moved by the entry's transform
//! and path. A model file is read once however often it is named.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{DMat4, DQuat, DVec3, Vec3};

use super::check::{colour, finite, finite3, interval, object_path, rotation};
use super::file::{CameraChoice, GeometryFile, ObjectFile};
use super::models::{load_model, load_texture, Model};
use super::path::{self, ObjectPath};
use super::{Bounds, Camera, Mesh, Object, MAX_COORDINATE};
use crate::error::{Error, Result};

/// What the scene's objects were made of.
#[derive(Default)]
pub(super) struct Placed {
    pub meshes: Vec<Mesh>,
    pub objects: Vec<Object>,
    /// Every file read besides the scene file and the models themselves.
    pub files: Vec<PathBuf>,
}

/// The model files read so far, and the meshes made of their parts (a
/// part drawn mirrored, by a transform with a negative determinant, has its
/// winding flipped in a mesh of its own).
#[derive(Default)]
pub(super) struct Models {
    by_path: HashMap<PathBuf, Arc<Model>>,
    meshes: HashMap<(PathBuf, usize, bool), usize>,
    textures: HashMap<PathBuf, Arc<image::RgbaImage>>,
    placed: Placed,
}

/// An entry's placement: the transform the scene file gives it, and its
/// path if it moves.
struct Placement {
    name: String,
    transform: DMat4,
    path: Option<ObjectPath>,
    tint: Vec3,
    texture: Option<Arc<image::RgbaImage>>,
}

impl Models {
    /// Gives a model made in code the name `model_path`, after checking
    /// what a file's loader would: finite vertices, indices within them,
    /// whole triangles.
    pub(super) fn insert(&mut self, scene_path: &Path, model_path: PathBuf, model: Model) -> Result<()> {
        let bad = |message: String| Error::input(scene_path, message);
        if model.parts.is_empty() {
            return Err(bad(format!("{}: the model has no parts", model_path.display())));
        }
        for part in &model.parts {
            let at = format!("{} part '{}'", model_path.display(), part.name);
            let m = &part.mesh;
            if m.indices.is_empty() || !m.indices.len().is_multiple_of(3) {
                return Err(bad(format!("{at}: {} indices do not make whole triangles", m.indices.len())));
            }
            if let Some(&i) = m.indices.iter().find(|&&i| i as usize >= m.vertices.len()) {
                return Err(bad(format!("{at}: index {i} is past its {} vertices", m.vertices.len())));
            }
            let finite = |v: &super::MeshVertex| {
                v.position.iter().chain(&v.normal).chain(&v.texcoord).chain(&v.colour).all(|c| c.is_finite())
            };
            if !m.vertices.iter().all(finite) {
                return Err(bad(format!("{at}: a vertex holds a NaN or infinite number")));
            }
            let c = part.material.colour;
            if !c.is_finite() || c.min_element() < 0.0 || c.max_element() > super::MAX_COLOUR as f32 {
                return Err(bad(format!("{at}: the material's colour {c} is outside 0..{}", super::MAX_COLOUR)));
            }
        }
        self.by_path.insert(model_path, Arc::new(model));
        Ok(())
    }

    /// The model at `model_path`, read once.
    fn model(&mut self, model_path: &Path) -> Result<Arc<Model>> {
        if let Some(model) = self.by_path.get(model_path) {
            return Ok(model.clone());
        }
        let model = Arc::new(load_model(model_path)?);
        self.placed.files.extend(model.files.iter().cloned());
        self.by_path.insert(model_path.to_path_buf(), model.clone());
        Ok(model)
    }

    /// The camera `choice` of the geometry file, placed by the geometry's
    /// transform; `fov_y` (radians) replaces the file's field of view.
    pub(super) fn geometry_camera(
        &mut self,
        scene_path: &Path,
        geometry: Option<&GeometryFile>,
        choice: &CameraChoice,
        fov_y: Option<f64>,
    ) -> Result<Camera> {
        let bad = |message: String| Error::input(scene_path, message);
        let Some(geometry) = geometry else {
            return Err(bad(
                "camera.from_geometry names a camera of [geometry], but the scene has no [geometry]".into()
            ));
        };
        let (model_path, transform) = geometry_placement(scene_path, geometry)?;
        let model = self.model(&model_path)?;
        let camera = model
            .cameras
            .iter()
            .find(|c| match choice {
                CameraChoice::Index(i) => c.index == *i,
                CameraChoice::Name(name) => c.name.as_deref() == Some(name.as_str()),
            })
            .ok_or_else(|| {
                let have: Vec<String> = model
                    .cameras
                    .iter()
                    .map(|c| match &c.name {
                        Some(name) => format!("{} '{name}'", c.index),
                        None => c.index.to_string(),
                    })
                    .collect();
                bad(format!(
                    "camera.from_geometry = {choice:?}: {} has no such camera on its scene's nodes (it has: {})",
                    model_path.display(),
                    if have.is_empty() { "none".to_string() } else { have.join(", ") }
                ))
            })?;
        let world = transform * camera.transform;
        let position = world.transform_point3(DVec3::ZERO);
        let forward = world.transform_vector3(DVec3::NEG_Z).try_normalize().ok_or_else(|| {
            bad(format!("camera.from_geometry: cameras[{}]'s node has a singular transform", camera.index))
        })?;
        let fov_y = match (fov_y, camera.fov_y) {
            (Some(fov), _) => fov,
            (None, Some(fov)) => fov,
            (None, None) => {
                return Err(bad(format!(
                    "camera.from_geometry: cameras[{}] of {} is orthographic; waterline renders perspective views \
                     (give camera.fov_y_degrees to use its placement)",
                    camera.index,
                    model_path.display()
                )))
            }
        };
        if !(1.0..=170.0).contains(&fov_y.to_degrees()) {
            return Err(bad(format!(
                "camera.from_geometry: cameras[{}]'s yfov ({:.1} deg) is outside 1..170",
                camera.index,
                fov_y.to_degrees()
            )));
        }
        // glTF cameras may roll; the scene's camera keeps +y up.
        Ok(Camera { position, target: position + forward, fov_y })
    }

    /// Places `[[objects]]` entry `i`; `path_bounds` grows by where it moves.
    pub(super) fn place_object(
        &mut self,
        scene_path: &Path,
        i: usize,
        o: &ObjectFile,
        path_bounds: &mut Bounds,
    ) -> Result<()> {
        let base = scene_path.parent().unwrap_or(Path::new("."));
        let bad = |message: String| Error::input(scene_path, message);
        let field = |f: &str| format!("objects[{i}] ('{}').{f}", o.name);
        let scale = finite3(scene_path, &field("scale"), o.scale)?;
        if scale.abs().min_element() < 1e-9 {
            return Err(bad(format!("{} = {:?} has a zero component", field("scale"), o.scale)));
        }
        if o.rotation_y_degrees.is_some() && o.rotation_degrees.is_some() {
            return Err(bad(format!(
                "{} and {} are both given: give one (rotation_degrees turns about every axis)",
                field("rotation_y_degrees"),
                field("rotation_degrees")
            )));
        }
        let object_path = object_path(scene_path, &field("path"), &o.path, scale)?;
        let turned = o.rotation_y_degrees.is_some() || o.rotation_degrees.is_some();
        let (position, rotation) = match (&object_path, o.position) {
            (Some(_), Some(_)) => return Err(bad(beside_path(&field("position"), &field("path")))),
            (Some(_), None) if turned => {
                let key = if o.rotation_y_degrees.is_some() { "rotation_y_degrees" } else { "rotation_degrees" };
                return Err(bad(beside_path(&field(key), &field("path"))));
            }
            (Some(p), None) => (p.keys[0].position, p.keys[0].rotation),
            (None, Some(position)) => {
                let rotation = match (o.rotation_y_degrees, o.rotation_degrees) {
                    (Some(y), _) => {
                        DQuat::from_rotation_y(finite(scene_path, &field("rotation_y_degrees"), y)?.to_radians())
                    }
                    (None, Some(degrees)) => rotation(scene_path, &field("rotation_degrees"), degrees)?,
                    (None, None) => DQuat::IDENTITY,
                };
                (finite3(scene_path, &field("position"), position)?, rotation)
            }
            (None, None) => {
                return Err(bad(format!(
                    "{}: give the object a position, or a path ([[objects.path]] keyframes)",
                    field("position")
                )))
            }
        };
        let tint = match o.colour {
            Some(c) => colour(scene_path, &field("colour"), c)?,
            None => Vec3::ONE,
        };
        if o.model.as_os_str().is_empty() {
            return Err(bad(format!("{} is empty: name an OBJ or glTF file", field("model"))));
        }
        let model_path = base.join(&o.model);
        if !model_path.exists() && !self.by_path.contains_key(&model_path) {
            return Err(bad(format!("{} = {}: model file not found", field("model"), model_path.display())));
        }
        let texture = match &o.texture {
            None => None,
            Some(t) => Some(self.texture(&base.join(t))?),
        };
        let placement = Placement {
            name: o.name.clone(),
            transform: DMat4::from_scale_rotation_translation(scale, rotation, position),
            path: object_path,
            tint,
            texture,
        };
        self.place(scene_path, &model_path, placement, &field("path"), &field("position/scale"), path_bounds)
    }

    /// Places the `[geometry]` file's whole scene.
    pub(super) fn place_geometry(&mut self, scene_path: &Path, geometry: &GeometryFile) -> Result<()> {
        let (model_path, transform) = geometry_placement(scene_path, geometry)?;
        let placement = Placement { name: "geometry".into(), transform, path: None, tint: Vec3::ONE, texture: None };
        self.place(scene_path, &model_path, placement, "geometry", "geometry.position/scale", &mut Bounds::empty())
    }

    /// A texture file the scene names, read once.
    fn texture(&mut self, texture_path: &Path) -> Result<Arc<image::RgbaImage>> {
        if let Some(t) = self.textures.get(texture_path) {
            return Ok(t.clone());
        }
        self.placed.files.push(texture_path.to_path_buf());
        let texture = Arc::new(load_texture(texture_path)?);
        self.textures.insert(texture_path.to_path_buf(), texture.clone());
        Ok(texture)
    }

    fn place(
        &mut self,
        scene_path: &Path,
        model_path: &Path,
        placement: Placement,
        path_key: &str,
        reach_key: &str,
        path_bounds: &mut Bounds,
    ) -> Result<()> {
        let bad = |message: String| Error::input(scene_path, message);
        let model = self.model(model_path)?;
        let mut local = Bounds::empty();
        for part in &model.parts {
            for v in &part.mesh.vertices {
                local.include(DVec3::from(v.position.map(f64::from)));
            }
        }
        if let Some(object_path) = &placement.path {
            // Over the path: the model's own bounds moved (conservative for
            // a turning object), each sample within reach.
            let times: Vec<f64> = object_path.keys.iter().map(|k| k.time).collect();
            for (k, t) in path::sample_times(&times) {
                let moved = object_path.at(t);
                let mut sampled = Bounds::empty();
                local.corners().iter().for_each(|&c| sampled.include(moved.transform_point3(c)));
                let reach = sampled.min.abs().max(sampled.max.abs()).max_element();
                if reach.is_nan() || reach > MAX_COORDINATE {
                    return Err(bad(format!(
                        "{}: at t = {t:.3} s the object reaches {reach:.3e} m from the origin, beyond the \
                         {MAX_COORDINATE:.0e} m waterline renders",
                        interval(path_key, &times, k)
                    )));
                }
                path_bounds.union(&sampled);
            }
        }
        // A mirroring placement (a negative scale) draws every part with its
        // winding flipped, so that back faces stay culled.
        let mirrored = placement.transform.determinant() < 0.0;
        let single = model.parts.len() == 1;
        for (k, part) in model.parts.iter().enumerate() {
            let key = (model_path.to_path_buf(), k, mirrored);
            let mesh = match self.meshes.get(&key) {
                Some(&m) => m,
                None => {
                    let mut mesh = part.mesh.clone();
                    if mirrored {
                        mesh.indices.chunks_exact_mut(3).for_each(|t| t.swap(1, 2));
                    }
                    self.placed.meshes.push(mesh);
                    self.meshes.insert(key, self.placed.meshes.len() - 1);
                    self.placed.meshes.len() - 1
                }
            };
            let mut bounds = Bounds::empty();
            for v in &part.mesh.vertices {
                bounds.include(placement.transform.transform_point3(DVec3::from(v.position.map(f64::from))));
            }
            // Written as "not within" so that a NaN reach is refused too.
            let reach = bounds.min.abs().max(bounds.max.abs()).max_element();
            if reach.is_nan() || reach > MAX_COORDINATE {
                return Err(bad(format!(
                    "{reach_key} reaches {reach:.3e} m from the origin, beyond the {MAX_COORDINATE:.0e} m waterline \
                     renders"
                )));
            }
            self.placed.objects.push(Object {
                name: if single { placement.name.clone() } else { format!("{} {}", placement.name, part.name) },
                mesh,
                transform: placement.transform,
                colour: placement.tint * part.material.colour,
                texture: placement.texture.clone().or_else(|| part.material.texture.clone()),
                unlit: part.material.unlit,
                bounds,
                path: placement.path.clone(),
            });
        }
        Ok(())
    }

    pub(super) fn finish(self) -> Placed {
        self.placed
    }
}

fn beside_path(key: &str, path_key: &str) -> String {
    format!("{key} is given beside {path_key}: give the object one or the other")
}

/// The geometry file's path and transform.
fn geometry_placement(scene_path: &Path, g: &GeometryFile) -> Result<(PathBuf, DMat4)> {
    let base = scene_path.parent().unwrap_or(Path::new("."));
    if g.model.as_os_str().is_empty() {
        return Err(Error::input(scene_path, "geometry.model is empty: name a glTF or OBJ file"));
    }
    let model_path = base.join(&g.model);
    if !model_path.exists() {
        return Err(Error::input(
            scene_path,
            format!("geometry.model = {}: model file not found", model_path.display()),
        ));
    }
    let position = finite3(scene_path, "geometry.position", g.position.unwrap_or([0.0; 3]))?;
    let rotation = rotation(scene_path, "geometry.rotation_degrees", g.rotation_degrees.unwrap_or([0.0; 3]))?;
    let scale = finite3(scene_path, "geometry.scale", g.scale.unwrap_or([1.0; 3]))?;
    if scale.abs().min_element() < 1e-9 {
        return Err(Error::input(scene_path, format!("geometry.scale = {scale} has a zero component")));
    }
    Ok((model_path, DMat4::from_scale_rotation_translation(scale, rotation, position)))
}
