//! waterline's scenes: a TOML file naming OBJ models (loaded with tobj) and glTF models
//! (with gltf) with transforms and materials, the water, the camera, the sun
//! and the sky. Everything a
//! file says is checked here, so that the renderer only sees sane numbers:
//! each problem is an error naming the file (and the line, for TOML).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{DMat4, DVec2, DVec3, Vec3};

pub mod error;
pub mod optics;
pub mod picture;

pub use error::{Error, Result};

mod bounds;
mod builder;
mod check;
mod file;
mod gltf;
mod models;
mod objects;
pub mod path;
mod water;

pub use self::gltf::{gltf_from_bytes, load_gltf};
pub use bounds::{cover, Bounds};
pub use builder::{CameraKeyframe, SceneBuilder, WaterSettings};
use check::{camera_path, check_size, colour, finite, finite3, interval};
use file::{parse_scene_file, value_line};
pub use models::{
    is_gltf, load_model, load_obj, obj_from_bytes, obj_model_from_bytes, read_bounded, Material, Model, ModelCamera,
    Part,
};
use path::{CameraPath, ObjectPath};
use water::GRAVITY;
pub use water::{Displacement, Water, Wave, MAX_SLOPE, MAX_WAVES, MAX_WIND_SPEED};

// ---------------------------------------------------------------------------
// The checked scene.

/// A viewpoint: where the camera is, what it looks at, its vertical field
/// of view (radians). The output size is the renderer's, not the camera's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub position: DVec3,
    pub target: DVec3,
    pub fov_y: f64,
}

impl Camera {
    /// What makes this camera unusable over water at `water_height`, if
    /// anything: the checks the scene file's camera passes, for cameras
    /// given frame by frame.
    pub fn problem(&self, water_height: f64, crest: f64) -> Option<String> {
        let finite = self.position.is_finite() && self.target.is_finite() && self.fov_y.is_finite();
        if !finite {
            return Some("the camera has a NaN or infinite position, target or field of view".into());
        }
        if !(1.0..=170.0).contains(&self.fov_y.to_degrees()) {
            return Some(format!("the camera's field of view ({:.1} deg) is outside 1..170", self.fov_y.to_degrees()));
        }
        let look = self.target - self.position;
        if look.length() < 1e-9 {
            return Some("the camera's target is its position: the view has no direction".into());
        }
        if look.normalize().y.abs() > 0.9999 {
            return Some("the camera looks straight up or down: the view's up direction is undefined".into());
        }
        if self.position.abs().max_element() > MAX_COORDINATE || self.target.abs().max_element() > MAX_COORDINATE {
            return Some(format!("the camera reaches beyond the {MAX_COORDINATE:.0e} m waterline renders"));
        }
        self.height_problem(water_height, crest)
    }

    /// What is wrong with the camera's height over water at `water_height`
    /// whose waves rise up to `crest` above it (0 for flat water): on,
    /// under, or within `MIN_CAMERA_HEIGHT` of the highest crest.
    fn height_problem(&self, water_height: f64, crest: f64) -> Option<String> {
        (self.position.y - water_height - crest < MIN_CAMERA_HEIGHT).then(|| {
            if crest > 0.0 {
                format!(
                    "the camera (y = {}) is under the displaced waves' highest crest (y = {}), or less than \
                     {MIN_CAMERA_HEIGHT:e} m above it; waterline renders from above the water: raise the camera or \
                     lower the waves' amplitudes",
                    self.position.y,
                    water_height + crest
                )
            } else {
                format!(
                    "the camera (y = {}) is on or under the water (y = {water_height}), or less than \
                     {MIN_CAMERA_HEIGHT:e} m above it; waterline renders from above the water",
                    self.position.y
                )
            }
        })
    }
}

#[derive(Clone, Debug)]
pub struct Sun {
    /// Unit vector towards the sun.
    pub direction: Vec3,
    pub colour: Vec3,
    pub ambient: Vec3,
}

