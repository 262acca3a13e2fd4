//! The camera's views of a scene: what a renderer fixes for a scene and an
//! output size (`MapLayout`: target sizes, the sky distance, the distance
//! format), and each frame's projections for its camera (`Views`): the
//! main projection and the wider reflection projection. Everything is
//! eye-relative: world space translated so the camera is at the origin
//! (computed in f64 on the host), which keeps f32 precision on the GPU for
//! scenes far from the origin.

use ash::vk;
use glam::{DMat4, DVec3, Mat4, Vec3, Vec4};
use std::ops::RangeInclusive;

use crate::error::{Error, Result};
use crate::optics;
use crate::scene::{Bounds, Camera, Scene, MIN_NEAR_PLANE};

/// Largest half-angle of the widened reflection projection.
const MAX_HALF_ANGLE: f32 = 80.0 * std::f32::consts::PI / 180.0;
/// Margin on the wave deviation bound (the normal map's filtering can
/// exceed the analytic slope by a little near its texels).
const DEVIATION_MARGIN: f32 = 1.1;
/// The sizes the maps may be given, as fractions of the output's pixel count
/// (`MapScales`).
pub const MAP_SCALE_RANGE: RangeInclusive<f64> = 1.0 / 64.0..=4.0;
/// Largest distance a 16-bit float holds with room to spare (65504 is the max).
const HALF_FLOAT_DISTANCE_LIMIT: f32 = 60000.0;

/// How many pixels each map has, as a fraction of the output's pixel count.
/// Decision: by default (1, 1) the reflection map has as many pixels as the
/// output, spread over its wider field of view (so a little less than the
/// main view's density at its centre), and the refraction map is the output
/// size.
///
/// A `MapScales` is checked where it is made (`new`, `named`), so whoever
/// holds one holds scales in `MAP_SCALE_RANGE`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapScales {
    /// The reflection map's pixels over the output's, its shape the widened
    /// view's.
    reflection: f64,
    /// The refraction map's pixels over the output's, its shape the output's.
    refraction: f64,
}

impl Default for MapScales {
    fn default() -> MapScales {
        MapScales { reflection: 1.0, refraction: 1.0 }
    }
}

impl MapScales {
    /// The two scales, refused outside `MAP_SCALE_RANGE` (or NaN).
    pub fn new(reflection: f64, refraction: f64) -> Result<MapScales> {
        MapScales::named(reflection, refraction, ["the reflection scale", "the refraction scale"])
    }

    /// As `new`, an error calling the scales as `names` say (the options or
    /// fields they came from).
    pub fn named(reflection: f64, refraction: f64, names: [&str; 2]) -> Result<MapScales> {
        for (name, value) in names.into_iter().zip([reflection, refraction]) {
            if !MAP_SCALE_RANGE.contains(&value) {
                return Err(Error::InvalidParameter(format!(
                    "{name} {value}: give a fraction of the output's pixel count in 1/64..4 ({}..{})",
                    MAP_SCALE_RANGE.start(),
                    MAP_SCALE_RANGE.end()
                )));
            }
        }
        Ok(MapScales { reflection, refraction })
    }

    /// These scales with the reflection map's at `reflection`, checked, an
    /// error calling it `name`.
    pub fn with_reflection(self, reflection: f64, name: &str) -> Result<MapScales> {
        MapScales::named(reflection, self.refraction, [name, "the refraction scale"])
    }

    /// The reflection map's pixels over the output's.
    pub fn reflection(&self) -> f64 {
        self.reflection
    }

    /// The refraction map's pixels over the output's.
    pub fn refraction(&self) -> f64 {
        self.refraction
    }
}

/// What a renderer fixes when it is built, for a scene and an output size:
/// the target sizes, d_sky and the format that holds distances. Nothing in
/// it belongs to one camera.
#[derive(Clone, Debug)]
pub struct MapLayout {
    pub output_size: vk::Extent2D,
    pub reflection_size: vk::Extent2D,
    /// The refraction map's size: the output's shape, scaled; one texel when
    /// nothing of the scene reaches below the water (the map can show only
    /// deep water then).
    pub refraction_size: vk::Extent2D,
    /// What the maps' sizes were made from.
    pub scales: MapScales,
    /// The widest vertical field of view (radians) a frame may use; the
    /// reflection map is sized for it.
    pub max_fov_y: f64,
    /// How far the perturbed rays leave the mirror rays, radians: each
    /// half-angle of the reflection view is widened by this.
    pub deviation: f32,
    /// d_sky: beyond every object; the water shader reads it as sky.
    pub sky_distance: f32,
    /// Format of the targets that hold distances (d, s) in alpha.
    pub distance_format: vk::Format,
}

