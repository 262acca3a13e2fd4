//! The truth: each water pixel's perturbed ray traced to the scene's
//! triangles, with host copies of how the GPU samples its maps; and a
//! frame with its truth and reference pictures traced (`TracedFrame`).

use glam::{DVec3, Mat4, Vec2, Vec3, Vec4};

use rayon::prelude::*;

use crate::raytrace::{Hit, SceneTracer};
use crate::reference::ReferenceFrame;
use crate::surface::WaterSurface;
use waterline::error::{Error, Result};
use waterline::frame::{place_objects, Frame};
use waterline::gpu::readback::FloatImage;
use waterline::gpu::Gpu;
use waterline::optics;
use waterline::passes::FrameInputs;
use waterline::renderer::Renderer;
use waterline::scene::Scene;
use waterline::views::Views;

/// The truth for one water pixel.
#[derive(Clone, Copy, Debug)]
pub(super) struct Truth {
    /// Where the true hit (or, for the sky, the direction R') shows in the
    /// reflection map, if it shows there.
    pub(super) uv: Option<Vec2>,
    pub(super) hit: Option<Hit>,
    /// The reflected colour a perfect lookup would give.
    pub(super) colour: Vec3,
    /// P, where the pixel's eye ray meets the water (eye-relative), and R'.
    pub(super) surface_point: DVec3,
    pub(super) reflect_dir: DVec3,
}

/// Host copies of the GPU's view of a frame.
pub(super) struct MapFrame<'a> {
    pub(super) views: &'a Views,
    pub(super) reflection: &'a FloatImage,
    pub(super) normals: &'a FloatImage,
    pub(super) inverse_reflection_view_proj: Mat4,
    pub(super) surface: &'a WaterSurface,
}

/// A distance in the map within 0.1 % of d_sky reads as the sky (the
/// shaders' `wl_is_sky`).
const SKY_SHOWN: f32 = 0.999;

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

    /// The unit direction from `point` (eye-relative) to what the reflection
    /// map shows at uv: the point at the distance d stored there (read
    /// nearest, as the lookups read it), or, where it holds d_sky (or uv is
    /// above the map's horizon), the sky's direction there.
    pub(super) fn shown_direction(&self, point: DVec3, uv: Vec2) -> DVec3 {
        let ndc = uv * 2.0 - 1.0;
        let near = self.inverse_reflection_view_proj * Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
        let dir = (near.truncate() / near.w).as_dvec3().normalize();
        let d = self.reflection.nearest(uv).w;
        if d >= self.views.sky_distance * 0.999 || dir.y >= -1e-9 {
            return DVec3::new(dir.x, -dir.y, dir.z);
        }
        let h = self.views.water_height as f64;
        let mirrored = dir * (h / dir.y + d as f64);
        let shown = DVec3::new(mirrored.x, 2.0 * h - mirrored.y, mirrored.z);
        (shown - point).normalize()
    }

    /// The truth at main-view pixel (x, y); None where the perturbed ray
    /// points below the horizon.
    pub(super) fn truth(&self, scene: &Scene, tracer: &SceneTracer, x: u32, y: u32) -> Option<Truth> {
        let size = self.views.output_size;
        let ndc = Vec2::new((x as f32 + 0.5) / size.width as f32, (y as f32 + 0.5) / size.height as f32) * 2.0 - 1.0;
        let near = self.views.view_proj.inverse() * Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
        let dir = (near.truncate() / near.w).as_dvec3().normalize();
        let met = self.surface.meet(dir)?;
        let surface_point = met.point;
        let wave_normal = self.normals.bilinear(self.surface.wave_uv(met.rest), true).truncate().as_dvec3().normalize();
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
                    let d = self.reflection.nearest(uv).w;
                    (d - expected).abs() <= 0.02 * expected + 0.05
                };
                let colour =
                    if shown { self.reflection.bilinear(uv, false).truncate() } else { tracer.shade(scene, &hit) };
                Truth { uv: shown.then_some(uv), hit: Some(hit), colour, surface_point, reflect_dir }
            }
            None => {
                // R' meets the sky: the map shows it in R''s direction, unless
                // something the eye sees in that direction stands there (R'
                // from P passes beside or over it). Then no texel shows the
                // right answer: the truth is not in the map, and its colour is
                // the sky traced. (Counted as shown, it scored DBS right where
                // it reads that object, and the paper's iteration wrong where
                // it reads the sky.)
                let m = optics::mirror_direction(reflect_dir.as_vec3());
                let uv = optics::clip_to_uv(self.views.reflection_view_proj * m.extend(0.0));
                let shown = inside(uv) && self.reflection.nearest(uv).w >= SKY_SHOWN * self.views.sky_distance;
                let colour = if shown {
                    self.reflection.bilinear(uv, false).truncate()
                } else {
                    crate::reference::reflected_sky_radiance(scene, reflect_dir.as_vec3())
                };
                Truth { uv: shown.then_some(uv), hit: None, colour, surface_point, reflect_dir }
            }
        };
        Some(truth)
    }
}

