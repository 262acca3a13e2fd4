//! The truth: each water pixel's perturbed ray traced to the scene's
//! triangles, with host copies of how the GPU samples its maps.

use glam::{Mat4, Vec2, Vec3, Vec4};

use crate::gpu::readback::FloatImage;
use crate::lab::raytrace::{Hit, SceneTracer};
use crate::optics;
use crate::scene::Scene;
use crate::views::Views;

/// The truth for one water pixel.
#[derive(Clone, Copy, Debug)]
pub(super) struct Truth {
    /// Where the true hit (or, for the sky, the direction R') shows in the
    /// reflection map, if it shows there.
    pub(super) uv: Option<Vec2>,
    pub(super) hit: Option<Hit>,
    /// The reflected colour a perfect lookup would give.
    pub(super) colour: Vec3,
}

/// Host copies of the GPU's view of a frame.
pub(super) struct MapFrame<'a> {
    pub(super) views: &'a Views,
    pub(super) reflection: &'a FloatImage,
    pub(super) normals: &'a FloatImage,
    pub(super) inverse_reflection_view_proj: Mat4,
    pub(super) wave_origin: Vec2,
    pub(super) inverse_tile: f32,
}

/// Bilinear read of a float image at uv, repeating or clamping at the edges,
/// as the GPU's linear sampler reads it.
pub(super) fn bilinear(image: &FloatImage, uv: Vec2, repeat: bool) -> Vec4 {
    let (w, h) = (image.width as i64, image.height as i64);
    let x = uv.x as f64 * w as f64 - 0.5;
    let y = uv.y as f64 * h as f64 - 0.5;
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = ((x - x0) as f32, (y - y0) as f32);
    let texel = |i: i64, j: i64| {
        let (i, j) = if repeat { (i.rem_euclid(w), j.rem_euclid(h)) } else { (i.clamp(0, w - 1), j.clamp(0, h - 1)) };
        Vec4::from(image.at(i as u32, j as u32))
    };
    let (i, j) = (x0 as i64, y0 as i64);
    let top = texel(i, j).lerp(texel(i + 1, j), fx);
    let bottom = texel(i, j + 1).lerp(texel(i + 1, j + 1), fx);
    top.lerp(bottom, fy)
}

/// Nearest read at uv, clamped, as the distance sampler reads it.
pub(super) fn nearest(image: &FloatImage, uv: Vec2) -> Vec4 {
    let i = ((uv.x * image.width as f32).floor() as i64).clamp(0, image.width as i64 - 1);
    let j = ((uv.y * image.height as f32).floor() as i64).clamp(0, image.height as i64 - 1);
    Vec4::from(image.at(i as u32, j as u32))
}

pub(super) fn inside(uv: Vec2) -> bool {
    (0.0..=1.0).contains(&uv.x) && (0.0..=1.0).contains(&uv.y)
}

impl MapFrame<'_> {
    /// Where an eye-relative point above the water shows in the reflection map.
    pub(super) fn reflection_uv(&self, point: Vec3) -> Vec2 {
        let mirrored = optics::mirror_point(point, self.views.water_height);
        optics::clip_to_uv(self.views.reflection_view_proj * mirrored.extend(1.0))
    }

    /// The object the reflection map shows at uv: the map's eye ray through
    /// uv crosses the plane and goes on into the mirrored scene, which in the
    /// real scene is the mirror ray from that crossing. None for the sky, or
    /// above the map's horizon.
    pub(super) fn shown_object(&self, tracer: &SceneTracer, uv: Vec2) -> Option<usize> {
        let ndc = uv * 2.0 - 1.0;
        let near = self.inverse_reflection_view_proj * Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
        let dir = (near.truncate() / near.w).as_dvec3().normalize();
        if dir.y >= -1e-9 {
            return None;
        }
        let crossing = dir * (self.views.water_height as f64 / dir.y);
        let up = glam::DVec3::new(dir.x, -dir.y, dir.z);
        tracer.trace(crossing + up * 1e-6, up, self.views.sky_distance as f64).map(|hit| hit.object)
    }

    /// The truth at main-view pixel (x, y); None where the perturbed ray
    /// points below the horizon.
    pub(super) fn truth(&self, scene: &Scene, tracer: &SceneTracer, x: u32, y: u32) -> Option<Truth> {
        let size = self.views.output_size;
        let ndc = Vec2::new((x as f32 + 0.5) / size.width as f32, (y as f32 + 0.5) / size.height as f32) * 2.0 - 1.0;
        let near = self.views.view_proj.inverse() * Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
        let dir = (near.truncate() / near.w).as_dvec3().normalize();
        if dir.y >= 0.0 {
            return None;
        }
        let h = self.views.water_height as f64;
        let surface_point = dir * (h / dir.y);
        let wave_uv = self.wave_origin + Vec2::new(surface_point.x as f32, surface_point.z as f32) * self.inverse_tile;
        let wave_normal = bilinear(self.normals, wave_uv, true).truncate().as_dvec3().normalize();
        let reflect_dir = dir - 2.0 * wave_normal.dot(dir) * wave_normal;
        if reflect_dir.y <= 0.0 {
            return None;
        }
        let sky = self.views.sky_distance as f64;
        let hit = tracer.trace(surface_point + reflect_dir * 1e-6, reflect_dir, sky);
        let truth = match hit {
            Some(hit) => {
                let uv = self.reflection_uv(hit.point.as_vec3());
                let expected = optics::distance_beyond_plane(
                    optics::mirror_point(hit.point.as_vec3(), self.views.water_height),
                    self.views.water_height,
                );
                let shown = inside(uv) && {
                    let d = nearest(self.reflection, uv).w;
                    (d - expected).abs() <= 0.02 * expected + 0.05
                };
                let colour = if shown {
                    bilinear(self.reflection, uv, false).truncate()
                } else {
                    shade(scene, &hit, reflect_dir)
                };
                Truth { uv: shown.then_some(uv), hit: Some(hit), colour }
            }
            None => {
                let m = optics::mirror_direction(reflect_dir.as_vec3());
                let uv = optics::clip_to_uv(self.views.reflection_view_proj * m.extend(0.0));
                let colour = if inside(uv) { bilinear(self.reflection, uv, false).truncate() } else { Vec3::ZERO };
                Truth { uv: inside(uv).then_some(uv), hit: None, colour }
            }
        };
        Some(truth)
    }
}

/// The scene shader's lighting at a traced hit, for hits the reflection map
/// does not show (the face normal, turned towards the ray's origin, stands in
/// for the interpolated one; textures are not sampled).
pub(super) fn shade(scene: &Scene, hit: &Hit, ray_dir: glam::DVec3) -> Vec3 {
    let object = &scene.objects[hit.object];
    let normal = if hit.normal.dot(ray_dir) > 0.0 { -hit.normal } else { hit.normal };
    let sun = normal.as_vec3().dot(scene.sun.direction).max(0.0);
    object.colour * (scene.sun.ambient + scene.sun.colour * sun)
}
