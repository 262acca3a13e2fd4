//! The reference for the whole picture: a Whitted ray tracer of the frame,
//! supersampled over each pixel's footprint, on all cores. Every method's
//! final picture is judged against it end to end.
//!
//! Per ray through the pixel: the first front face (shaded as the scene
//! shader shades it, `SceneTracer::shade`), the water (the plane, or the
//! displaced surface, `lab::surface`), or the sky
//! (`sky_radiance`, lib/sky.glsl's). At the water point P, with the wave
//! normal N' read from the normal map as the GPU filters it:
//! - the reflected ray R' = reflect(E, N') is traced to its true hit or
//!   the sky;
//! - the refracted ray T' (Snell's law with N') is traced to the
//!   underwater geometry, whose colour the fog equation attenuates over
//!   the true path length s (deep water's colour where T' meets nothing);
//! - the two are mixed with the exact Fresnel reflectance at E·N' and
//!   its complement.
//!
//! It shares no lookup, map or table with the renderer: only the scene,
//! the camera's matrices and the normal map the frame's waves made.

use glam::{DVec2, DVec3, Vec2, Vec3, Vec4};
use rayon::prelude::*;

use super::raytrace::SceneTracer;
use super::surface::{SurfacePoint, WaterSurface};
use waterline::error::{Error, Result};
use waterline::gpu::readback::FloatImage;
use waterline::optics;
use waterline::output;
use waterline::scene::Scene;
use waterline::views::Views;

/// The rays per pixel the trade-off traces unless told (`--reference-rays`).
pub const DEFAULT_RAYS: u32 = 16;
/// The most rays per pixel: 16 by 16.
pub const MAX_RAYS: u32 = 256;

/// What the reference needs of a frame besides the scene.
pub struct ReferenceFrame<'a> {
    pub scene: &'a Scene,
    pub tracer: &'a SceneTracer,
    pub views: &'a Views,
    /// The frame's normal map, read back from the GPU.
    pub normals: &'a FloatImage,
    /// The water's surface: the plane, or the displaced waves.
    pub surface: &'a WaterSurface,
}

/// What a refracted ray met (`ReferenceFrame::refracted`).
pub struct Refracted {
    /// The underwater radiance, attenuated over the true path.
    pub radiance: Vec3,
    /// The eye-relative point it met and the path length to it.
    pub hit: Option<(DVec3, f64)>,
}

/// What every ray of a pixel saw first.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Seen {
    Sky,
    Water,
    Object(u32),
    /// Its rays saw different things: an edge.
    Mixed,
}

/// The traced picture.
pub struct Reference {
    pub width: u32,
    pub height: u32,
    pub rays: u32,
    /// Linear RGB radiance per pixel, the mean of its rays' (HDR: nothing
    /// is clamped before the picture's tone mapping).
    pub colour: Vec<Vec3>,
    /// The radiance along the reflected rays R' alone (before Fresnel),
    /// each clamped to 0..1 (as the lookup's 8-bit colour it is compared
    /// with), averaged over the pixel's rays that met the water
    /// (zero where none did): what a reflection lookup should read.
    pub reflection: Vec<Vec3>,
    /// The sun's glint alone (`sun_glint`), the mean over all the pixel's
    /// rays (zero where none met the water, and without wind).
    pub glint: Vec<Vec3>,
    pub seen: Vec<Seen>,
    /// The scene's exposure and tone mapping, which `image` applies as the
    /// renderer's output does.
    pub picture: waterline::picture::Picture,
}

impl Reference {
    /// As an 8-bit sRGB picture, exposed, tone mapped and encoded as the
    /// renderer's output is.
    pub fn image(&self) -> image::RgbImage {
        self.picture.image(self.width, self.height, &self.colour)
    }

    /// The reflection alone as an 8-bit sRGB picture.
    pub fn reflection_image(&self) -> image::RgbImage {
        let bytes: Vec<u8> = self.reflection.iter().flat_map(|c| c.to_array().map(output::srgb8)).collect();
        image::RgbImage::from_raw(self.width, self.height, bytes).expect("sized buffer")
    }

    pub fn seen_at(&self, x: u32, y: u32) -> Seen {
        self.seen[(y * self.width + x) as usize]
    }
}

