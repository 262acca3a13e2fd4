//! The optics of docs/DESIGN.md in plain Rust,
//! with no Vulkan in it: the same functions as `crates/shaders/shaders-glsl/lib/optics.glsl` (most of them
//! `crates/shaders/shaders-glsl/lib/waterline_lookup.glsl`'s, named with `wl_` before them), used by the host (Fresnel
//! facts, the reflection projection, reference computations) and by tests
//! that hold the GLSL to them.
//!
//! Positions are eye-relative (the camera at the origin) and the water plane
//! is `y = plane_height`, below the eye.

use glam::{Vec2, Vec3, Vec4};

/// Air's and water's refractive indices (docs/DESIGN.md, "Refraction, Fresnel and the mix").
pub const AIR_IOR: f32 = 1.0;
pub const WATER_IOR: f32 = 1.333;

/// Distance from the water plane to `point` along the eye ray through it:
/// `d` for a mirrored point in the reflection map, `s` for an underwater
/// point in the refraction map. Eye at the origin, `point.y < plane_height < 0`.
/// A point not below the plane gets 0.
pub fn distance_beyond_plane(point: Vec3, plane_height: f32) -> f32 {
    let below = point.y.min(plane_height);
    point.length() * (1.0 - plane_height / below)
}

/// M: mirrors a point in the plane `y = plane_height`.
pub fn mirror_point(p: Vec3, plane_height: f32) -> Vec3 {
    Vec3::new(p.x, 2.0 * plane_height - p.y, p.z)
}

/// M for directions.
pub fn mirror_direction(v: Vec3) -> Vec3 {
    Vec3::new(v.x, -v.y, v.z)
}

/// `reflect(E, N)` as GLSL defines it.
pub fn reflect(incident: Vec3, normal: Vec3) -> Vec3 {
    incident - 2.0 * normal.dot(incident) * normal
}

/// `refract(E, N, eta)` as GLSL defines it (zero under total internal reflection).
pub fn refract(incident: Vec3, normal: Vec3, eta: f32) -> Vec3 {
    let cos_i = normal.dot(incident);
    let k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
    if k < 0.0 {
        Vec3::ZERO
    } else {
        eta * incident - (eta * cos_i + k.sqrt()) * normal
    }
}

/// Projective texture coordinate of a clip-space position. A point behind
/// the eye (w <= 0, possible for a perturbed ray) shows nowhere in the map:
/// its coordinate is put far outside it, finite.
pub fn clip_to_uv(clip: Vec4) -> Vec2 {
    if clip.w > 1e-6 {
        Vec2::new(clip.x, clip.y) / clip.w * 0.5 + 0.5
    } else {
        Vec2::splat(BEHIND_THE_EYE_UV)
    }
}

/// The steepest the refraction lookups let T' rise: `wl_refracted_down`'s
/// WL_MIN_DESCENT (a wave facing away from the eye can turn T' level).
pub const MIN_DESCENT: f32 = 0.05;

/// T' = refract(E, N', eta), held at least `MIN_DESCENT` downwards
/// (`wl_refracted_down`).
pub fn refracted_down(incident: Vec3, normal: Vec3, eta: f32) -> Vec3 {
    let mut t = refract(incident, normal, eta);
    t.y = t.y.min(-MIN_DESCENT);
    t
}

/// The depth below the plane of the underwater point the refraction map
/// shows with path `s` at the coordinate of the eye-relative point `q`
/// (`wl_depth_of_path`).
pub fn depth_of_path(q: Vec3, s: f32) -> f32 {
    s * (-q.normalize().y).max(0.0)
}

/// Where `clip_to_uv` puts a point behind the eye (the same in GLSL).
pub const BEHIND_THE_EYE_UV: f32 = -1.0e6;

/// Exact unpolarised dielectric Fresnel reflectance from medium `n1` into
/// `n2` at `cos_incidence`; 1 under total internal reflection.
pub fn fresnel_reflectance(cos_incidence: f32, n1: f32, n2: f32) -> f32 {
    let (rs, rp, tir) = fresnel_amplitudes(cos_incidence, n1, n2);
    if tir {
        1.0
    } else {
        (0.5 * (rs * rs + rp * rp)).min(1.0)
    }
}

/// The s- and p-polarised reflectance of the same interface.
pub fn fresnel_polarised(cos_incidence: f32, n1: f32, n2: f32) -> (f32, f32) {
    let (rs, rp, tir) = fresnel_amplitudes(cos_incidence, n1, n2);
    if tir {
        (1.0, 1.0)
    } else {
        (rs * rs, rp * rp)
    }
}