impl MapLayout {
    /// The layout for `scene`'s own frames at `size`: for the widest field
    /// of view along its camera path (an error names that keyframe).
    pub fn for_scene(scene: &Scene, size: [u32; 2], scales: MapScales) -> Result<MapLayout> {
        let (widest, key) = scene.widest_fov();
        MapLayout::new(scene, size, widest, scales).map_err(|e| match (e, key, &scene.camera_path) {
            // The field of view is linear between keyframes: the widest is
            // at a keyframe, named with the interval that reaches it.
            (Error::Input { path, message }, Some(key), Some(camera_path)) => {
                let time = |k: usize| camera_path.keys[k].time;
                let interval = match key {
                    0 if camera_path.keys.len() > 1 => {
                        format!("camera.path[0].time = {} .. camera.path[1].time = {}", time(0), time(1))
                    }
                    0 => format!("camera.path[0].time = {}", time(0)),
                    k => {
                        format!("camera.path[{}].time = {} .. camera.path[{k}].time = {}", k - 1, time(k - 1), time(k))
                    }
                };
                Error::Input {
                    path,
                    message: format!(
                        "{interval} widens to camera.path[{key}].fov_y_degrees = {:.1}: {message}",
                        widest.to_degrees()
                    ),
                }
            }
            (e, _, _) => e,
        })
    }

    /// The layout for `scene` at `size`, for frames whose field of view is
    /// at most `max_fov_y`; an error when the reflection map cannot cover
    /// what the perturbed rays can reach (a field of view or aspect ratio so
    /// wide that a half-angle plus the waves' deviation passes 80 degrees).
    /// The maps have about `scales` times the output's pixels.
    pub fn new(scene: &Scene, size: [u32; 2], max_fov_y: f64, scales: MapScales) -> Result<MapLayout> {
        let [width, height] = size;
        let (half_y, half_x) = half_angles(max_fov_y, size);
        // The perturbed rays leave the mirror rays by up to twice the waves'
        // steepest tilt: widen each half-angle by that.
        let deviation = optics::max_reflection_deviation(scene.water.max_slope() as f32) * DEVIATION_MARGIN;
        let widest = (half_y.max(half_x) + deviation).to_degrees();
        if widest > MAX_HALF_ANGLE.to_degrees() {
            return Err(Error::input(
                &scene.path,
                format!(
                    "the view's half-angle ({:.1} deg at {}x{}) plus the waves' deviation ({:.1} deg) is {widest:.1} deg, \
                     beyond the {:.0} deg the reflection map can cover: narrow the field of view or the aspect ratio, \
                     or calm the waves",
                    half_y.max(half_x).to_degrees(),
                    width,
                    height,
                    deviation.to_degrees(),
                    MAX_HALF_ANGLE.to_degrees()
                ),
            ));
        }
        let scale_x = ((half_x + deviation).tan() / half_x.tan()) as f64;
        let scale_y = ((half_y + deviation).tan() / half_y.tan()) as f64;
        // The widened view's shape, with `scales.reflection()` times the
        // output's pixels (scale_x and scale_y are at least 1: the cap only
        // keeps rounding from ever passing the main view's density times
        // the scale's).
        let density = (scales.reflection() / (scale_x * scale_y)).sqrt().min(scales.reflection().sqrt());
        let reflection_size = vk::Extent2D {
            width: ((width as f64 * scale_x * density).round() as u32).max(1),
            height: ((height as f64 * scale_y * density).round() as u32).max(1),
        };
        // Only what the scene requires: one texel of deep water when nothing
        // stands below the water as the scene places its objects. (A frame
        // that moves an object under the water of such a scene shows deep
        // water there; a scene whose objects move says so by placing one
        // below.)
        let anything_below = scene.objects.iter().any(|o| o.bounds.min.y < scene.water.height);
        let side = scales.refraction().sqrt();
        let refraction_size = if anything_below {
            vk::Extent2D {
                width: ((width as f64 * side).round() as u32).max(1),
                height: ((height as f64 * side).round() as u32).max(1),
            }
        } else {
            vk::Extent2D { width: 1, height: 1 }
        };

        // d is at most the diagonal of the scene's bounds (P and the hit both
        // lie inside them, wherever the camera is); twice that is beyond
        // every object.
        let bounds = scene.bounds();
        let diagonal = (bounds.max - bounds.min).length() as f32;
        let sky_distance = (2.0 * diagonal).max(1.0);
        let distance_format = if sky_distance > HALF_FLOAT_DISTANCE_LIMIT {
            vk::Format::R32G32B32A32_SFLOAT
        } else {
            vk::Format::R16G16B16A16_SFLOAT
        };
        Ok(MapLayout {
            output_size: vk::Extent2D { width, height },
            reflection_size,
            refraction_size,
            scales,
            max_fov_y,
            deviation,
            sky_distance,
            distance_format,
        })
    }
}