/// One frame with everything traced for it: the maps read back, the truth
/// at each water pixel and the reference pictures. Every method is then
/// rendered at `frame` with its own lookup.
pub(super) struct TracedFrame {
    /// The frame, with DBS (its maps do not depend on the method).
    pub(super) frame: Frame,
    pub(super) views: Views,
    pub(super) reflection: FloatImage,
    pub(super) refraction: FloatImage,
    pub(super) normals: FloatImage,
    pub(super) surface: WaterSurface,
    pub(super) tracer: SceneTracer,
    /// The water pixels (where DBS's analysis wrote), row by row, and the
    /// truth at each.
    pub(super) pixels: Vec<(u32, u32)>,
    pub(super) truths: Vec<Option<Truth>>,
    /// The supersampled reference, its reflection alone, and the
    /// reference of a ray per pixel centre.
    pub(super) reference: image::RgbImage,
    /// The supersampled reference's radiance and its sun glint alone, and
    /// the reference made ready for HDR-FLIP (once for every method).
    pub(super) reference_radiance: Vec<glam::Vec3>,
    pub(super) reference_glint: Vec<glam::Vec3>,
    pub(super) reference_hdr: crate::hdr_flip::HdrFlipReference,
    pub(super) reflection_traced: image::RgbImage,
    pub(super) centre: image::RgbImage,
}

impl TracedFrame {
    /// Renders `frame` with DBS, reads its maps back and traces the truth
    /// and the reference pictures (`rays` per pixel); `progress` counts the
    /// reference's rows.
    pub(super) fn trace(
        gpu: &Gpu,
        scene: &Scene,
        renderer: &mut Renderer,
        frame: Frame,
        rays: u32,
        progress: &indicatif::ProgressBar,
    ) -> Result<TracedFrame> {
        renderer.render(gpu, &frame)?;
        let reflection = renderer.read_reflection_map(gpu)?;
        let refraction = renderer.read_refraction_map(gpu)?;
        let normals = renderer.read_normal_map(gpu)?;
        let analysis = renderer.read_analysis(gpu)?.ok_or_else(|| Error::Unsupported("no analysis target".into()))?;
        reflection.check_finite()?;
        refraction.check_finite()?;
        normals.check_finite()?;
        let views = renderer.views().clone();
        let placements = place_objects(scene, &frame.transforms)?;
        let u = FrameInputs::new(scene, &views, &placements, &frame).uniforms;
        let tracer = SceneTracer::new(scene, &placements, views.eye)?;
        let (width, height) = (views.output_size.width, views.output_size.height);
        let pixels: Vec<(u32, u32)> = (0..height)
            .flat_map(|y| (0..width).map(move |x| (x, y)))
            .filter(|&(x, y)| analysis.at(x, y).iter().any(|c| *c != 0.0))
            .collect();
        let mut traced = TracedFrame {
            frame,
            views,
            reflection,
            refraction,
            normals,
            surface: WaterSurface::new(&scene.water, &u),
            tracer,
            pixels,
            truths: Vec::new(),
            reference: image::RgbImage::new(1, 1),
            reference_radiance: Vec::new(),
            reference_glint: Vec::new(),
            reference_hdr: Default::default(),
            reflection_traced: image::RgbImage::new(1, 1),
            centre: image::RgbImage::new(1, 1),
        };
        // The truth, traced once per water pixel across the cores.
        let map = traced.map_frame();
        let truths = traced.pixels.par_iter().map(|&(x, y)| map.truth(scene, &traced.tracer, x, y)).collect();
        // The whole picture: supersampled, and with one ray through each
        // pixel's centre as the renderer samples it, which shares the
        // renderer's aliasing of the waves and so isolates the optics.
        let whole = traced.whole(scene);
        let supersampled = whole.render(rays, progress);
        let centre = whole.render(1, progress).image();
        traced.truths = truths;
        traced.reference = supersampled.image();
        traced.reflection_traced = supersampled.reflection_image();
        traced.reference_hdr = crate::hdr_flip::HdrFlipReference::new(&supersampled.colour, width, height);
        traced.reference_radiance = supersampled.colour;
        traced.reference_glint = supersampled.glint;
        traced.centre = centre;
        Ok(traced)
    }

    /// The whole frame's tracer (`lab::reference`) of this frame.
    pub(super) fn whole<'a>(&'a self, scene: &'a Scene) -> ReferenceFrame<'a> {
        ReferenceFrame {
            scene,
            tracer: &self.tracer,
            views: &self.views,
            normals: &self.normals,
            surface: &self.surface,
        }
    }

    pub(super) fn map_frame(&self) -> MapFrame<'_> {
        MapFrame {
            views: &self.views,
            reflection: &self.reflection,
            normals: &self.normals,
            inverse_reflection_view_proj: self.views.reflection_view_proj.inverse(),
            surface: &self.surface,
        }
    }
}