fn fresnel_amplitudes(cos_incidence: f32, n1: f32, n2: f32) -> (f32, f32, bool) {
    let cos_i = cos_incidence.clamp(0.0, 1.0);
    let eta = n1 / n2;
    let sin_t2 = eta * eta * (1.0 - cos_i * cos_i);
    let cos_t = (1.0 - sin_t2).max(0.0).sqrt();
    let rs = (n1 * cos_i - n2 * cos_t) / (n1 * cos_i + n2 * cos_t).max(1e-20);
    let rp = (n2 * cos_i - n1 * cos_t) / (n2 * cos_i + n1 * cos_t).max(1e-20);
    (rs, rp, sin_t2 >= 1.0)
}

/// The two Fresnel terms the water shader reads at `cos(alpha)`: the
/// air-to-water reflectance at the eye angle alpha, and the water-to-air
/// transmittance of underwater light at the matching angle theta,
/// `sin(theta) = sin(alpha) / n`. By Stokes reciprocity the water side
/// reflects at theta exactly what the air side reflects at alpha, so the
/// transmittance is computed from the air side: near grazing, theta lies
/// within f32 rounding of the critical angle, where the water-side formula
/// loses its digits (and may even report total internal reflection).
pub fn fresnel_terms(cos_alpha: f32, ior: f32) -> (f32, f32) {
    let reflectance = fresnel_reflectance(cos_alpha.clamp(0.0, 1.0), AIR_IOR, ior);
    (reflectance, 1.0 - reflectance)
}

/// The nodes and weights of 8-point Gauss-Hermite quadrature (weight
/// e^(-x^2)), the positive half; the same in lib/optics.glsl.
const HERMITE_X: [f32; 4] = [0.381_187, 1.157_193_7, 1.981_656_8, 2.930_637_4];
const HERMITE_W: [f32; 4] = [0.661_147, 0.207_802_33, 0.017_077_98, 0.000_199_6];

/// The reflectance from `n1` into `n2` averaged over Gaussian slopes of
/// standard deviation `sigma` per axis about a mean normal at `cos_alpha`
/// to the eye: the Fresnel term of a footprint of filtered waves. Each
/// slope weighs its probability alone, since the water is a flat plane
/// with normals in a map (no facet is foreshortened or hidden); a slope
/// that turns the normal from the eye counts as grazing. 8 by 8
/// Gauss-Hermite points, as lib/optics.glsl's `mean_fresnel_reflectance`.
pub fn mean_fresnel_reflectance(cos_alpha: f32, sigma: f32, n1: f32, n2: f32) -> f32 {
    let c = cos_alpha.clamp(0.0, 1.0);
    if sigma <= 0.0 {
        return fresnel_reflectance(c, n1, n2);
    }
    let to_eye = Vec3::new((1.0 - c * c).sqrt(), c, 0.0);
    let node = |i: usize| (if i < 4 { -1.0 } else { 1.0 }) * HERMITE_X[i % 4] * std::f32::consts::SQRT_2 * sigma;
    let mut sum = 0.0;
    for i in 0..8 {
        for j in 0..8 {
            let n = Vec3::new(-node(i), 1.0, -node(j)).normalize();
            sum += HERMITE_W[i % 4] * HERMITE_W[j % 4] * fresnel_reflectance(to_eye.dot(n), n1, n2);
        }
    }
    sum / std::f32::consts::PI
}

/// The normal of the mean slope of slope moments `(dh/dx, dh/dz,
/// (dh/dx)^2, (dh/dz)^2)`, unit (lib/waterline_lookup.glsl's
/// `wl_mean_slope_normal`).
pub fn mean_slope_normal(moments: Vec4) -> Vec3 {
    Vec3::new(-moments.x, 1.0, -moments.y).normalize()
}

/// The slopes' variance along x and z from their moments, never negative
/// (`wl_slope_variance`).
pub fn slope_variance(moments: Vec4) -> Vec2 {
    (Vec2::new(moments.z, moments.w) - Vec2::new(moments.x, moments.y) * Vec2::new(moments.x, moments.y))
        .max(Vec2::ZERO)
}

