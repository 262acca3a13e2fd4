//! Scenes made in code, with no file: `SceneBuilder` fills in what a scene
//! file would say and the scene is checked exactly as a file's is, so an
//! error names the builder's scene and the key (`objects[0] ('post').scale`).
//!
//! ```no_run
//! use glam::DVec3;
//! use waterline_scene::{Material, Mesh, Model, SceneBuilder};
//!
//! # fn main() -> waterline_scene::Result<()> {
//! # let post = Model::from_mesh("post", Mesh::new(vec![], vec![]), Material::default());
//! let scene = SceneBuilder::new("in-code", [640, 360])
//!     .camera(DVec3::new(0.0, 1.5, 6.0), DVec3::new(0.0, 0.3, 0.0), 50.0)
//!     .wave(0.04, 3.0, 20.0)
//!     .object("post", post, DVec3::new(0.0, -2.0, 0.0), [0.0; 3], DVec3::new(0.3, 4.0, 0.3))
//!     .build()?;
//! # Ok(())
//! # }
//! ```

use std::path::{Path, PathBuf};

use glam::{DVec3, Vec3};

use super::file::{CameraFile, CameraKeyFile, ObjectFile, SceneFile, SkyFile, SunFile, WaterFile, WaveFile};
use super::models::{Material, Model, Part};
use super::{objects, Mesh, MeshVertex, Scene};
use crate::error::Result;

/// One camera keyframe: time in seconds, where the camera is and what it
/// looks at, and optionally its own vertical field of view in degrees.
#[derive(Clone, Copy, Debug)]
pub struct CameraKeyframe {
    pub time: f64,
    pub position: DVec3,
    pub target: DVec3,
    pub fov_y_degrees: Option<f64>,
}

/// The water a `SceneBuilder` starts with: harbor's (`assets/scenes/harbor.toml`)
/// without its waves.
#[derive(Clone, Copy, Debug)]
pub struct WaterSettings {
    pub height: f64,
    pub grid: [u32; 2],
    pub tile: f64,
    pub colour: Vec3,
    pub density: f64,
    pub ior: f64,
    pub typical_k: f64,
    /// None: the paper's flat water; Some(c): Gerstner waves of choppiness
    /// c displace the mesh (`water.displacement = "gerstner"`).
    pub gerstner_choppiness: Option<f64>,
    /// The wind speed in m/s that spreads the sun's glint (`water.wind_speed`);
    /// None: no glint.
    pub wind_speed: Option<f64>,
}

impl Default for WaterSettings {
    fn default() -> WaterSettings {
        WaterSettings {
            height: 0.0,
            grid: [32, 32],
            tile: 24.0,
            colour: Vec3::new(0.02, 0.12, 0.14),
            density: 0.35,
            ior: 1.333,
            typical_k: 1.2,
            gerstner_choppiness: None,
            wind_speed: None,
        }
    }
}

/// Builds a checked `Scene` in code. It starts with harbor's sun, sky and
/// water and no waves, objects or camera; `build` checks it.
pub struct SceneBuilder {
    name: PathBuf,
    file: SceneFile,
    models: Vec<(PathBuf, Model)>,
}

fn array(v: DVec3) -> [f64; 3] {
    v.to_array()
}

fn array_f32(v: Vec3) -> [f64; 3] {
    v.as_dvec3().to_array()
}

impl SceneBuilder {
    /// A scene called `name` (which its errors give as the file) rendered at
    /// `size` pixels.
    pub fn new(name: &str, size: [u32; 2]) -> SceneBuilder {
        let file = SceneFile {
            camera: CameraFile {
                position: None,
                target: None,
                from_geometry: None,
                fov_y_degrees: None,
                size,
                path: Vec::new(),
            },
            sun: SunFile { direction: [0.45, 0.65, 0.6], colour: [1.0, 0.95, 0.85], ambient: [0.25, 0.3, 0.35] },
            sky: SkyFile { zenith: [0.18, 0.35, 0.7], horizon: [0.7, 0.8, 0.9] },
            water: water_file(WaterSettings::default(), Vec::new()),
            picture: None,
            geometry: None,
            objects: Vec::new(),
        };
        SceneBuilder { name: PathBuf::from(format!("{name} (built in code)")), file, models: Vec::new() }
    }

    /// A still camera at `position` looking at `target`.
    pub fn camera(mut self, position: DVec3, target: DVec3, fov_y_degrees: f64) -> SceneBuilder {
        self.file.camera.position = Some(array(position));
        self.file.camera.target = Some(array(target));
        self.file.camera.fov_y_degrees = Some(fov_y_degrees);
        self
    }

    /// A camera that follows keyframes (as `[[camera.path]]` does), with
    /// `fov_y_degrees` where a keyframe gives none.
    pub fn camera_path(mut self, keys: &[CameraKeyframe], fov_y_degrees: f64) -> SceneBuilder {
        self.file.camera.fov_y_degrees = Some(fov_y_degrees);
        self.file.camera.path = keys
            .iter()
            .map(|k| CameraKeyFile {
                time: k.time,
                position: array(k.position),
                target: array(k.target),
                fov_y_degrees: k.fov_y_degrees,
            })
            .collect();
        self
    }