#[derive(Clone, Debug)]
pub struct Sky {
    pub zenith: Vec3,
    pub horizon: Vec3,
}

/// Vertex of a scene mesh as the GPU reads it.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct MeshVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub texcoord: [f32; 2],
    /// Linear RGB multiplying the material's colour (glTF's COLOR_0; white
    /// for models without vertex colours).
    pub colour: [f32; 3],
}

/// One mesh: an OBJ (its shapes of one material merged) or a glTF
/// primitive, in its model's frame.
#[derive(Clone, Debug)]
pub struct Mesh {
    pub path: PathBuf,
    pub vertices: Vec<MeshVertex>,
    pub indices: Vec<u32>,
}

impl Mesh {
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }
}

#[derive(Clone, Debug)]
pub struct Object {
    pub name: String,
    pub mesh: usize,
    /// Object to world.
    pub transform: DMat4,
    /// Linear RGB: the scene file's colour times the model's base colour.
    pub colour: Vec3,
    /// Shared by the objects that use it (a model's parts), uploaded once.
    pub texture: Option<Arc<image::RgbaImage>>,
    /// Drawn with its colour as it is, without the sun (KHR_materials_unlit).
    pub unlit: bool,
    /// World-space bounds of the transformed mesh.
    pub bounds: Bounds,
    /// Where the object moves over time; `transform` and `bounds` are then
    /// its path's start.
    pub path: Option<ObjectPath>,
}

#[derive(Clone, Debug)]
pub struct Scene {
    pub path: PathBuf,
    pub name: String,
    pub camera: Camera,
    /// The output size, width and height in pixels (`camera.size` in the file).
    pub size: [u32; 2],
    pub sun: Sun,
    pub sky: Sky,
    pub water: Water,
    /// The exposure and tone mapping its pictures are shown with.
    pub picture: picture::Picture,
    pub meshes: Vec<Mesh>,
    pub objects: Vec<Object>,
    /// The other files the scene was read from: textures, material
    /// libraries, glTF buffers and images.
    pub files: Vec<PathBuf>,
    /// The camera over time; `camera` is then its start.
    pub camera_path: Option<CameraPath>,
    /// Bounds of the water under the camera and of the moving objects,
    /// over their paths (as sampled by the loader's check); empty when
    /// nothing moves.
    pub path_bounds: Bounds,
}

/// The largest scene file read, in bytes.
pub const MAX_SCENE_BYTES: u64 = 16 << 20;
/// The largest model (OBJ or MTL) file read, in bytes.
pub const MAX_MODEL_BYTES: u64 = 1 << 30;
/// The largest texture file read, in bytes.
pub const MAX_TEXTURE_BYTES: u64 = 256 << 20;
/// The largest colour component a scene may give (HDR: a sun may be bright).
pub const MAX_COLOUR: f64 = 1.0e4;
/// The largest typical constant, in main-view uv per unit of N'.xz: N'.xz
/// is below 1, so beyond this every lookup leaves the map.
pub const MAX_TYPICAL_K: f64 = 100.0;

/// The nearest the near plane comes to the eye, metres: with reverse Z in
/// f32 a micrometre costs no depth precision.
pub const MIN_NEAR_PLANE: f64 = 1e-6;
/// The lowest a camera may be above the water, metres: twice the nearest
/// near plane, so that the near plane (half the camera's height) never
/// cuts the water off. Below it the picture lost water: at 3e-7 m, 3 968
/// of 6 784 water pixels showed; at 1e-6 m and up, all of them
/// (tests/camera_heights.rs sweeps from here up).
pub const MIN_CAMERA_HEIGHT: f64 = 2.0 * MIN_NEAR_PLANE;

/// The largest output side the command line and scenes accept.
pub const MAX_OUTPUT_SIDE: u32 = 16384;
/// The largest texture side a scene may use.
pub const MAX_TEXTURE_SIDE: u32 = 8192;
/// Coordinates beyond this many metres from the origin are refused: the host
/// works in f64, but eye-relative f32 positions and the squared distances the
/// shaders form must stay far from f32's range (3.4e38).
pub const MAX_COORDINATE: f64 = 1.0e9;