/// The slopes' variance along the eye's horizontal direction; straight
/// down, the mean of the two (`wl_slope_variance_along`).
pub fn slope_variance_along(variance: Vec2, eye_dir: Vec3) -> f32 {
    let along = Vec2::new(eye_dir.x * eye_dir.x, eye_dir.z * eye_dir.z);
    (along.dot(variance) + 0.5e-12 * (variance.x + variance.y)) / (along.x + along.y + 1e-12)
}

/// The least slope variance of the glint's lobe, per axis: the sky's sun
/// disc (an angular radius of 0.0095 rad) mirrored by facets spread over
/// half its angle (`WL_MIN_GLINT_VARIANCE`).
pub const MIN_GLINT_VARIANCE: f32 = 5.6e-6;

/// The most the glint's lobe gives: a mirror's, the sun's radiance E over
/// the sky's sun disc's solid angle, 2.83e-4 sr (`WL_MAX_GLINT_LOBE`).
pub const MAX_GLINT_LOBE: f32 = 3530.0;

/// erfc(x) for x >= 0, Abramowitz and Stegun 7.1.26 (`wl_erfc`), its
/// constants as the book prints them (f32 rounds them, as GLSL does).
#[allow(clippy::excessive_precision)]
pub fn erfc(x: f32) -> f32 {
    let t = 1.0 / (1.0 + 0.3275911 * x);
    t * (0.254829592 + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429)))) * (-x * x).exp()
}

/// Smith's Lambda for Gaussian slopes of variance `var` along a direction
/// whose cosine to the vertical is `mu`, times `mu`
/// (`wl_cos_times_smith_lambda`).
pub fn cos_times_smith_lambda(mu: f32, var: f32) -> f32 {
    let spread = (1.0 - mu * mu).max(0.0).sqrt() * (2.0 * var).sqrt();
    let nu = (mu / spread.max(1e-20)).min(1e4);
    0.5 * (spread * (-nu * nu).exp() * 0.56418958 - mu * erfc(nu))
}

/// The sun's glint over the sun's irradiance and the Fresnel reflectance at
/// V.H: Gaussian slopes of mean `mean_slope` and per-axis `variance`
/// mirroring the sun (`to_sun`) to the eye (`to_eye`), with Smith's
/// shadowing (`wl_sun_glint`, which says more).
pub fn sun_glint(to_eye: Vec3, to_sun: Vec3, mean_slope: Vec2, variance: Vec2) -> f32 {
    let var = variance.max(Vec2::splat(MIN_GLINT_VARIANCE));
    // Both kept above the horizontal, so that H never vanishes.
    let vy = to_eye.y.max(0.0);
    let ly = to_sun.y.max(1e-6);
    let h = glint_half_vector(to_eye, to_sun);
    let hy = h.y.max(1e-4);
    let off = Vec2::new(-h.x, -h.z) / hy - mean_slope;
    let density = (-0.5 * (off * off).dot(Vec2::ONE / var)).exp() / (std::f32::consts::TAU * (var.x * var.y).sqrt());
    let shadowed = vy
        + cos_times_smith_lambda(vy, slope_variance_along(var, to_eye))
        + vy * cos_times_smith_lambda(ly, slope_variance_along(var, to_sun)) / ly;
    let lit = if to_sun.y >= 1e-6 { 1.0 } else { 0.0 };
    lit * (density / (4.0 * hy.powi(4) * shadowed.max(1e-30))).min(MAX_GLINT_LOBE)
}

/// The half vector of the glint, `normalize(to_eye + to_sun)` with both
/// kept above the horizontal (so that it never vanishes), whose cosine
/// with `to_eye` the Fresnel term is read at (`wl_glint_half_vector`).
pub fn glint_half_vector(to_eye: Vec3, to_sun: Vec3) -> Vec3 {
    Vec3::new(to_eye.x + to_sun.x, to_eye.y.max(0.0) + to_sun.y.max(1e-6), to_eye.z + to_sun.z).normalize()
}

/// `R'` with the mean slope moved by one standard deviation along x (axis
/// 0) or z (axis 1), mirrored back up where it dips into the water
/// (`wl_lobe_ray`).
pub fn lobe_ray(eye_dir: Vec3, moments: Vec4, axis: usize) -> Vec3 {
    let step = if axis == 0 { Vec2::X } else { Vec2::Y };
    let slope = Vec2::new(moments.x, moments.y) + step * slope_variance(moments).map(f32::sqrt);
    let ray = reflect(eye_dir, Vec3::new(-slope.x, 1.0, -slope.y).normalize());
    Vec3::new(ray.x, ray.y.abs(), ray.z)
}