/// Half-angles (vertical, horizontal) of a view of vertical field of view
/// `fov_y` at `size`.
fn half_angles(fov_y: f64, size: [u32; 2]) -> (f32, f32) {
    let aspect = size[0] as f32 / size[1] as f32;
    let half_y = fov_y as f32 * 0.5;
    (half_y, (aspect * half_y.tan()).atan())
}

/// One frame's views: the layout's sizes with one camera's projections.
#[derive(Clone, Debug)]
pub struct Views {
    pub eye: DVec3,
    pub output_size: vk::Extent2D,
    pub reflection_size: vk::Extent2D,
    /// Rotation-only view matrix V (the eye at the origin).
    pub view: Mat4,
    pub view_proj: Mat4,
    pub reflection_view_proj: Mat4,
    pub near: f32,
    /// Half-angles of the main view, vertical and horizontal.
    pub half_fov: (f32, f32),
    /// Half-angles of the reflection view.
    pub reflection_half_fov: (f32, f32),
    /// The water height relative to the eye, `h - C.y` (negative).
    pub water_height: f32,
    /// d_sky: beyond every object; the water shader reads it as sky.
    pub sky_distance: f32,
    /// Format of the targets that hold distances (d, s) in alpha.
    pub distance_format: vk::Format,
}

impl Views {
    /// The views of `scene`'s own camera at its own size.
    pub fn new(scene: &Scene) -> Result<Views> {
        let layout = MapLayout::for_scene(scene, scene.size, MapScales::default())?;
        Views::for_camera(&layout, scene, &scene.camera)
    }

    /// The views of `camera` over `scene` in a renderer of `layout`; an
    /// error naming the scene when the camera cannot be used (on or under
    /// the water, no direction, NaN) or is wider than the layout allows.
    pub fn for_camera(layout: &MapLayout, scene: &Scene, camera: &Camera) -> Result<Views> {
        if let Some(problem) = camera.problem(scene.water.height, scene.water.crest()) {
            return Err(Error::input(&scene.path, problem));
        }
        if camera.fov_y > layout.max_fov_y * (1.0 + 1e-9) {
            return Err(Error::input(
                &scene.path,
                format!(
                    "the camera's field of view ({:.1} deg) is wider than the {:.1} deg the renderer's reflection map \
                     was built for",
                    camera.fov_y.to_degrees(),
                    layout.max_fov_y.to_degrees()
                ),
            ));
        }
        let eye = camera.position;
        let size = [layout.output_size.width, layout.output_size.height];
        let aspect = size[0] as f32 / size[1] as f32;
        let forward = (camera.target - eye).normalize().as_vec3();
        let view = glam::camera::rh::view::look_to_mat4(Vec3::ZERO, forward, Vec3::Y);

        let height_above_water = (eye.y - scene.water.height) as f32;
        // Near plane: nothing the camera sees of the water, or of the
        // mirrored scene below it, is closer than the camera's height. With
        // reverse Z in f32, a near plane of a micrometre costs no precision.
        let near = (0.5 * height_above_water).clamp(MIN_NEAR_PLANE as f32, 0.1);
        let (half_y, half_x) = half_angles(camera.fov_y, size);
        let projection = glam::camera::rh::proj::vulkan::perspective_infinite_reverse(2.0 * half_y, aspect, near);
        let reflection_half_y = half_y + layout.deviation;
        let reflection_half_x = half_x + layout.deviation;
        let reflection_aspect = reflection_half_x.tan() / reflection_half_y.tan();
        let reflection_projection = glam::camera::rh::proj::vulkan::perspective_infinite_reverse(
            2.0 * reflection_half_y,
            reflection_aspect,
            near,
        );
        Ok(Views {
            eye,
            output_size: layout.output_size,
            reflection_size: layout.reflection_size,
            view,
            view_proj: projection * view,
            reflection_view_proj: reflection_projection * view,
            near,
            half_fov: (half_y, half_x),
            reflection_half_fov: (reflection_half_y, reflection_half_x),
            water_height: (scene.water.height - eye.y) as f32,
            sky_distance: layout.sky_distance,
            distance_format: layout.distance_format,
        })
    }