impl Scene {
    /// This scene over other water (the trade-off's wave sweeps), checked as
    /// a scene file's is: the waves' limits (`Water::wave_problem`) and the
    /// camera's height over the highest crest, along its path too.
    pub fn with_water(&self, water: Water) -> Result<Scene> {
        let bad = |message: String| Error::input(&self.path, message);
        if let Some(problem) = water.wave_problem() {
            return Err(bad(problem));
        }
        if let Some(problem) = self.camera.height_problem(water.height, water.crest()) {
            return Err(bad(problem));
        }
        if let Some(camera_path) = &self.camera_path {
            let times: Vec<f64> = camera_path.keys.iter().map(|k| k.time).collect();
            for (i, t) in path::sample_times(&times) {
                if let Some(problem) = camera_path.at(t).problem(water.height, water.crest()) {
                    return Err(bad(format!("{}: at t = {t:.3} s, {problem}", interval("camera.path", &times, i))));
                }
            }
        }
        Ok(Scene { water, ..self.clone() })
    }

    /// Every file the scene was read from: the scene file, its models and
    /// its textures (outputs must never replace one).
    pub fn inputs(&self) -> Vec<PathBuf> {
        let mut paths = vec![self.path.clone()];
        paths.extend(self.meshes.iter().map(|m| m.path.clone()));
        paths.extend(self.files.iter().cloned());
        paths
    }

    /// Loads and checks a scene file and every model and texture it names.
    pub fn load(path: &Path) -> Result<Scene> {
        let bytes = read_bounded(path, "scene file", MAX_SCENE_BYTES)?;
        let text = String::from_utf8(bytes).map_err(|_| Error::input(path, "the scene file is not UTF-8 text"))?;
        Scene::from_toml(path, &text)
    }

    /// Parses scene text; `path` names the file in errors and resolves the
    /// model and texture paths, which are relative to it. An error about a
    /// value names the value's key and its line.
    pub fn from_toml(path: &Path, text: &str) -> Result<Scene> {
        Scene::from_checked_toml(path, text).map_err(|e| match e {
            Error::Input { path: p, message } if p == path && !message.starts_with("line ") => {
                match value_line(text, &message) {
                    Some(line) => Error::Input { path: p, message: format!("line {line}: {message}") },
                    None => Error::Input { path: p, message },
                }
            }
            other => other,
        })
    }

    fn from_checked_toml(path: &Path, text: &str) -> Result<Scene> {
        let file = parse_scene_file(path, text)?;
        Scene::from_file(path, file, objects::Models::default())
    }