/// The slope lobe's two axes (uv) from where DBS at distance `t` looks with
/// the mean slope: through `reflection_view_proj` (the
/// map's Pr V, which sees the mirrored scene) from `surface_point` on the
/// plane, which is its own mirror; the direction projected apart from P,
/// as wl_reflection_along does it.
fn lobe_axes(
    reflection_view_proj: glam::Mat4,
    surface_point: Vec3,
    eye_dir: Vec3,
    moments: Vec4,
    t: f32,
) -> (Vec2, Vec2) {
    let clip = reflection_view_proj * Vec4::from((surface_point, 1.0));
    let uv = |dir: Vec3| clip_to_uv(clip + reflection_view_proj * Vec4::from((mirror_direction(dir) * t, 0.0)));
    let centre = uv(reflect(eye_dir, mean_slope_normal(moments)));
    (uv(lobe_ray(eye_dir, moments, 0)) - centre, uv(lobe_ray(eye_dir, moments, 1)) - centre)
}

/// The reflection map's mip level at which a lookup is blurred by the
/// slope lobe as well as by the pixel's footprint (`wl_reflection_lod`,
/// which says why): the lobe's axes are DBS's lookups at distance `t`
/// with the mean slope moved by one standard deviation along x and z,
/// through `reflection_view_proj` (the map's Pr V, which sees the
/// mirrored scene) from the water point `surface_point`, on the plane.
pub fn reflection_lod(
    reflection_view_proj: glam::Mat4,
    surface_point: Vec3,
    eye_dir: Vec3,
    moments: Vec4,
    t: f32,
    footprint_texels2: f32,
    map_size: Vec2,
) -> f32 {
    let (lx, lz) = lobe_axes(reflection_view_proj, surface_point, eye_dir, moments, t);
    let (lobe_x, lobe_z) = (lx * map_size, lz * map_size);
    let lobe2 = lobe_x.length_squared() + lobe_z.length_squared();
    0.5 * (footprint_texels2 + 4.0 * lobe2).max(1.0).log2()
}

/// The gradients to read the reflection map's mip chain with, so that the
/// read is blurred by the slope lobe as well as by the pixel's footprint
/// (`wl_reflection_gradients`, which says how): C's principal axes, major
/// then minor, in map uv. `reflection_view_proj` is the map's Pr V, which
/// sees the mirrored scene, `surface_point` P on the plane, `du` and `dv`
/// the screen derivatives of uv(P).
#[allow(clippy::too_many_arguments)]
pub fn reflection_gradients(
    reflection_view_proj: glam::Mat4,
    surface_point: Vec3,
    eye_dir: Vec3,
    moments: Vec4,
    t: f32,
    du: Vec2,
    dv: Vec2,
) -> (Vec2, Vec2) {
    let (lx, lz) = lobe_axes(reflection_view_proj, surface_point, eye_dir, moments, t);
    let a = du.x * du.x + dv.x * dv.x + 4.0 * (lx.x * lx.x + lz.x * lz.x);
    let b = du.x * du.y + dv.x * dv.y + 4.0 * (lx.x * lx.y + lz.x * lz.y);
    let c = du.y * du.y + dv.y * dv.y + 4.0 * (lx.y * lx.y + lz.y * lz.y);
    let mean = 0.5 * (a + c);
    let spread = (0.25 * (a - c) * (a - c) + b * b).sqrt();
    let (major, minor) = (mean + spread, (mean - spread).max(0.0));
    let (e1, e2) = (Vec2::new(b, major - a), Vec2::new(major - c, b));
    let axis = if e1.length_squared() >= e2.length_squared() { e1 } else { e2 };
    let axis = if axis.length_squared() > 0.0 { axis.normalize() } else { Vec2::X };
    (axis * major.sqrt(), Vec2::new(-axis.y, axis.x) * minor.sqrt())
}

/// DBS: `AP = P + d R'`.
pub fn dbs_approx_point(surface_point: Vec3, reflect_dir: Vec3, mirror_distance: f32) -> Vec3 {
    surface_point + mirror_distance * reflect_dir
}