    /// Where the water lies on screen, as the projected grid spreads it:
    /// the normalized-device y of the grid's first row (the screen edge
    /// whose eye rays fall most steeply) and of its last (the horizon, or
    /// the other edge when the horizon is off screen); None when the view
    /// shows no water. The camera has no roll, so the horizon is a row: an
    /// eye ray's y depends on the screen's y alone, linearly before the
    /// perspective divide, whose w is the same for every point of the
    /// near plane.
    pub fn water_rows(&self) -> Option<[f32; 2]> {
        let inverse = self.view_proj.as_dmat4().inverse();
        let rise = |y: f64| {
            let q = inverse * glam::DVec4::new(0.0, y, 1.0, 1.0);
            q.y / q.w
        };
        let (top, bottom) = (rise(-1.0), rise(1.0));
        match (top < 0.0, bottom < 0.0) {
            (false, false) => None,
            (true, true) => Some(if bottom <= top { [1.0, -1.0] } else { [-1.0, 1.0] }),
            _ => {
                let horizon = -1.0 + 2.0 * top / (top - bottom);
                let first = if bottom < 0.0 { 1.0 } else { -1.0 };
                Some([first, horizon as f32])
            }
        }
    }

    /// The projected grid's extent for displaced water whose surface rises
    /// and falls `crest` about the rest height and moves up to `choppiness`
    /// times that sideways: the grid's rows `rows` (`water_rows`) moved
    /// beyond their screen edges, and how far the grid reaches beyond the
    /// screen's sides (in normalized-device x past 1). A vertex at rest
    /// beyond an edge can be moved onto the screen; each edge row moves to
    /// where the vertex that can reach the edge rests (Johanson 2004 bounds
    /// the displaced volume the same way): beyond the near edge, one a
    /// crest lifts and pushes away; beyond a far edge (the view shows no
    /// horizon), one a trough lowers and pulls near. A row moves by at most
    /// a screen's height, and by that where the resting vertex would be
    /// behind the eye. The horizon's row stays. Unchanged for flat water.
    pub fn grid_margins(&self, rows: [f32; 2], crest: f64, choppiness: f64) -> ([f32; 2], f32) {
        if crest <= 0.0 {
            return (rows, 0.0);
        }
        let view_proj = self.view_proj.as_dmat4();
        let inverse = view_proj.inverse();
        let h = self.water_height as f64;
        let sideways = crest * choppiness.max(0.0) * 1.1;
        let [first, last] = [rows[0] as f64, rows[1] as f64];
        let mut widen = 0.0f64;
        // `edge`: the row's screen y; `beyond`: the direction past it on
        // screen; `lift`: +1 for the near edge (crests), -1 for a far one.
        let mut moved = |edge: f64, beyond: f64, lift: f64| -> f64 {
            let mut out = edge;
            for x in [-1.0, 0.0, 1.0] {
                let near = inverse * glam::DVec4::new(x, edge, 1.0, 1.0);
                let d = (near.truncate() / near.w).normalize();
                if d.y >= -1e-9 {
                    continue;
                }
                // Where the edge's eye ray meets the plane the surface reaches
                // there, and the rest point whose moved vertex can be on it.
                let on_surface = d * ((h + lift * crest) / d.y);
                let ahead = glam::DVec3::new(d.x, 0.0, d.z).normalize_or_zero();
                let outward = glam::DVec3::new(-ahead.z, 0.0, ahead.x) * x;
                let rest = on_surface - glam::DVec3::Y * (lift * crest) - ahead * (lift * sideways)
                    + outward * (sideways + crest);
                let clip = view_proj * rest.extend(1.0);
                if clip.w <= 1e-9 {
                    out = edge + beyond;
                    continue;
                }
                let (ndc_x, ndc_y) = (clip.x / clip.w, clip.y / clip.w);
                out = if beyond > 0.0 { out.max(ndc_y) } else { out.min(ndc_y) };
                if x != 0.0 {
                    widen = widen.max(ndc_x.abs() - 1.0);
                }
            }
            out.clamp(edge - 1.0, edge + 1.0)
        };
        let beyond = if first >= last { 1.0 } else { -1.0 };
        let first_out = moved(first, beyond, 1.0);
        // The last row is a far screen edge when the view shows no horizon:
        // its eye ray falls to the water.
        let far = inverse * glam::DVec4::new(0.0, last, 1.0, 1.0);
        let last_falls = last.abs() == 1.0 && (far.truncate() / far.w).normalize().y < -1e-6;
        let last_out = if last_falls { moved(last, -beyond, -1.0) } else { last };
        ([first_out as f32, last_out as f32], widen.clamp(0.0, 1.0) as f32)
    }

