//! The camera's views of a scene: the main projection, the wider reflection
//! projection, the render-target sizes and the sky distance. Everything is
//! eye-relative: world space translated so the camera is at the origin
//! (computed in f64 on the host), which keeps f32 precision on the GPU for
//! scenes far from the origin.

use ash::vk;
use glam::{DMat4, DVec3, Mat4, Vec3, Vec4};

use crate::error::{Error, Result};
use crate::optics;
use crate::scene::{Bounds, Scene};

/// Largest half-angle of the widened reflection projection.
const MAX_HALF_ANGLE: f32 = 80.0 * std::f32::consts::PI / 180.0;
/// Margin on the wave deviation bound (the normal map's filtering can
/// exceed the analytic slope by a little near its texels).
const DEVIATION_MARGIN: f32 = 1.1;
/// Decision: the reflection map keeps the main view's pixel density at its
/// centre as far as this many times the output's pixel count allows; past
/// that it spends the pixels it has over the wider field of view.
const MAX_REFLECTION_PIXEL_RATIO: f64 = 1.0;
/// Largest distance a 16-bit float holds with room to spare (65504 is the max).
const HALF_FLOAT_DISTANCE_LIMIT: f32 = 60000.0;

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
    /// The views of `scene`; an error when the reflection map cannot cover
    /// what the perturbed rays can reach (a field of view or aspect ratio so
    /// wide that a half-angle plus the waves' deviation passes 80 degrees).
    pub fn new(scene: &Scene) -> Result<Views> {
        let camera = &scene.camera;
        let eye = camera.position;
        let [width, height] = camera.size;
        let aspect = width as f32 / height as f32;
        let forward = (camera.target - eye).normalize().as_vec3();
        let view = glam::camera::rh::view::look_to_mat4(Vec3::ZERO, forward, Vec3::Y);

        let height_above_water = (eye.y - scene.water.height) as f32;
        // Near plane: nothing the camera sees of the water, or of the
        // mirrored scene below it, is closer than the camera's height. With
        // reverse Z in f32, a near plane of a micrometre costs no precision.
        let near = (0.5 * height_above_water).clamp(1e-6, 0.1);
        let half_y = camera.fov_y as f32 * 0.5;
        let half_x = (aspect * half_y.tan()).atan();
        let projection = glam::camera::rh::proj::vulkan::perspective_infinite_reverse(2.0 * half_y, aspect, near);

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
        let reflection_half_y = half_y + deviation;
        let reflection_half_x = half_x + deviation;
        let reflection_aspect = reflection_half_x.tan() / reflection_half_y.tan();
        let reflection_projection = glam::camera::rh::proj::vulkan::perspective_infinite_reverse(
            2.0 * reflection_half_y,
            reflection_aspect,
            near,
        );
        let scale_x = (reflection_half_x.tan() / half_x.tan()) as f64;
        let scale_y = (reflection_half_y.tan() / half_y.tan()) as f64;
        let density = (MAX_REFLECTION_PIXEL_RATIO / (scale_x * scale_y)).sqrt().min(1.0);
        let reflection_size = vk::Extent2D {
            width: ((width as f64 * scale_x * density).round() as u32).max(1),
            height: ((height as f64 * scale_y * density).round() as u32).max(1),
        };

        // d is at most the diagonal of the scene's bounds (P and the hit both
        // lie inside them); twice that is beyond every object.
        let bounds = scene.bounds();
        let diagonal = (bounds.max - bounds.min).length() as f32;
        let sky_distance = (2.0 * diagonal).max(1.0);
        let distance_format = if sky_distance > HALF_FLOAT_DISTANCE_LIMIT {
            vk::Format::R32G32B32A32_SFLOAT
        } else {
            vk::Format::R16G16B16A16_SFLOAT
        };

        Ok(Views {
            eye,
            output_size: vk::Extent2D { width, height },
            reflection_size,
            view,
            view_proj: projection * view,
            reflection_view_proj: reflection_projection * view,
            near,
            half_fov: (half_y, half_x),
            reflection_half_fov: (reflection_half_y, reflection_half_x),
            water_height: (scene.water.height - eye.y) as f32,
            sky_distance,
            distance_format,
        })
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