/// DBP: `R'` meets the vertical plane through `RP` whose normal is the
/// horizontal part of `R`; `t = d (R.n) / (R'.n)`. The denominator is held
/// at 1e-4 or more (`R'` parallel to the plane or turning away from it), so
/// t grows large but stays continuous and finite, and t is held at `sky`;
/// looking straight down the plane is undefined and DBP falls back to DBS.
pub fn dbp_approx_point(
    surface_point: Vec3,
    mirror_dir: Vec3,
    reflect_dir: Vec3,
    mirror_distance: f32,
    sky: f32,
) -> Vec3 {
    surface_point + dbp_distance(mirror_dir, reflect_dir, mirror_distance, sky) * reflect_dir
}

/// DBP's distance along R': `AP = P + t R'`.
pub fn dbp_distance(mirror_dir: Vec3, reflect_dir: Vec3, mirror_distance: f32, sky: f32) -> f32 {
    let horizontal = Vec2::new(mirror_dir.x, mirror_dir.z).length();
    let n = Vec3::new(mirror_dir.x, 0.0, mirror_dir.z) / horizontal.max(1e-6);
    let along_mirror = mirror_dir.dot(n);
    let along_reflect = reflect_dir.dot(n);
    let t = (mirror_distance * along_mirror / along_reflect.max(1e-4)).min(sky);
    if horizontal > 1e-3 {
        t
    } else {
        mirror_distance
    }
}

/// Typical: `uv = uv0 + k N'.xz`.
pub fn typical_uv(uv0: Vec2, wave_normal: Vec3, k: Vec2) -> Vec2 {
    uv0 + k * Vec2::new(wave_normal.x, wave_normal.z)
}

/// The eye distance (metres) where typical-eye's shift is typical's, 2 %
/// more from its floor: three.js's default distortionScale, 20, read as
/// metres. lib/waterline_lookup.glsl's `WL_TYPICAL_EYE_REFERENCE`.
pub const TYPICAL_EYE_REFERENCE: f32 = 20.0;

/// typical-eye's shift, as three.js's Water shifts its mirror lookup:
/// uv0 + k N'.xz 20 m (0.001 / m + 1 / |P - C|), `eye_distance` = |P - C|
/// in metres. lib/waterline_lookup.glsl's `wl_typical_eye_uv`.
pub fn typical_eye_uv(uv0: Vec2, wave_normal: Vec3, k: Vec2, eye_distance: f32) -> Vec2 {
    typical_uv(uv0, wave_normal, k * (TYPICAL_EYE_REFERENCE * (0.001 + 1.0 / eye_distance)))
}

/// One Gerstner wave at the water point at rest at `position` (metres, the
/// scene's xz) at `time`: its horizontal displacement and height, (dx,
/// height, dz). `wave` is (kx, kz, amplitude, angular frequency), as the
/// height map's push constants hold it. lib/waves.glsl's `wl_gerstner`.
pub fn gerstner(wave: Vec4, choppiness: f32, position: Vec2, time: f32) -> Vec3 {
    let theta = Vec2::new(wave.x, wave.y).dot(position) - wave.w * time;
    let k = Vec2::new(wave.x, wave.y).length();
    let along = if k > 0.0 { Vec2::new(wave.x, wave.y) / k } else { Vec2::ZERO };
    let c = theta.cos();
    Vec3::new(along.x * (choppiness * wave.z * c), wave.z * theta.sin(), along.y * (choppiness * wave.z * c))
}

/// Angle (radians) by which a perturbed reflection ray can leave the mirror
/// ray for a surface whose steepest slope is `max_slope`: a normal tilted by
/// `atan(slope)` turns the reflected ray by twice that.
pub fn max_reflection_deviation(max_slope: f32) -> f32 {
    2.0 * max_slope.max(0.0).atan()
}

/// The march's parameter: the point a fraction `s` along the reflected ray's
/// image in the reflection map (from `uv(P)` at 0 to `uv(P + far_t R')` at
/// 1, uniform in map pixels) lies `t` along `R'`. Perspective-correct
/// interpolation: `t / w` and `1 / w` are linear in `s`, with `w0` and
/// `far_w` the clip-space w at the two ends (both positive). Held finite
/// where the denominator underflows.
pub fn segment_t(s: f32, far_t: f32, w0: f32, far_w: f32) -> f32 {
    s * far_t * w0 / ((1.0 - s) * far_w + s * w0).max(1e-20)
}

/// The inverse of `segment_t`: the fraction along the image at which the
/// point `t` along `R'` shows. The denominator is written as two terms
/// that are both positive for `t` in `[0, far_t]`, so that nothing cancels
/// when the w of the ends differ a thousandfold.
pub fn segment_s(t: f32, far_t: f32, w0: f32, far_w: f32) -> f32 {
    t * far_w / ((far_t - t) * w0 + t * far_w).max(1e-20)
}