    /// The sun: the direction towards it, its colour and the ambient light.
    pub fn sun(mut self, direction: DVec3, colour: Vec3, ambient: Vec3) -> SceneBuilder {
        self.file.sun = SunFile { direction: array(direction), colour: array_f32(colour), ambient: array_f32(ambient) };
        self
    }

    /// The exposure in stops and the tone mapping of the scene's pictures
    /// (`[picture]`).
    pub fn picture(mut self, picture: crate::picture::Picture) -> SceneBuilder {
        self.file.picture = Some(super::file::PictureFile {
            exposure: Some(picture.exposure as f64),
            tone_mapping: Some(picture.tone_mapping.name().to_string()),
        });
        self
    }

    /// The sky's colour at the zenith and at the horizon.
    pub fn sky(mut self, zenith: Vec3, horizon: Vec3) -> SceneBuilder {
        self.file.sky = SkyFile { zenith: array_f32(zenith), horizon: array_f32(horizon) };
        self
    }

    /// The water, its waves kept.
    pub fn water(mut self, water: WaterSettings) -> SceneBuilder {
        let waves = std::mem::take(&mut self.file.water.waves);
        self.file.water = water_file(water, waves);
        self
    }

    /// One more sine in the height map (at most `MAX_WAVES`).
    pub fn wave(mut self, amplitude: f64, wavelength: f64, direction_degrees: f64) -> SceneBuilder {
        self.file.water.waves.push(WaveFile { amplitude, wavelength, direction_degrees });
        self
    }

    /// An object of `model` at `position`, turned by `rotation_degrees`
    /// (about x, y and z: yaw, then pitch, then roll) and scaled by `scale`.
    pub fn object(
        mut self,
        name: &str,
        model: Model,
        position: DVec3,
        rotation_degrees: [f64; 3],
        scale: DVec3,
    ) -> SceneBuilder {
        let model_path = PathBuf::from(format!("{} model {}", name, self.models.len()));
        self.models.push((model_path.clone(), model));
        self.file.objects.push(object_file(name, model_path, position, rotation_degrees, scale));
        self
    }

    /// An object whose model is read from a file (OBJ or glTF), as a scene
    /// file's `model` is.
    pub fn object_file(
        mut self,
        name: &str,
        model: &Path,
        position: DVec3,
        rotation_degrees: [f64; 3],
        scale: DVec3,
    ) -> SceneBuilder {
        self.file.objects.push(object_file(name, model.to_path_buf(), position, rotation_degrees, scale));
        self
    }

    /// The scene, checked as a scene file is.
    pub fn build(self) -> Result<Scene> {
        let mut models = objects::Models::default();
        for (path, model) in self.models {
            models.insert(&self.name, path, model)?;
        }
        Scene::from_file(&self.name, self.file, models)
    }
}

fn water_file(water: WaterSettings, waves: Vec<WaveFile>) -> WaterFile {
    WaterFile {
        height: water.height,
        centre: None,
        extent: None,
        grid: water.grid,
        tile: water.tile,
        colour: array_f32(water.colour),
        density: water.density,
        ior: water.ior,
        typical_k: water.typical_k,
        waves,
        displacement: water.gerstner_choppiness.map(|_| "gerstner".to_string()),
        choppiness: water.gerstner_choppiness,
        wind_speed: water.wind_speed,
    }
}

fn object_file(name: &str, model: PathBuf, position: DVec3, rotation_degrees: [f64; 3], scale: DVec3) -> ObjectFile {
    ObjectFile {
        name: name.to_string(),
        model,
        position: Some(array(position)),
        rotation_y_degrees: None,
        rotation_degrees: Some(rotation_degrees),
        scale: array(scale),
        colour: None,
        texture: None,
        path: Vec::new(),
    }
}

impl Mesh {
    /// A mesh made in code: `indices` three to a triangle, counter-clockwise
    /// seen from outside. Checked when the scene is built.
    pub fn new(vertices: Vec<MeshVertex>, indices: Vec<u32>) -> Mesh {
        Mesh { path: PathBuf::from("(made in code)"), vertices, indices }
    }
}

impl MeshVertex {
    /// A white vertex.
    pub fn new(position: Vec3, normal: Vec3, texcoord: [f32; 2]) -> MeshVertex {
        MeshVertex { position: position.into(), normal: normal.into(), texcoord, colour: [1.0; 3] }
    }
}

impl Model {
    /// A model of one mesh with one material.
    pub fn from_mesh(name: &str, mesh: Mesh, material: Material) -> Model {
        Model { parts: vec![Part { name: name.to_string(), mesh, material }], cameras: Vec::new(), files: Vec::new() }
    }
}