    /// The widest angle (radians) between neighbouring vertices of a
    /// projected grid of `grid` quads over `rows` (normalized-device y),
    /// `widen` past the screen's sides: the displaced mesh fades the waves
    /// its vertices are too far apart to follow (water.vert).
    pub fn grid_quad_angle(&self, grid: [u32; 2], rows: [f32; 2], widen: f32) -> f64 {
        let (half_y, half_x) = self.half_fov;
        let across = 2.0 * (1.0 + widen as f64) * (half_x as f64).tan() / grid[0].max(1) as f64;
        let up = (rows[0] - rows[1]).abs() as f64 * (half_y as f64).tan() / grid[1].max(1) as f64;
        across.max(up)
    }

    /// Object-to-eye-relative-world for an object's world transform (in f64,
    /// so the subtraction of the eye loses nothing).
    pub fn eye_relative(&self, transform: &DMat4) -> Mat4 {
        (DMat4::from_translation(-self.eye) * *transform).as_mat4()
    }

    pub fn to_eye(&self, p: DVec3) -> Vec3 {
        (p - self.eye).as_vec3()
    }

    /// Whether any part of world-space `bounds` can be inside the view of
    /// `view_proj` (eye-relative). Conservative: a box is dropped only when
    /// all its corners are outside one plane of the frustum.
    pub fn may_see(&self, view_proj: &Mat4, bounds: &Bounds) -> bool {
        let clips: Vec<Vec4> = bounds.corners().iter().map(|&c| *view_proj * self.to_eye(c).extend(1.0)).collect();
        let all = |f: &dyn Fn(&Vec4) -> bool| clips.iter().all(f);
        !(all(&|c| c.x < -c.w)
            || all(&|c| c.x > c.w)
            || all(&|c| c.y < -c.w)
            || all(&|c| c.y > c.w)
            // Reverse Z with an infinite far plane: in front of the near plane is z <= w.
            || all(&|c| c.z > c.w))
    }

    /// The part of `bounds` above the water, mirrored below it, or None if
    /// nothing of it stands above the water.
    pub fn mirrored_above_water(&self, bounds: &Bounds, water_height: f64) -> Option<Bounds> {
        if bounds.max.y <= water_height {
            return None;
        }
        let above_min_y = bounds.min.y.max(water_height);
        Some(Bounds {
            min: DVec3::new(bounds.min.x, 2.0 * water_height - bounds.max.y, bounds.min.z),
            max: DVec3::new(bounds.max.x, 2.0 * water_height - above_min_y, bounds.max.z),
        })
    }

    /// The scale from the typical constant, given in main-view uv, to the
    /// reflection map's uv, per axis.
    pub fn typical_uv_scale(&self) -> (f32, f32) {
        (
            self.half_fov.1.tan() / self.reflection_half_fov.1.tan(),
            self.half_fov.0.tan() / self.reflection_half_fov.0.tan(),
        )
    }
}
