//! Scenes: a TOML file naming OBJ models (loaded with tobj) with transforms
//! and materials, the water, the camera, the sun and the sky. Everything a
//! file says is checked here, so that the renderer only sees sane numbers:
//! each problem is an error naming the file (and the line, for TOML).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::{DMat4, DVec2, DVec3, Vec3};
use serde::Deserialize;

use crate::error::{Error, Result};
use crate::path::{self, CameraKey, CameraPath, ObjectKey, ObjectPath};

// ---------------------------------------------------------------------------
// The file format (see assets/scenes/*.toml and the README).

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    camera: CameraFile,
    sun: SunFile,
    sky: SkyFile,
    water: WaterFile,
    #[serde(default)]
    objects: Vec<ObjectFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraFile {
    /// The still camera; absent when the camera follows `path`.
    position: Option<[f64; 3]>,
    target: Option<[f64; 3]>,
    fov_y_degrees: f64,
    size: [u32; 2],
    #[serde(default)]
    path: Vec<CameraKeyFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraKeyFile {
    time: f64,
    position: [f64; 3],
    target: [f64; 3],
    /// `camera.fov_y_degrees` unless given.
    fov_y_degrees: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectKeyFile {
    time: f64,
    position: [f64; 3],
    /// Degrees about x, y and z, applied as yaw (y), then pitch (x), then
    /// roll (z) in the object's own frame.
    #[serde(default)]
    rotation_degrees: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SunFile {
    direction: [f64; 3],
    colour: [f64; 3],
    ambient: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SkyFile {
    zenith: [f64; 3],
    horizon: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WaterFile {
    height: f64,
    /// Old files bounded the water by a rectangle; it now reaches the
    /// horizon. Read only to say so.
    centre: Option<toml::Value>,
    extent: Option<toml::Value>,
    grid: [u32; 2],
    tile: f64,
    colour: [f64; 3],
    density: f64,
    ior: f64,
    typical_k: f64,
    #[serde(default)]
    waves: Vec<WaveFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WaveFile {
    amplitude: f64,
    wavelength: f64,
    direction_degrees: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectFile {
    name: String,
    model: PathBuf,
    /// Where the object stands; absent when it follows `path`.
    position: Option<[f64; 3]>,
    rotation_y_degrees: Option<f64>,
    scale: [f64; 3],
    colour: [f64; 3],
    texture: Option<PathBuf>,
    #[serde(default)]
    path: Vec<ObjectKeyFile>,
}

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
    pub fn problem(&self, water_height: f64) -> Option<String> {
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
        self.height_problem(water_height)
    }

    /// What is wrong with the camera's height over water at `water_height`:
    /// on, under, or within `MIN_CAMERA_HEIGHT` of it.
    fn height_problem(&self, water_height: f64) -> Option<String> {
        (self.position.y - water_height < MIN_CAMERA_HEIGHT).then(|| {
            format!(
                "the camera (y = {}) is on or under the water (y = {water_height}), or less than {MIN_CAMERA_HEIGHT:e} m \
                 above it; waterline renders from above the water",
                self.position.y
            )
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

/// One sine of the height map, its wave vector snapped to the tile's lattice.
#[derive(Clone, Copy, Debug)]
pub struct Wave {
    pub amplitude: f64,
    /// Wave vector (radians per metre) in x and z.
    pub wave_vector: DVec2,
    /// Angular frequency from deep-water dispersion, `w = sqrt(g |k|)`.
    pub angular_frequency: f64,
}

#[derive(Clone, Debug)]
pub struct Water {
    /// The plane y = height, to the horizon every way.
    pub height: f64,
    /// The projected grid's quads across and up the view.
    pub grid: [u32; 2],
    pub tile: f64,
    pub colour: Vec3,
    pub density: f64,
    pub ior: f64,
    pub typical_k: f64,
    pub waves: Vec<Wave>,
}

/// The most waves the height-map shader takes (its push constants).
pub const MAX_WAVES: usize = 6;
const GRAVITY: f64 = 9.81;

impl Water {
    /// The steepest slope the waves can reach: the sum of `A |k|`, a bound on
    /// the height map's gradient. The reflection field of view follows from it.
    pub fn max_slope(&self) -> f64 {
        self.waves.iter().map(|w| w.amplitude * w.wave_vector.length()).sum()
    }
}

/// Vertex of a scene mesh as the GPU reads it.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct MeshVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub texcoord: [f32; 2],
}

/// A loaded OBJ model (all its shapes merged).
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

/// Axis-aligned bounds in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub min: DVec3,
    pub max: DVec3,
}

impl Bounds {
    pub fn empty() -> Bounds {
        Bounds { min: DVec3::splat(f64::INFINITY), max: DVec3::splat(f64::NEG_INFINITY) }
    }
    pub fn include(&mut self, p: DVec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }
    pub fn union(&mut self, other: &Bounds) {
        self.include(other.min);
        self.include(other.max);
    }
    pub fn is_empty(&self) -> bool {
        self.min.cmpgt(self.max).any()
    }
    pub fn centre(&self) -> DVec3 {
        0.5 * (self.min + self.max)
    }
    pub fn volume(&self) -> f64 {
        if self.is_empty() {
            0.0
        } else {
            let size = self.max - self.min;
            size.x * size.y * size.z
        }
    }
    pub fn union_of(a: &Bounds, b: &Bounds) -> Bounds {
        let mut u = *a;
        u.union(b);
        u
    }
    pub fn corners(&self) -> [DVec3; 8] {
        let (a, b) = (self.min, self.max);
        [
            DVec3::new(a.x, a.y, a.z),
            DVec3::new(b.x, a.y, a.z),
            DVec3::new(a.x, b.y, a.z),
            DVec3::new(b.x, b.y, a.z),
            DVec3::new(a.x, a.y, b.z),
            DVec3::new(b.x, a.y, b.z),
            DVec3::new(a.x, b.y, b.z),
            DVec3::new(b.x, b.y, b.z),
        ]
    }
}

/// At most `count` boxes that together cover every box of `boxes` (empty
/// ones left out). Agglomerative: the two boxes whose union adds the least
/// volume to what they cover merge first, so that a few tall, thin objects
/// keep boxes of their own and do not stretch one box over the rest. A ray
/// outside every box meets nothing inside them. More than
/// `COVER_PRESORT` boxes are first gathered in runs along the longest axis
/// of the whole, so that the merging (cubic in the number of boxes) works
/// on at most that many.
pub fn cover(boxes: &[Bounds], count: usize) -> Vec<Bounds> {
    const COVER_PRESORT: usize = 64;
    let mut boxes: Vec<Bounds> = boxes.iter().copied().filter(|b| !b.is_empty()).collect();
    if count == 0 {
        return Vec::new();
    }
    if boxes.len() > COVER_PRESORT {
        let mut whole = Bounds::empty();
        boxes.iter().for_each(|b| whole.union(b));
        let size = whole.max - whole.min;
        let axis = if size.x >= size.y && size.x >= size.z {
            0
        } else if size.y >= size.z {
            1
        } else {
            2
        };
        boxes.sort_by(|a, b| a.centre()[axis].total_cmp(&b.centre()[axis]));
        let run = boxes.len().div_ceil(COVER_PRESORT);
        boxes = boxes.chunks(run).map(|c| c.iter().fold(Bounds::empty(), |acc, b| Bounds::union_of(&acc, b))).collect();
    }
    while boxes.len() > count {
        let mut best = (f64::INFINITY, 0, 1);
        for i in 0..boxes.len() {
            for j in i + 1..boxes.len() {
                let growth = Bounds::union_of(&boxes[i], &boxes[j]).volume() - boxes[i].volume() - boxes[j].volume();
                if growth < best.0 {
                    best = (growth, i, j);
                }
            }
        }
        let (_, i, j) = best;
        let merged = Bounds::union_of(&boxes[i], &boxes[j]);
        boxes.swap_remove(j);
        boxes[i] = merged;
    }
    boxes
}

#[derive(Clone, Debug)]
pub struct Object {
    pub name: String,
    pub mesh: usize,
    /// Object to world.
    pub transform: DMat4,
    pub colour: Vec3,
    pub texture: Option<image::RgbaImage>,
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
    pub meshes: Vec<Mesh>,
    pub objects: Vec<Object>,
    /// The texture files the objects were given.
    pub texture_paths: Vec<PathBuf>,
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

/// The nearest the near plane comes to the eye, metres: with reverse Z in
/// f32 a micrometre costs no depth precision.
pub const MIN_NEAR_PLANE: f64 = 1e-6;
/// The lowest a camera may be above the water, metres: twice the nearest
/// near plane, so that the near plane (half the camera's height) never
/// cuts the water off. Below it the picture lost water: at 3e-7 m, 3 968
/// of 6 784 water pixels showed; at 1e-6 m and up, all of them
/// (tests/camera_heights.rs sweeps from here up).
pub const MIN_CAMERA_HEIGHT: f64 = 2.0 * MIN_NEAR_PLANE;

/// Decodes a texture, refusing one whose header declares more than
/// `MAX_TEXTURE_SIDE` texels a side before any of it is decoded (a small
/// file can declare an image too large for memory).
fn decode_texture(path: &Path, bytes: Vec<u8>) -> Result<image::DynamicImage> {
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

/// The largest output side the command line and scenes accept.
pub const MAX_OUTPUT_SIDE: u32 = 16384;
/// The largest texture side a scene may use.
pub const MAX_TEXTURE_SIDE: u32 = 8192;
/// Coordinates beyond this many metres from the origin are refused: the host
/// works in f64, but eye-relative f32 positions and the squared distances the
/// shaders form must stay far from f32's range (3.4e38).
pub const MAX_COORDINATE: f64 = 1.0e9;

impl Scene {
    /// Every file the scene was read from: the scene file, its models and
    /// its textures (outputs must never replace one).
    pub fn inputs(&self) -> Vec<PathBuf> {
        let mut paths = vec![self.path.clone()];
        paths.extend(self.meshes.iter().map(|m| m.path.clone()));
        paths.extend(self.texture_paths.iter().cloned());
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
        let base = path.parent().unwrap_or(Path::new("."));
        let bad = |message: String| Error::input(path, message);

        let fov_y = finite(path, "camera.fov_y_degrees", file.camera.fov_y_degrees)?.to_radians();
        let size = file.camera.size;
        if !(1.0..=170.0).contains(&file.camera.fov_y_degrees) {
            return Err(bad(format!("camera.fov_y_degrees = {} is outside 1..170", file.camera.fov_y_degrees)));
        }
        check_size(path, "camera.size", size)?;
        let camera_path = camera_path(path, &file.camera, fov_y)?;
        let camera =
            match (&camera_path, file.camera.position, file.camera.target) {
                (Some(_), Some(_), _) | (Some(_), _, Some(_)) => return Err(bad(
                    "camera.position and camera.target are given beside camera.path: give the camera one or the other"
                        .into(),
                )),
                (Some(camera_path), None, None) => camera_path.at(camera_path.span().0),
                (None, Some(position), Some(target)) => Camera {
                    position: finite3(path, "camera.position", position)?,
                    target: finite3(path, "camera.target", target)?,
                    fov_y,
                },
                (None, _, _) => {
                    return Err(bad("camera: give position and target, or a path ([[camera.path]] keyframes)".into()))
                }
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
        };
        if water.max_slope() > 2.0 {
            return Err(bad(format!(
                "the waves' steepest slope ({:.2}) is beyond 2 (63 degrees): the reflection cannot be widened that far",
                water.max_slope()
            )));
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
        if let Some(problem) = camera.height_problem(water.height) {
            return Err(bad(problem));
        }
        // The path as it will be sampled: every keyframe and points between.
        let mut path_bounds = Bounds::empty();
        if let Some(camera_path) = &camera_path {
            let times: Vec<f64> = camera_path.keys.iter().map(|k| k.time).collect();
            for (i, t) in path::sample_times(&times) {
                let sampled = camera_path.at(t);
                if let Some(problem) = sampled.problem(water.height) {
                    return Err(bad(format!("{}: at t = {t:.3} s, {problem}", interval("camera.path", &times, i))));
                }
                path_bounds.include(DVec3::new(sampled.position.x, water.height, sampled.position.z));
            }
        }

        let mut meshes: Vec<Mesh> = Vec::new();
        let mut mesh_by_path: HashMap<PathBuf, usize> = HashMap::new();
        let mut objects = Vec::new();
        let mut texture_paths = Vec::new();
        for (i, o) in file.objects.iter().enumerate() {
            let field = |f: &str| format!("objects[{i}] ('{}').{f}", o.name);
            let scale = finite3(path, &field("scale"), o.scale)?;
            if scale.abs().min_element() < 1e-9 {
                return Err(bad(format!("{} = {:?} has a zero component", field("scale"), o.scale)));
            }
            let object_path = object_path(path, &field("path"), &o.path, scale)?;
            let (position, rotation) = match (&object_path, o.position, o.rotation_y_degrees) {
                (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
                    return Err(bad(format!(
                        "{} and {} are given beside {}: give the object one or the other",
                        field("position"),
                        field("rotation_y_degrees"),
                        field("path")
                    )))
                }
                (Some(p), None, None) => (p.keys[0].position, p.keys[0].rotation),
                (None, Some(position), rotation) => (
                    finite3(path, &field("position"), position)?,
                    glam::DQuat::from_rotation_y(
                        finite(path, &field("rotation_y_degrees"), rotation.unwrap_or(0.0))?.to_radians(),
                    ),
                ),
                (None, None, _) => {
                    return Err(bad(format!(
                        "{}: give the object a position, or a path ([[objects.path]] keyframes)",
                        field("position")
                    )))
                }
            };
            let colour = colour(path, &field("colour"), o.colour)?;
            if o.model.as_os_str().is_empty() {
                return Err(bad(format!("{} is empty: name an OBJ file", field("model"))));
            }
            let model_path = base.join(&o.model);
            if !model_path.exists() {
                return Err(bad(format!("{} = {}: model file not found", field("model"), model_path.display())));
            }
            let mesh = match mesh_by_path.get(&model_path) {
                Some(&m) => m,
                None => {
                    meshes.push(load_obj(&model_path)?);
                    mesh_by_path.insert(model_path.clone(), meshes.len() - 1);
                    meshes.len() - 1
                }
            };
            let texture = match &o.texture {
                None => None,
                Some(t) => {
                    let texture_path = base.join(t);
                    texture_paths.push(texture_path.clone());
                    let bytes = read_bounded(&texture_path, "texture", MAX_TEXTURE_BYTES)?;
                    let image = decode_texture(&texture_path, bytes)?;
                    Some(image.to_rgba8())
                }
            };
            let transform = DMat4::from_scale_rotation_translation(scale, rotation, position);
            if let Some(object_path) = &object_path {
                // Over the path: the mesh's own bounds moved (conservative
                // for a turning object), each sample within reach.
                let mut local = Bounds::empty();
                for v in &meshes[mesh].vertices {
                    local.include(DVec3::from(v.position.map(f64::from)));
                }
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
                            interval(&field("path"), &times, k)
                        )));
                    }
                    path_bounds.union(&sampled);
                }
            }
            let mut bounds = Bounds::empty();
            for v in &meshes[mesh].vertices {
                bounds.include(transform.transform_point3(DVec3::from(v.position.map(f64::from))));
            }
            // Written as "not within" so that a NaN reach is refused too.
            let reach = bounds.min.abs().max(bounds.max.abs()).max_element();
            if reach.is_nan() || reach > MAX_COORDINATE {
                return Err(bad(format!(
                    "{} reaches {:.3e} m from the origin, beyond the {MAX_COORDINATE:.0e} m waterline renders",
                    field("position/scale"),
                    bounds.min.abs().max(bounds.max.abs()).max_element()
                )));
            }
            objects.push(Object { name: o.name.clone(), mesh, transform, colour, texture, bounds, path: object_path });
        }

        let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "scene".into());
        Ok(Scene {
            path: path.to_path_buf(),
            name,
            camera,
            size,
            sun,
            sky,
            water,
            meshes,
            objects,
            texture_paths,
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

/// Parses the TOML; an error names the line and column and, for a value of
/// the wrong kind, the key (`camera.size: invalid type ...`).
fn parse_scene_file(path: &Path, text: &str) -> Result<SceneFile> {
    let deserializer = toml::Deserializer::parse(text).map_err(|e| toml_error(path, text, &e, ""))?;
    serde_path_to_error::deserialize(deserializer).map_err(|e| {
        let key = e.path().to_string();
        let key = if key == "." { String::new() } else { format!("{key}: ") };
        toml_error(path, text, e.inner(), &key)
    })
}

fn toml_error(path: &Path, text: &str, e: &toml::de::Error, key: &str) -> Error {
    let message = format!("{key}{}", e.message().trim().replace('\n', " "));
    match e.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.len() - before.rfind('\n').map(|i| i + 1).unwrap_or(0) + 1;
            Error::input(path, format!("line {line}, column {column}: {message}"))
        }
        None => Error::input(path, message),
    }
}

/// The line (1-based) of the value an error message begins with: a key
/// such as `water.typical_k`, `water.waves[1].amplitude` or
/// `objects[2] ('post').colour`. None when the message names no key, or
/// the key is not written in the file (a default).
fn value_line(text: &str, message: &str) -> Option<usize> {
    // The key path: table names and indices, then the key.
    let mut rest = message;
    let mut table = Vec::new();
    let mut index = None;
    loop {
        let end = rest.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).unwrap_or(rest.len());
        if end == 0 {
            return None;
        }
        let name = &rest[..end];
        rest = &rest[end..];
        if let Some(after) = rest.strip_prefix('[') {
            let close = after.find(']')?;
            // An array of tables inside one (`objects[2].path[1]`): its
            // headers repeat for each parent, which this search does not
            // tell apart.
            if index.is_some() {
                return None;
            }
            index = Some(after[..close].parse::<usize>().ok()?);
            rest = &after[close + 1..];
            // `objects[i] ('name')`: the object's name is not part of the key.
            if let Some(quoted) = rest.strip_prefix(" ('") {
                rest = &quoted[quoted.find("')")? + 2..];
            }
            table.push(name);
        } else if let Some(after) = rest.strip_prefix('.') {
            table.push(name);
            index = None;
            rest = after;
            continue;
        } else {
            if table.is_empty() {
                return None;
            }
            let header = table.join(".");
            return key_line(text, &header, index, name);
        }
        rest = rest.strip_prefix('.')?;
    }
}

/// The line of `key` in table `header` (its `index`-th `[[header]]` when
/// it is an array of tables).
fn key_line(text: &str, header: &str, index: Option<usize>, key: &str) -> Option<usize> {
    let mut seen = 0;
    let mut inside = false;
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.starts_with('[') {
            let name = line.trim_start_matches('[').trim_end_matches(']').trim();
            inside = false;
            if name == header {
                match index {
                    Some(i) if line.starts_with("[[") => {
                        inside = seen == i;
                        seen += 1;
                    }
                    None if !line.starts_with("[[") => inside = true,
                    _ => {}
                }
            }
            continue;
        }
        if inside {
            if let Some(after) = line.strip_prefix(key) {
                if after.trim_start().starts_with('=') {
                    return Some(n + 1);
                }
            }
        }
    }
    None
}

/// `key`'s keyframe interval `i` over keyframes at `times`, for errors:
/// `camera.path[1].time = 2 .. camera.path[2].time = 4` (its first key
/// finds its line).
fn interval(key: &str, times: &[f64], i: usize) -> String {
    if i + 1 < times.len() {
        format!("{key}[{i}].time = {} .. {key}[{}].time = {}", times[i], i + 1, times[i + 1])
    } else {
        format!("{key}[{i}].time = {}", times[i])
    }
}

/// Keyframe times: finite and increasing.
fn key_times(path: &Path, key: &str, times: &[f64]) -> Result<()> {
    for (i, &t) in times.iter().enumerate() {
        finite(path, &format!("{key}[{i}].time"), t)?;
        if t.abs() > 1e9 {
            return Err(Error::input(path, format!("{key}[{i}].time = {t} s is beyond the 1e9 s waterline takes")));
        }
        if i > 0 && t <= times[i - 1] {
            return Err(Error::input(
                path,
                format!(
                    "{key}[{i}].time = {t} is not after {key}[{}].time = {}: keyframe times must increase",
                    i - 1,
                    times[i - 1]
                ),
            ));
        }
    }
    Ok(())
}

/// The camera's keyframes, checked one by one (the path between them is
/// checked where it is sampled, once the water is known).
fn camera_path(path: &Path, camera: &CameraFile, fov_y: f64) -> Result<Option<CameraPath>> {
    if camera.path.is_empty() {
        return Ok(None);
    }
    let times: Vec<f64> = camera.path.iter().map(|k| k.time).collect();
    key_times(path, "camera.path", &times)?;
    let mut keys = Vec::new();
    for (i, k) in camera.path.iter().enumerate() {
        let key = |f: &str| format!("camera.path[{i}].{f}");
        let fov = match k.fov_y_degrees {
            Some(degrees) => {
                let degrees = finite(path, &key("fov_y_degrees"), degrees)?;
                if !(1.0..=170.0).contains(&degrees) {
                    return Err(Error::input(path, format!("{} = {degrees} is outside 1..170", key("fov_y_degrees"))));
                }
                degrees.to_radians()
            }
            None => fov_y,
        };
        keys.push(CameraKey {
            time: k.time,
            position: finite3(path, &key("position"), k.position)?,
            target: finite3(path, &key("target"), k.target)?,
            fov_y: fov,
        });
    }
    Ok(Some(CameraPath { keys }))
}

/// An object's keyframes, checked one by one.
fn object_path(path: &Path, key: &str, file: &[ObjectKeyFile], scale: DVec3) -> Result<Option<ObjectPath>> {
    if file.is_empty() {
        return Ok(None);
    }
    let times: Vec<f64> = file.iter().map(|k| k.time).collect();
    key_times(path, key, &times)?;
    let mut keys = Vec::new();
    for (i, k) in file.iter().enumerate() {
        let field = |f: &str| format!("{key}[{i}].{f}");
        let position = finite3(path, &field("position"), k.position)?;
        let [x, y, z] = finite3(path, &field("rotation_degrees"), k.rotation_degrees)?.to_array();
        let rotation =
            glam::DQuat::from_euler(glam::EulerRot::YXZ, y.to_radians(), x.to_radians(), z.to_radians()).normalize();
        keys.push(ObjectKey { time: k.time, position, rotation });
    }
    Ok(Some(ObjectPath { keys, scale }))
}

fn check_size(path: &Path, what: &str, size: [u32; 2]) -> Result<()> {
    if size[0] == 0 || size[1] == 0 || size[0] > MAX_OUTPUT_SIDE || size[1] > MAX_OUTPUT_SIDE {
        return Err(Error::input(
            path,
            format!("{what} = {}x{} is outside 1..{MAX_OUTPUT_SIDE} per side", size[0], size[1]),
        ));
    }
    Ok(())
}

fn finite(path: &Path, what: &str, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::input(path, format!("{what} = {v} is not a finite number")))
    }
}

fn finite3(path: &Path, what: &str, v: [f64; 3]) -> Result<DVec3> {
    Ok(DVec3::new(finite(path, what, v[0])?, finite(path, what, v[1])?, finite(path, what, v[2])?))
}

fn colour(path: &Path, what: &str, v: [f64; 3]) -> Result<Vec3> {
    let c = finite3(path, what, v)?;
    if c.min_element() < 0.0 {
        return Err(Error::input(path, format!("{what} = {v:?} has a negative component")));
    }
    if c.max_element() > MAX_COLOUR {
        return Err(Error::input(path, format!("{what} = {v:?} has a component above {MAX_COLOUR}")));
    }
    Ok(c.as_vec3())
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

#[cfg(test)]
mod tests {
    use super::*;

    fn cube(min: [f64; 3], size: [f64; 3]) -> Bounds {
        let min = DVec3::from(min);
        Bounds { min, max: min + DVec3::from(size) }
    }

    fn contains(outer: &Bounds, inner: &Bounds) -> bool {
        outer.min.cmple(inner.min).all() && outer.max.cmpge(inner.max).all()
    }

    /// Deterministic boxes scattered over 200 m, 0.1 m to 20 m in size.
    fn scattered(n: usize) -> Vec<Bounds> {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..n)
            .map(|_| {
                let min = [200.0 * next() - 100.0, 0.0, 200.0 * next() - 100.0];
                cube(min, [0.1 + 20.0 * next(), 0.1 + 20.0 * next(), 0.1 + 20.0 * next()])
            })
            .collect()
    }

    #[test]
    fn cover_holds_every_box_in_at_most_count() {
        for n in [0, 1, 5, 30, 64, 65, 300] {
            let boxes = scattered(n);
            for count in [1, 3, 8, 24] {
                let covered = cover(&boxes, count);
                assert_eq!(covered.len(), n.min(count), "{n} boxes into {count}");
                for (i, b) in boxes.iter().enumerate() {
                    assert!(covered.iter().any(|c| contains(c, b)), "{n} into {count}: box {i} {b:?} is not covered");
                }
                if n <= count {
                    assert_eq!(covered, boxes, "{n} boxes fit {count} slots as they are");
                }
            }
        }
    }

    #[test]
    fn cover_keeps_tall_thin_objects_apart() {
        // Harbor's case: many low objects near each other, two towers beside
        // them. Merging a tower into the rest would raise that box to the
        // tower's top over all of them.
        let mut boxes: Vec<Bounds> =
            (0..20).map(|i| cube([i as f64 * 2.0, 0.0, (i % 4) as f64 * 3.0], [0.5, 3.0, 0.5])).collect();
        let towers = [cube([-20.0, 0.0, 5.0], [1.2, 18.0, 1.2]), cube([60.0, 0.0, -10.0], [1.2, 20.0, 1.2])];
        boxes.extend(towers);
        let covered = cover(&boxes, 3);
        for tower in &towers {
            assert!(covered.contains(tower), "the tower {tower:?} has no box of its own: {covered:?}");
        }
    }

    #[test]
    fn cover_leaves_out_empty_boxes_and_handles_none() {
        assert!(cover(&[], 8).is_empty());
        assert!(cover(&[Bounds::empty(), Bounds::empty()], 8).is_empty());
        assert!(cover(&scattered(5), 0).is_empty());
        let one = cube([1.0, 2.0, 3.0], [1.0, 1.0, 1.0]);
        assert_eq!(cover(&[Bounds::empty(), one], 8), vec![one]);
    }

    #[test]
    fn value_errors_find_their_line() {
        let text = "[camera]\nposition = [0, 1, 2]\n\n[water]\n# a comment\ntypical_k = 1e300\n[[water.waves]]\n\
                    amplitude = 1\n[[water.waves]]\namplitude = -1\n[[objects]]\nname = \"a\"\n[[objects]]\n\
                    colour = [1, 2, 3]\n";
        assert_eq!(value_line(text, "camera.position = [nan] is not finite"), Some(2));
        assert_eq!(value_line(text, "water.typical_k = 1e300 is outside 0..100"), Some(6));
        assert_eq!(value_line(text, "water.waves[1].amplitude = -1"), Some(10));
        assert_eq!(value_line(text, "objects[1] ('b').colour = [1, 2, 3] has"), Some(14));
        assert_eq!(value_line(text, "water.density = 1 (a default)"), None);
        assert_eq!(value_line(text, "the camera (y = 0) is on the water"), None);
        assert_eq!(value_line(text, "objects[1] ('b').path[0].time = nan"), None);
        let path = "[camera]\nfov_y_degrees = 50\n[[camera.path]]\ntime = 0\n[[camera.path]]\ntime = 1\n";
        assert_eq!(value_line(path, "camera.path[1].time = 1 .. camera.path[2].time = 2: dips"), Some(6));
    }
}