/// `1 / dir` for a ray leaving the water, every component finite: x and z
/// under 1e-20 in size are taken as 1e-20 (a ray parallel to a slab), and
/// y under 1e-20 (a ray along or into the water) as 1e-20, a ray rising
/// that slowly.
pub fn safe_inverse_direction(dir: Vec3) -> Vec3 {
    let side = |c: f32| if c.abs() > 1e-20 { c } else { 1e-20 };
    Vec3::new(1.0 / side(dir.x), 1.0 / if dir.y > 1e-20 { dir.y } else { 1e-20 }, 1.0 / side(dir.z))
}

/// The part of the ray `origin + t dir`, `t >= 0`, from a point on the water
/// (`inv_dir = safe_inverse_direction(dir)`) inside a box that stands on
/// the water: `min_xz` to `max_xz` across, up to `top`. The slab test, less
/// the floor's slab (the ray is above the water from `t = 0` on). Returns
/// `(t_enter, t_exit)`, a miss where `t_exit < t_enter`.
pub fn standing_box_interval(origin: Vec3, inv_dir: Vec3, min_xz: Vec2, max_xz: Vec2, top: f32) -> (f32, f32) {
    let (origin_xz, inv_xz) = (Vec2::new(origin.x, origin.z), Vec2::new(inv_dir.x, inv_dir.z));
    let a = (min_xz - origin_xz) * inv_xz;
    let b = (max_xz - origin_xz) * inv_xz;
    let (near, far) = (a.min(b), a.max(b));
    (near.x.max(near.y).max(0.0), far.x.min(far.y).min((top - origin.y) * inv_dir.y))
}

/// The part of `R'`, from `origin` on the water along `dir`, that can meet
/// anything inside the march's boxes: `boxes` holds five floats a box (min
/// x, min z, max x, max z, top), as `passes::frame::march_fixed_constants`
/// makes them. From where the ray first enters a box to where it last leaves one;
/// `(sky, 0)`, a miss, where it enters none. `reflected_span` in
/// `crates/shaders/shaders-glsl/lib/reflected_bounds.glsl`, which reads the boxes as
/// specialization constants.
pub fn reflected_span(origin: Vec3, dir: Vec3, boxes: &[f32], sky: f32) -> (f32, f32) {
    let inverse = safe_inverse_direction(dir);
    boxes.chunks_exact(5).fold((sky, 0.0), |span, b| {
        let (enter, exit) = standing_box_interval(origin, inverse, Vec2::new(b[0], b[1]), Vec2::new(b[2], b[3]), b[4]);
        if enter <= exit {
            (span.0.min(enter), span.1.max(exit))
        } else {
            span
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_beyond_plane_matches_geometry() {
        // Eye 2 m above the water, a point 3 m below the water straight ahead.
        let h = -2.0;
        let point = Vec3::new(0.0, -5.0, -10.0);
        // The eye ray crosses the plane at 2/5 of the way.
        let crossing = point * (2.0 / 5.0);
        let expected = (point - crossing).length();
        assert!((distance_beyond_plane(point, h) - expected).abs() < 1e-5);
        assert_eq!(distance_beyond_plane(Vec3::new(0.0, -1.0, -3.0), h), 0.0);
    }

    #[test]
    fn reflect_and_refract_agree_with_glsl_definitions() {
        let e = Vec3::new(0.3, -0.8, 0.2).normalize();
        let n = Vec3::Y;
        assert!((reflect(e, n) - mirror_direction(e)).length() < 1e-6);
        let t = refract(e, n, 1.0 / WATER_IOR);
        // Snell: sin(theta_t) = sin(theta_i) / n.
        let sin_i = (1.0 - e.dot(n).powi(2)).sqrt();
        let sin_t = (1.0 - t.dot(n).powi(2)).sqrt();
        assert!((sin_t - sin_i / WATER_IOR).abs() < 1e-5);
    }

    #[test]
    fn dbs_and_dbp_reduce_to_the_mirror_point_on_flat_water() {
        let p = Vec3::new(1.0, -2.0, -8.0);
        let r = mirror_direction(p.normalize());
        let d = 5.0;
        let rp = p + d * r;
        assert!((dbs_approx_point(p, r, d) - rp).length() < 1e-4);
        assert!((dbp_approx_point(p, r, r, d, 1000.0) - rp).length() < 1e-4);
    }
}