/// The rays per pixel, checked: a square number (an n by n stratified
/// pattern) from 1 to `MAX_RAYS`.
pub fn check_rays(rays: u32) -> Result<u32> {
    let side = (rays as f64).sqrt().round() as u32;
    if rays == 0 || rays > MAX_RAYS || side * side != rays {
        return Err(Error::InvalidParameter(format!(
            "--reference-rays {rays}: the rays per pixel must be a square number from 1 to {MAX_RAYS} (1, 4, 9, 16, ..., 256)"
        )));
    }
    Ok(rays)
}

/// A hash of a pixel and a ray, as two numbers in [0, 1): the jitter of
/// the ray within its stratum (SplitMix64), the same on every run.
fn jitter(x: u32, y: u32, ray: u32) -> Vec2 {
    let mut z = ((x as u64) << 40) ^ ((y as u64) << 16) ^ ray as u64;
    let mut next = || {
        z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut r = z;
        r = (r ^ (r >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        r = (r ^ (r >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((r ^ (r >> 31)) >> 40) as f32 / (1u64 << 24) as f32
    };
    Vec2::new(next(), next())
}

fn smoothstep(edge0: f32, edge1: f32, x: f32) -> f32 {
    let t = ((x - edge0) / (edge1 - edge0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The sky's radiance along a direction: lib/sky.glsl's `sky_radiance`,
/// the gradient from horizon to zenith and the sun's disc and halo.
pub fn sky_radiance(scene: &Scene, dir: Vec3) -> Vec3 {
    sky_radiance_with_disc(scene, dir, 1.0)
}

/// The sky's radiance along a reflected ray: without the sun's disc when
/// the scene has a glint, which reflects the sun instead (`sun_glint`).
/// The reference traces the scene's glint whatever a frame's
/// `Lookup::glint`: the truth of a frame without its glint is the windless
/// scene's reference.
pub fn reflected_sky_radiance(scene: &Scene, dir: Vec3) -> Vec3 {
    sky_radiance_with_disc(scene, dir, if scene.water.wind_speed.is_some() { 0.0 } else { 1.0 })
}

/// The sun's glint at a water point whose full-resolution normal is
/// `wave_normal`, seen along `eye_dir` (`glint.frag`): the unresolved
/// ripples' lobe around that normal's slope, which the reference's rays,
/// many per pixel, spread over the footprint; zero without wind. (The
/// caller hides it where an object stands between the point and the sun.)
pub fn sun_glint(scene: &Scene, eye_dir: Vec3, wave_normal: Vec3) -> Vec3 {
    let Some(variance) = scene.water.unresolved_slope_variance() else { return Vec3::ZERO };
    let to_eye = -eye_dir;
    let to_sun = scene.sun.direction;
    let slope = glam::Vec2::new(-wave_normal.x, -wave_normal.z) / wave_normal.y.max(1e-4);
    let cos_h = to_eye.dot(optics::glint_half_vector(to_eye, to_sun)).clamp(0.0, 1.0);
    let fresnel = optics::fresnel_reflectance(cos_h, optics::AIR_IOR, scene.water.ior as f32);
    let lobe = optics::sun_glint(to_eye, to_sun, slope, glam::Vec2::splat(variance as f32));
    std::f32::consts::PI * scene.sun.colour * (fresnel * lobe)
}

fn sky_radiance_with_disc(scene: &Scene, dir: Vec3, disc: f32) -> Vec3 {
    let d = dir.normalize();
    let up = d.y.clamp(0.0, 1.0);
    let mut colour = scene.sky.horizon.lerp(scene.sky.zenith, up.sqrt());
    let sun = d.dot(scene.sun.direction).max(0.0);
    let halo = sun.powi(400);
    colour += scene.sun.colour * (smoothstep(0.99994, 0.99997, sun) * 20.0 * disc + halo * 0.6);
    colour
}

impl ReferenceFrame<'_> {
    /// The radiance along a ray from `origin` that leaves the water upwards,
    /// ignoring the water: the first front face, or the sky as reflected.
    fn above_water(&self, origin: DVec3, dir: DVec3) -> Vec3 {
        match self.tracer.trace(origin, dir, self.views.sky_distance as f64) {
            Some(hit) => self.tracer.shade(self.scene, &hit),
            None => reflected_sky_radiance(self.scene, dir.as_vec3()),
        }
    }

    /// The wave normal N' at the water point at rest at `rest` (eye-relative
    /// xz; P's own for flat water), read from the normal map as the GPU
    /// filters it.
    pub fn wave_normal_at(&self, rest: DVec2) -> Vec3 {
        self.normals.bilinear(self.surface.wave_uv(rest), true).truncate().normalize()
    }

    /// What the refracted ray T' = refract(E, N', 1/n) from the water point
    /// P meets: the underwater radiance, which the fog equation attenuates
    /// over the true path length (deep water's colour where T' meets
    /// nothing), and the hit's eye-relative point and path length.
    pub fn refracted(&self, point: DVec3, eye_dir: Vec3, wave_normal: Vec3) -> Refracted {
        let scene = self.scene;
        let ior = scene.water.ior as f32;
        let refract_dir = optics::refract(eye_dir, wave_normal, 1.0 / ior).normalize().as_dvec3();
        let deep = scene.water.colour;
        match self.tracer.trace(point + refract_dir * 1e-6, refract_dir, self.views.sky_distance as f64) {
            Some(hit) => {
                let transmitted = (-scene.water.density * hit.distance).exp() as f32;
                Refracted {
                    radiance: deep.lerp(self.tracer.shade(scene, &hit), transmitted),
                    hit: Some((point + refract_dir * hit.distance, hit.distance)),
                }
            }
            None => Refracted { radiance: deep, hit: None },
        }
    }

    /// The water's radiance at `met` seen along the unit eye direction
    /// `eye_dir`, the reflected radiance alone, and the glint alone (which
    /// the radiance includes).
    fn water(&self, met: SurfacePoint, eye_dir: DVec3) -> (Vec3, Vec3, Vec3) {
        let scene = self.scene;
        let point = met.point;
        let wave_normal = self.wave_normal_at(met.rest);
        let e = eye_dir.as_vec3();
        let mut reflect_dir = optics::reflect(e, wave_normal);
        // A reflected ray that points into the water meets the surface again
        // at a grazing angle, where the reflectance is near 1: it is taken to
        // go on as mirrored by the mean surface (the GPU's lookups do
        // something of the kind, reading the map at the horizon).
        reflect_dir.y = reflect_dir.y.abs().max(1e-6);
        let reflect_dir = reflect_dir.normalize().as_dvec3();
        let reflected = self.above_water(point + reflect_dir * 1e-6, reflect_dir);
        let underwater = self.refracted(point, e, wave_normal).radiance;
        let cos_alpha = (-e).dot(wave_normal).clamp(0.0, 1.0);
        let reflectance = optics::fresnel_reflectance(cos_alpha, optics::AIR_IOR, scene.water.ior as f32);
        // The sun is hidden where an object stands between P and it (the
        // renderer's glint does not know of this: glint.frag says why).
        // Traced only where there is a glint to hide.
        let to_sun = scene.sun.direction.as_dvec3();
        let glint = sun_glint(scene, e, wave_normal);
        let sunlit = glint == Vec3::ZERO
            || self.tracer.trace(point + to_sun * 1e-6, to_sun, self.views.sky_distance as f64).is_none();
        let glint = if sunlit { glint } else { Vec3::ZERO };
        (reflected * reflectance + underwater * (1.0 - reflectance) + glint, reflected, glint)
    }

    /// The eye-relative unit direction of the ray through the output
    /// position `pixel` (in pixels from the top left).
    pub fn eye_direction(&self, inverse_view_proj: glam::Mat4, pixel: Vec2) -> DVec3 {
        let size = self.views.output_size;
        let ndc = Vec2::new(pixel.x / size.width as f32, pixel.y / size.height as f32) * 2.0 - 1.0;
        let near = inverse_view_proj * Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
        (near.truncate() / near.w).as_dvec3().normalize()
    }

    /// One ray through the main view at the output position `pixel`
    /// (in pixels from the top left): its radiance, what it saw first, and
    /// where that is water, the reflected radiance and the glint alone.
    fn ray(&self, inverse_view_proj: glam::Mat4, pixel: Vec2) -> (Vec3, Seen, Option<(Vec3, Vec3)>) {
        let dir = self.eye_direction(inverse_view_proj, pixel);
        let met = self.surface.meet(dir);
        let water_t = met.map_or(f64::INFINITY, |m| m.distance);
        let max = (self.views.sky_distance as f64).min(water_t);
        if let Some(hit) = self.tracer.trace(DVec3::ZERO, dir, max) {
            return (self.tracer.shade(self.scene, &hit), Seen::Object(hit.object as u32), None);
        }
        if let Some(met) = met {
            let (radiance, reflected, glint) = self.water(met, dir);
            (radiance, Seen::Water, Some((reflected, glint)))
        } else {
            (sky_radiance(self.scene, dir.as_vec3()), Seen::Sky, None)
        }
    }

    /// Traces the whole picture with `rays` per pixel (a square number,
    /// `check_rays`), rows across the cores; `progress` counts the rows.
    pub fn render(&self, rays: u32, progress: &indicatif::ProgressBar) -> Reference {
        let size = self.views.output_size;
        let (width, height) = (size.width, size.height);
        let side = (rays as f64).sqrt().round() as u32;
        let inverse_view_proj = self.views.view_proj.inverse();
        let rows: Vec<Vec<(Vec3, Seen, Vec3, Vec3)>> = (0..height)
            .into_par_iter()
            .map(|y| {
                let row = (0..width)
                    .map(|x| {
                        let mut sum = Vec3::ZERO;
                        let (mut reflection, mut water_rays, mut glint) = (Vec3::ZERO, 0, Vec3::ZERO);
                        let mut seen: Option<Seen> = None;
                        for ray in 0..side * side {
                            let (i, j) = (ray % side, ray / side);
                            // One ray goes through the pixel's centre, as the
                            // renderer samples; more are jittered in their strata.
                            let within = if side == 1 { Vec2::splat(0.5) } else { jitter(x, y, ray) };
                            let offset = (Vec2::new(i as f32, j as f32) + within) / side as f32;
                            let (radiance, what, reflected) =
                                self.ray(inverse_view_proj, Vec2::new(x as f32, y as f32) + offset);
                            if let Some((r, g)) = reflected {
                                reflection += r.clamp(Vec3::ZERO, Vec3::ONE);
                                glint += g;
                                water_rays += 1;
                            }
                            // Radiance is averaged as it is, HDR, and the picture's
                            // tone mapping applied to the mean (as a camera's
                            // pixel integrates light); it was clamped per ray when
                            // the output had no tone mapping, which kept a sun's
                            // disc from bleeding over its edge pixels.
                            sum += radiance;
                            seen = match seen {
                                None => Some(what),
                                Some(s) if s == what => Some(s),
                                Some(_) => Some(Seen::Mixed),
                            };
                        }
                        let reflection = if water_rays > 0 { reflection / water_rays as f32 } else { Vec3::ZERO };
                        let rays = (side * side) as f32;
                        (sum / rays, seen.unwrap_or(Seen::Mixed), reflection, glint / rays)
                    })
                    .collect();
                progress.inc(1);
                row
            })
            .collect();
        let (mut colour, mut seen, mut reflection, mut glint) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for (c, s, r, g) in rows.into_iter().flatten() {
            colour.push(c);
            seen.push(s);
            reflection.push(r);
            glint.push(g);
        }
        Reference { width, height, rays: side * side, colour, seen, reflection, glint, picture: self.scene.picture }
    }
}

/// The reference of the frame `renderer` rendered last, `frame` of
/// `scene`: its views and the normal map its waves made, read back, and
/// the objects where `frame` places them. `rays` per pixel (`check_rays`).
pub fn trace_rendered(
    gpu: &waterline::gpu::Gpu,
    renderer: &waterline::renderer::Renderer,
    scene: &Scene,
    frame: &waterline::frame::Frame,
    rays: u32,
    progress: &indicatif::ProgressBar,
) -> Result<Reference> {
    let rays = check_rays(rays)?;
    let normals = renderer.read_normal_map(gpu)?;
    normals.check_finite()?;
    let views = renderer.views();
    let placements = waterline::frame::place_objects(scene, &frame.transforms)?;
    let uniforms = waterline::passes::FrameInputs::new(scene, views, &placements, frame).uniforms;
    let tracer = SceneTracer::new(scene, &placements, views.eye)?;
    let surface = WaterSurface::new(&scene.water, &uniforms);
    let traced = ReferenceFrame { scene, tracer: &tracer, views, normals: &normals, surface: &surface };
    Ok(traced.render(rays, progress))
}