    /// The scene `file` describes, every value checked; `models` holds the
    /// models given in code (`SceneBuilder`), the rest are read from files.
    fn from_file(path: &Path, file: file::SceneFile, mut models: objects::Models) -> Result<Scene> {
        let bad = |message: String| Error::input(path, message);

        let fov_degrees = match file.camera.fov_y_degrees {
            Some(degrees) => Some(finite(path, "camera.fov_y_degrees", degrees)?),
            None if file.camera.from_geometry.is_some() => None,
            None => {
                return Err(bad("camera.fov_y_degrees is missing: give the camera's vertical field of view".into()))
            }
        };
        if let Some(degrees) = fov_degrees.filter(|d| !(1.0..=170.0).contains(d)) {
            return Err(bad(format!("camera.fov_y_degrees = {degrees} is outside 1..170")));
        }
        let fov_y = fov_degrees.map(f64::to_radians);
        let size = file.camera.size;
        check_size(path, "camera.size", size)?;
        let camera_path = match fov_y {
            Some(fov_y) => camera_path(path, &file.camera, fov_y)?,
            None => None,
        };
        let camera = match &file.camera.from_geometry {
            Some(_)
                if file.camera.position.is_some() || file.camera.target.is_some() || !file.camera.path.is_empty() =>
            {
                return Err(bad(
                    "camera.from_geometry is given beside camera.position, camera.target or camera.path: give the \
                     camera one of them"
                        .into(),
                ))
            }
            Some(choice) => models.geometry_camera(path, file.geometry.as_ref(), choice, fov_y)?,
            None => match (&camera_path, file.camera.position, file.camera.target) {
                (Some(_), Some(_), _) | (Some(_), _, Some(_)) => return Err(bad(
                    "camera.position and camera.target are given beside camera.path: give the camera one or the other"
                        .into(),
                )),
                (Some(camera_path), None, None) => camera_path.at(camera_path.span().0),
                (None, Some(position), Some(target)) => Camera {
                    position: finite3(path, "camera.position", position)?,
                    target: finite3(path, "camera.target", target)?,
                    fov_y: fov_y.expect("the field of view is required without from_geometry"),
                },
                (None, _, _) => {
                    return Err(bad(
                        "camera: give position and target, a path ([[camera.path]] keyframes), or from_geometry".into(),
                    ))
                }
            },
        };
        if (camera.target - camera.position).length() < 1e-9 {
            return Err(bad("camera.target is the camera position: the view has no direction".into()));
        }
        let forward = (camera.target - camera.position).normalize();
        if forward.y.abs() > 0.9999 {
            return Err(bad("camera looks straight up or down: the view's up direction is undefined".into()));
        }

        let sun_direction = finite3(path, "sun.direction", file.sun.direction)?;
        if sun_direction.length() < 1e-9 {
            return Err(bad("sun.direction is zero".into()));
        }
        let sun = Sun {
            direction: sun_direction.normalize().as_vec3(),
            colour: colour(path, "sun.colour", file.sun.colour)?,
            ambient: colour(path, "sun.ambient", file.sun.ambient)?,
        };
        let sky = Sky {
            zenith: colour(path, "sky.zenith", file.sky.zenith)?,
            horizon: colour(path, "sky.horizon", file.sky.horizon)?,
        };

        let w = &file.water;
        let water_height = finite(path, "water.height", w.height)?;
        if w.centre.is_some() || w.extent.is_some() {
            let key = if w.extent.is_some() { "water.extent" } else { "water.centre" };
            return Err(bad(format!(
                "{key}: the water has no rectangle any more, it reaches the horizon every way: remove water.centre \
                 and water.extent"
            )));
        }
        if w.grid[0] == 0 || w.grid[1] == 0 || w.grid[0] > 2048 || w.grid[1] > 2048 {
            return Err(bad(format!("water.grid = {:?} must be 1..2048 quads per side", w.grid)));
        }
        let tile = finite(path, "water.tile", w.tile)?;
        if tile <= 0.0 {
            return Err(bad(format!("water.tile = {tile} must be positive")));
        }
        let density = finite(path, "water.density", w.density)?;
        if density < 0.0 {
            return Err(bad(format!("water.density = {density} must not be negative")));
        }
        let ior = finite(path, "water.ior", w.ior)?;
        if !(1.0..=3.0).contains(&ior) {
            return Err(bad(format!("water.ior = {ior} is outside 1..3")));
        }
        if w.waves.len() > MAX_WAVES {
            return Err(bad(format!("water.waves has {} waves; at most {MAX_WAVES} are supported", w.waves.len())));
        }
        let mut waves = Vec::new();
        for (i, wave) in w.waves.iter().enumerate() {
            let amplitude = finite(path, &format!("water.waves[{i}].amplitude"), wave.amplitude)?;
            let wavelength = finite(path, &format!("water.waves[{i}].wavelength"), wave.wavelength)?;
            let direction = finite(path, &format!("water.waves[{i}].direction_degrees"), wave.direction_degrees)?;
            if amplitude < 0.0 || wavelength <= 0.0 {
                return Err(bad(format!("water.waves[{i}]: amplitude must be >= 0 and wavelength > 0")));
            }
            if wavelength > tile * 64.0 || wavelength < tile / 128.0 {
                return Err(bad(format!(
                    "water.waves[{i}].wavelength = {wavelength} m does not fit the tile of {tile} m (tile/128 .. 64 tiles)"
                )));
            }
            waves.push(snap_wave(amplitude, wavelength, direction.to_radians(), tile));
        }
        let water = Water {
            height: water_height,
            grid: w.grid,
            tile,
            colour: colour(path, "water.colour", w.colour)?,
            density,
            ior,
            typical_k: {
                let k = finite(path, "water.typical_k", w.typical_k)?;
                if !(0.0..=MAX_TYPICAL_K).contains(&k) {
                    return Err(bad(format!("water.typical_k = {k} is outside 0..{MAX_TYPICAL_K}")));
                }
                k
            },
            waves,
            displacement: match w.displacement.as_deref() {
                None | Some("flat") => {
                    if let Some(c) = w.choppiness {
                        return Err(bad(format!(
                            "water.choppiness = {c}: only displaced water has it; set water.displacement = \"gerstner\""
                        )));
                    }
                    Displacement::Flat
                }
                Some("gerstner") => {
                    let choppiness = finite(path, "water.choppiness", w.choppiness.unwrap_or(0.0))?;
                    if !(0.0..=1.0).contains(&choppiness) {
                        return Err(bad(format!("water.choppiness = {choppiness} is outside 0..1")));
                    }
                    Displacement::Gerstner { choppiness }
                }
                Some(other) => {
                    return Err(bad(format!(
                    "water.displacement = {other:?} is not one waterline knows: \"flat\" (the default) or \"gerstner\""
                )))
                }
            },
            wind_speed: match w.wind_speed {
                None => None,
                Some(v) => {
                    let v = finite(path, "water.wind_speed", v)?;
                    if !(0.0..=MAX_WIND_SPEED).contains(&v) {
                        return Err(bad(format!("water.wind_speed = {v} m/s is outside 0..{MAX_WIND_SPEED}")));
                    }
                    Some(v)
                }
            },
        };
        let picture = match &file.picture {
            None => picture::Picture::default(),
            Some(p) => {
                let exposure = finite(path, "picture.exposure", p.exposure.unwrap_or(0.0))?;
                if !(-30.0..=30.0).contains(&exposure) {
                    return Err(bad(format!("picture.exposure = {exposure} stops is outside -30..30")));
                }
                let tone_mapping = match p.tone_mapping.as_deref() {
                    None => picture::ToneMapping::default(),
                    Some(name) => picture::ToneMapping::from_name(name).ok_or_else(|| {
                        bad(format!(
                            "picture.tone_mapping = {name:?} is not one waterline knows: \"clamp\" (the default) or \"aces\""
                        ))
                    })?,
                };
                picture::Picture { exposure: exposure as f32, tone_mapping }
            }
        };
        if let Some(problem) = water.wave_problem() {
            return Err(bad(problem));
        }
        for (what, magnitude) in [
            ("camera.position", camera.position.abs().max_element()),
            ("camera.target", camera.target.abs().max_element()),
            ("water.height", water.height.abs()),
            ("water.tile", tile),
        ] {
            if magnitude > MAX_COORDINATE {
                return Err(bad(format!(
                    "{what} reaches {magnitude:.3e} m, beyond the {MAX_COORDINATE:.0e} m waterline renders"
                )));
            }
        }
        if let Some(problem) = camera.height_problem(water.height, water.crest()) {
            return Err(bad(problem));
        }
        // The path as it will be sampled: every keyframe and points between.
        let mut path_bounds = Bounds::empty();
        if let Some(camera_path) = &camera_path {
            let times: Vec<f64> = camera_path.keys.iter().map(|k| k.time).collect();
            for (i, t) in path::sample_times(&times) {
                let sampled = camera_path.at(t);
                if let Some(problem) = sampled.problem(water.height, water.crest()) {
                    return Err(bad(format!("{}: at t = {t:.3} s, {problem}", interval("camera.path", &times, i))));
                }
                path_bounds.include(DVec3::new(sampled.position.x, water.height, sampled.position.z));
            }
        }

        if let Some(geometry) = &file.geometry {
            models.place_geometry(path, geometry)?;
        }
        for (i, o) in file.objects.iter().enumerate() {
            models.place_object(path, i, o, &mut path_bounds)?;
        }
        let objects::Placed { meshes, objects, files } = models.finish();

        let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "scene".into());
        Ok(Scene {
            path: path.to_path_buf(),
            name,
            camera,
            size,
            sun,
            sky,
            water,
            picture,
            meshes,
            objects,
            files,
            camera_path,
            path_bounds,
        })
    }

    /// Bounds of what the water can show: the objects, and the water under
    /// the camera. The water reaches the horizon, but a reflection or a
    /// refraction the water shows joins a point on the water to a point on
    /// an object, and seen from above that water point lies between the
    /// camera's foot and the object: d and s stay within these bounds'
    /// diagonal. Past them the maps hold only the sky.
    pub fn bounds(&self) -> Bounds {
        let mut b = Bounds::empty();
        for o in &self.objects {
            b.union(&o.bounds);
        }
        let foot = |p: DVec3| DVec3::new(p.x, self.water.height, p.z);
        b.include(foot(self.camera.position));
        if !self.path_bounds.is_empty() {
            b.union(&self.path_bounds);
        }
        b
    }

    /// The camera at `time`: on its path, or the still camera.
    pub fn camera_at(&self, time: f64) -> Camera {
        self.camera_path.as_ref().map_or(self.camera, |p| p.at(time))
    }

    /// Each object's transform at `time`, in the scene's order; empty when
    /// no object moves (the scene's own placement).
    pub fn transforms_at(&self, time: f64) -> Vec<DMat4> {
        if self.objects.iter().all(|o| o.path.is_none()) {
            return Vec::new();
        }
        self.objects.iter().map(|o| o.path.as_ref().map_or(o.transform, |p| p.at(time))).collect()
    }

    /// The span of time the scene's paths cover, or None when nothing moves
    /// but the waves.
    pub fn time_span(&self) -> Option<(f64, f64)> {
        let spans = self
            .camera_path
            .iter()
            .map(|p| p.span())
            .chain(self.objects.iter().filter_map(|o| o.path.as_ref().map(|p| p.span())));
        spans.reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)))
    }

    /// The widest field of view a frame of this scene uses, and the camera
    /// keyframe that has it, if the camera follows a path.
    pub fn widest_fov(&self) -> (f64, Option<usize>) {
        match &self.camera_path {
            Some(p) => {
                let (fov, key) = p.widest();
                (fov, Some(key))
            }
            None => (self.camera.fov_y, None),
        }
    }

    /// Sets the output size, checking it as the scene file's size is checked.
    pub fn set_size(&mut self, size: [u32; 2]) -> Result<()> {
        check_size(Path::new("--size"), "size", size).map_err(|_| {
            Error::InvalidParameter(format!(
                "--size {}x{}: the output size is outside 1..{MAX_OUTPUT_SIDE} per side",
                size[0], size[1]
            ))
        })?;
        self.size = size;
        Ok(())
    }
}

/// The wave vector of a sine of `wavelength` travelling at `direction`,
/// snapped to the nearest vector that repeats over the tile (so the height
/// map tiles without a seam). At least one lattice step, so no wave vanishes.
fn snap_wave(amplitude: f64, wavelength: f64, direction: f64, tile: f64) -> Wave {
    let cycles = DVec2::new(direction.cos(), direction.sin()) * (tile / wavelength);
    let mut snapped = cycles.round();
    if snapped == DVec2::ZERO {
        snapped = if cycles.x.abs() >= cycles.y.abs() {
            DVec2::new(cycles.x.signum(), 0.0)
        } else {
            DVec2::new(0.0, cycles.y.signum())
        };
    }
    let wave_vector = snapped * (std::f64::consts::TAU / tile);
    Wave { amplitude, wave_vector, angular_frequency: (GRAVITY * wave_vector.length()).sqrt() }
}
