//! The GLSL optics (`crates/shaders/shaders-glsl/lib/optics.glsl` and the portable
//! `lib/waterline_lookup.glsl` it includes, run by
//! `crates/shaders/shaders-glsl/optics_test.comp`) against the Rust optics (`crates/scene/src/optics.rs`)
//! on a few thousand inputs: a deterministic mix of water pixels from a
//! micrometre above the water to a kilometre, from straight down to grazing,
//! up to 1e5 m from the eye, with waves tilted up to 63 degrees, `d` from 0
//! to the sky, plus the extremes docs/testing.md lists listed one by one, and every
//! Fresnel angle from 0 to 90 degrees on both sides.
//!
//! Tolerance, for each output component (`tolerance`):
//!   `|gpu - rust| <= 1e-5 |rust| + 16 eps * scale`,
//! with `eps` the f32 epsilon and `scale` the sum of the magnitudes of the
//! terms the result is computed from. Vulkan lets a GPU round a division to
//! 2.5 ulp, `inversesqrt` to 2 ulp (`sqrt`, `length`, `normalize` inherit
//! it) and fuse `a * b + c` into one rounding; every function here is a chain
//! of at most a dozen such operations, so a few ulp of the result (the
//! relative 1e-5, about 80 ulp) suffice where nothing cancels, and a few ulp
//! of the largest term (the `scale` part) where a sum cancels: `P + d R'` at
//! `|P| = 1e5` m is only known to 1e-2 m in f32 on either side. Where a
//! function is ill-conditioned by nature, the bound follows its condition:
//! DBP's `t = d (R.n) / (R'.n)` divides by a dot product known to a few ulp,
//! so `t` carries a relative error of a few ulp over `R'.n`; `sqrt(k)` in
//! `refract` and the Fresnel terms near the critical angle turn an error of
//! `delta` in `k` into one of `sqrt(delta)`. For these the GPU value is also
//! accepted when it lies within the tolerance of the Rust value at an input a
//! few ulp away (`FRESNEL_NEIGHBOURS`), which is what a rounding difference
//! upstream amounts to. Any NaN or infinity fails, from either side.
//!
//! The march's boxes (`reflected_span`) are compiled in as specialization
//! constants; the test gives the shader harbor's, and adds rays from harbor's
//! water, one rising out of every box.

use ash::vk;
use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec2, Vec3, Vec4};
use gpu_allocator::MemoryLocation;
use waterline::gpu::commands::submit_once;
use waterline::gpu::descriptors::{allocate, set_layout};
use waterline::gpu::pipeline::{compute_pipeline_with, pipeline_layout};
use waterline::gpu::{Buffer, BufferDesc, Gpu, GpuOptions, Owned};
use waterline::optics::{self, AIR_IOR, WATER_IOR};
use waterline::passes::frame::{march_fixed_constants, MARCH_CONSTANTS};
use waterline::picture::{Picture, ToneMapping};
use waterline::scene::Scene;
use waterline::views::Views;
use waterline_shader_analysis::spirv;

#[path = "optics_gpu/inputs.rs"]
mod inputs;
use inputs::{harbor_boxes, pixels, record, Choices};

const SHADER: &str = "optics_test.comp";
const LOCAL_SIZE: u32 = 64;

const EPS: f32 = f32::EPSILON;
/// Relative part of the tolerance (about 80 ulp).
const REL: f32 = 1e-5;
/// Ulps of the largest term summed (the absolute part of the tolerance).
const SCALE_ULPS: f32 = 16.0;
/// How far (in ulps of each input) a rounding difference upstream may move
/// an ill-conditioned Fresnel evaluation.
const FRESNEL_NEIGHBOURS: i32 = 4;

/// `crates/shaders/shaders-glsl/optics_test.comp`'s `OpticsInput`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
struct OpticsInput {
    /// xyz: P on the water plane, w: plane height h.
    surface: [f32; 4],
    /// xyz: E, w: d.
    eye: [f32; 4],
    /// xyz: N', w: the sky distance.
    wave_normal: [f32; 4],
    /// xyz: R, w: eta for refract.
    mirror: [f32; 4],
    /// xyz: R'.
    perturbed: [f32; 4],
    /// xyz: a point for distance_beyond_plane and mirror_point.
    beyond: [f32; 4],
    clip: [f32; 4],
    /// xy: uv0, zw: k.
    typical: [f32; 4],
    /// x: cos of the incidence angle, y: n1, z: n2.
    fresnel: [f32; 4],
    /// x: s, y: far_t, z: w0, w: far_w (segment_t; segment_s of d).
    segment: [f32; 4],
    /// A box standing on the water: min x, min z, max x, max z.
    stand: [f32; 4],
    /// x: its top.
    stand_top: [f32; 4],
    /// Slope moments of filtered waves.
    moments: [f32; 4],
    /// x: t, yzw: du.x, dv.x, dv.y (du.y = 0), for reflection_gradients.
    lod: [f32; 4],
    /// x: t, y: the footprint's squared texels, zw: the map's size, for reflection_lod.
    lod_level: [f32; 4],
    /// One Gerstner wave: kx, kz, amplitude, angular frequency.
    wave: [f32; 4],
    /// xy: the rest position, z: the time, w: the choppiness.
    gerstner: [f32; 4],
    /// xyz: towards the sun (the eye's direction is -E).
    sun: [f32; 4],
    /// xy: the mean slope, zw: the slopes' variance along x and z.
    glint: [f32; 4],
    /// xyz: linear radiance, w: the exposure's multiplier.
    picture: [f32; 4],
    /// The reflection map's Pr V, by columns.
    lod_view_proj: [[f32; 4]; 4],
}

/// `crates/shaders/shaders-glsl/optics_test.comp`'s `OpticsOutput`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
struct OpticsOutput {
    /// x: distance_beyond_plane, y: R n1 -> n2, z: R n2 -> n1, w: the
    /// water-to-air transmittance at the matching angle.
    scalars: [f32; 4],
    dbs: [f32; 4],
    dbp: [f32; 4],
    /// xy: typical_uv, zw: clip_to_uv.
    uv: [f32; 4],
    mirrored_point: [f32; 4],
    mirrored_dir: [f32; 4],
    reflected: [f32; 4],
    refracted: [f32; 4],
    /// x: segment_t, y: segment_s, zw: typical_eye_uv(uv0, N', k, |P|).
    segment: [f32; 4],
    /// xyz: safe_inverse_direction(R').
    inverse: [f32; 4],
    /// xy: standing_box_interval of P along R', zw: reflected_span of P along
    /// R' through harbor's boxes.
    stand: [f32; 4],
    /// xyz: refracted_down(E, N', eta), w: depth_of_path(beyond, segment s).
    refraction: [f32; 4],
    /// xyz: mean_slope_normal(moments), w: slope_variance_along.
    filtered_normal: [f32; 4],
    /// xy: slope_variance, z: mean_fresnel_reflectance, w: reflection_lod.
    filtered: [f32; 4],
    /// reflection_gradients: the major axis, then the minor.
    gradients: [f32; 4],
    /// xyz: gerstner.
    gerstner: [f32; 4],
    /// x: sun_glint, y: erfc(|glint.x| * 4), z: cos_times_smith_lambda(-E.y, glint.z).
    glint: [f32; 4],
    /// xyz: glint_half_vector.
    half_vector: [f32; 4],
    /// xyz: the picture with the clamp, and with ACES.
    picture_clamp: [f32; 4],
    picture_aces: [f32; 4],
}

fn v4(v: Vec3, w: f32) -> [f32; 4] {
    [v.x, v.y, v.z, w]
}

fn xyz(v: [f32; 4]) -> Vec3 {
    Vec3::new(v[0], v[1], v[2])
}

/// `|a - b|`, with any NaN or infinity on either side as infinity.
fn difference(gpu: f32, rust: f32) -> f32 {
    if gpu.is_finite() && rust.is_finite() {
        (gpu - rust).abs()
    } else {
        f32::INFINITY
    }
}

fn tolerance(rust: f32, scale: f32) -> f32 {
    REL * rust.abs() + SCALE_ULPS * EPS * scale
}

/// `x` moved up by `ulps` units in the last place (down for negative `ulps`).
fn nudge(x: f32, ulps: i32) -> f32 {
    if x == 0.0 {
        return ulps as f32 * f32::MIN_POSITIVE;
    }
    // The bits of a float count its magnitude: up for positive x, down for negative.
    f32::from_bits((x.to_bits() as i64 + ulps as i64 * x.signum() as i64) as u32)
}

/// Whether `gpu` is within the tolerance of `f` at some input within
/// `FRESNEL_NEIGHBOURS` ulps of (`a`, `b`).
fn near_a_neighbour(gpu: f32, a: f32, b: f32, f: impl Fn(f32, f32) -> f32) -> bool {
    let n = FRESNEL_NEIGHBOURS;
    (-n..=n).any(|i| (-n..=n).any(|j| difference(gpu, f(nudge(a, i), nudge(b, j))) <= tolerance(1.0, 1.0)))
}

/// The largest difference a function showed, and where.
#[derive(Default)]
struct Worst {
    difference: f32,
    relative: f32,
    /// The largest `difference / tolerance` (over 1 is a failure).
    ratio: f32,
    record: usize,
    /// Components accepted only as the value at a neighbouring input (or,
    /// for DBP and refract, by their condition), and their largest difference.
    by_neighbour: usize,
    neighbour_difference: f32,
}

struct Comparison {
    names: Vec<&'static str>,
    worst: Vec<Worst>,
    failures: Vec<String>,
    /// Records whose ray enters one of harbor's boxes.
    spans: usize,
}

impl Comparison {
    fn new() -> Self {
        Comparison { names: Vec::new(), worst: Vec::new(), failures: Vec::new(), spans: 0 }
    }

    fn slot(&mut self, name: &'static str) -> usize {
        match self.names.iter().position(|n| *n == name) {
            Some(i) => i,
            None => {
                self.names.push(name);
                self.worst.push(Worst::default());
                self.names.len() - 1
            }
        }
    }

    /// Compares the components of one output; `accept` may still accept a
    /// component that misses the tolerance (ill-conditioned cases).
    fn check(
        &mut self,
        record: usize,
        name: &'static str,
        gpu: &[f32],
        rust: &[f32],
        scale: f32,
        accept: impl Fn(usize) -> bool,
    ) {
        let slot = self.slot(name);
        for (i, (&g, &r)) in gpu.iter().zip(rust).enumerate() {
            let diff = difference(g, r);
            let bound = tolerance(r, scale);
            let worst = &mut self.worst[slot];
            if diff > bound && diff.is_finite() && accept(i) {
                worst.by_neighbour += 1;
                worst.neighbour_difference = worst.neighbour_difference.max(diff);
                continue;
            }
            let ratio = if bound > 0.0 {
                diff / bound
            } else if diff > 0.0 {
                f32::INFINITY
            } else {
                0.0
            };
            if ratio > worst.ratio {
                worst.ratio = ratio;
                worst.record = record;
            }
            worst.difference = worst.difference.max(diff);
            if r != 0.0 && diff.is_finite() {
                worst.relative = worst.relative.max(diff / r.abs());
            }
            if diff > bound {
                self.failures.push(format!(
                    "record {record}, {name}[{i}]: GPU {g:e}, Rust {r:e}, difference {diff:e} > tolerance {bound:e}"
                ));
            }
        }
    }
}

/// The Rust optics for one record, compared with the GPU's output.
fn compare(index: usize, input: &OpticsInput, gpu: &OpticsOutput, boxes: &[f32], comparison: &mut Comparison) {
    let h = input.surface[3];
    let p = xyz(input.surface);
    let eye_dir = xyz(input.eye);
    let d = input.eye[3];
    let wave_normal = xyz(input.wave_normal);
    let sky = input.wave_normal[3];
    let mirror_dir = xyz(input.mirror);
    let eta = input.mirror[3];
    let reflect_dir = xyz(input.perturbed);
    let beyond = xyz(input.beyond);
    let clip = Vec4::from_array(input.clip);
    let uv0 = Vec2::new(input.typical[0], input.typical[1]);
    let k = Vec2::new(input.typical[2], input.typical[3]);
    let [cos_i, n1, n2, _] = input.fresnel;
    assert_eq!(n1, AIR_IOR, "fresnel_terms is from air");

    let distance = optics::distance_beyond_plane(beyond, h);
    comparison.check(index, "distance_beyond_plane", &[gpu.scalars[0]], &[distance], beyond.length(), |_| false);

    // Fresnel: values in [0, 1]; near the critical angle (and, for the
    // transmittance, near grazing, where theta nears it) a rounding
    // difference in the cosine moves the result by its square root.
    let into = optics::fresnel_reflectance(cos_i, n1, n2);
    let out_of = optics::fresnel_reflectance(cos_i, n2, n1);
    let transmittance = optics::fresnel_terms(cos_i, n2).1;
    comparison.check(index, "fresnel_reflectance n1 -> n2", &[gpu.scalars[1]], &[into], 1.0, |_| {
        near_a_neighbour(gpu.scalars[1], cos_i, n2, |c, n| optics::fresnel_reflectance(c, n1, n))
    });
    comparison.check(index, "fresnel_reflectance n2 -> n1", &[gpu.scalars[2]], &[out_of], 1.0, |_| {
        near_a_neighbour(gpu.scalars[2], cos_i, n2, |c, n| optics::fresnel_reflectance(c, n, n1))
    });
    comparison.check(index, "fresnel_terms transmittance", &[gpu.scalars[3]], &[transmittance], 1.0, |_| {
        near_a_neighbour(gpu.scalars[3], cos_i, n2, |c, n| optics::fresnel_terms(c, n).1)
    });

    let dbs = optics::dbs_approx_point(p, reflect_dir, d);
    let dbs_scale = p.length() + d * reflect_dir.length();
    comparison.check(index, "dbs_approx_point", &xyz(gpu.dbs).to_array(), &dbs.to_array(), dbs_scale, |_| false);

    // DBP: t's relative error is a few ulp over the guarded denominator; and
    // at the fallback threshold |R.xz| = 1e-3 either branch is right.
    let dbp = optics::dbp_approx_point(p, mirror_dir, reflect_dir, d, sky);
    let horizontal = Vec2::new(mirror_dir.x, mirror_dir.z).length();
    let n = Vec3::new(mirror_dir.x, 0.0, mirror_dir.z) / horizontal.max(1e-6);
    let denominator = reflect_dir.dot(n).max(1e-4);
    let t = (dbp - p).length();
    let dbp_scale = p.length() + t * (1.0 + 1.0 / denominator);
    let at_threshold = (horizontal - 1e-3).abs() <= 1e-3 * SCALE_ULPS * EPS;
    let gpu_dbp = xyz(gpu.dbp);
    comparison.check(index, "dbp_approx_point", &gpu_dbp.to_array(), &dbp.to_array(), dbp_scale, |i| {
        at_threshold && difference(gpu_dbp[i], dbs[i]) <= tolerance(dbs[i], dbs_scale)
    });

    let typical = optics::typical_uv(uv0, wave_normal, k);
    let typical_scale = uv0.length() + k.length() * wave_normal.length();
    comparison.check(index, "typical_uv", &[gpu.uv[0], gpu.uv[1]], &typical.to_array(), typical_scale, |_| false);

    // typical-eye: the same shift scaled by 20 m over the eye's distance to
    // P (a length and a division more, each a few ulp of the scale).
    let eye_distance = p.length();
    let typical_eye = optics::typical_eye_uv(uv0, wave_normal, k, eye_distance);
    let eye_k = k * (optics::TYPICAL_EYE_REFERENCE * (0.001 + 1.0 / eye_distance));
    let typical_eye_scale = uv0.length() + eye_k.length() * wave_normal.length();
    comparison.check(
        index,
        "typical_eye_uv",
        &[gpu.segment[2], gpu.segment[3]],
        &typical_eye.to_array(),
        typical_eye_scale,
        |_| false,
    );

    let uv = optics::clip_to_uv(clip);
    let uv_scale = 0.5 * Vec2::new(clip.x, clip.y).length() / clip.w.max(1e-6) + 0.5;
    comparison.check(index, "clip_to_uv", &[gpu.uv[2], gpu.uv[3]], &uv.to_array(), uv_scale, |_| false);

    let mirrored = optics::mirror_point(beyond, h);
    let mirror_scale = 2.0 * h.abs() + beyond.length();
    let gpu_mirrored = xyz(gpu.mirrored_point).to_array();
    comparison.check(index, "mirror_point", &gpu_mirrored, &mirrored.to_array(), mirror_scale, |_| false);
    let gpu_mirror_dir = xyz(gpu.mirrored_dir).to_array();
    let mirror_dir_rust = optics::mirror_direction(eye_dir).to_array();
    comparison.check(index, "mirror_direction", &gpu_mirror_dir, &mirror_dir_rust, 0.0, |_| false);

    let reflected = optics::reflect(eye_dir, wave_normal);
    let cos = wave_normal.dot(eye_dir);
    let reflect_scale = eye_dir.length() + 2.0 * cos.abs() * wave_normal.length();
    let gpu_reflected = xyz(gpu.reflected).to_array();
    comparison.check(index, "reflect", &gpu_reflected, &reflected.to_array(), reflect_scale, |_| false);

    // refract: k = 1 - eta^2 (1 - cos^2) is known to a few ulp; sqrt(k)
    // magnifies that near total internal reflection, where also either side
    // of the k < 0 branch is right.
    // The march's parameter: products and quotients of sums of positive
    // terms (for t within the segment), so a few ulp of the result.
    let [s, far_t, w0, far_w] = input.segment;
    let t = optics::segment_t(s, far_t, w0, far_w);
    comparison.check(index, "segment_t", &[gpu.segment[0]], &[t], t.abs(), |_| false);
    let s_of_d = optics::segment_s(d, far_t, w0, far_w);
    comparison.check(index, "segment_s", &[gpu.segment[1]], &[s_of_d], s_of_d.abs(), |_| false);

    // The march's boxes: one reciprocal, then differences times it, so a
    // few ulp of the largest term.
    let inverse = optics::safe_inverse_direction(reflect_dir);
    comparison
        .check(index, "safe_inverse_direction", &xyz(gpu.inverse).to_array(), &inverse.to_array(), 0.0, |_| false);
    let box_min = Vec2::new(input.stand[0], input.stand[1]);
    let box_max = Vec2::new(input.stand[2], input.stand[3]);
    let top = input.stand_top[0];
    let (enter, exit) = optics::standing_box_interval(p, inverse, box_min, box_max, top);
    // Each end is one difference times one reciprocal, picked by min and
    // max: a few ulp of itself, so no absolute part.
    comparison.check(index, "standing_box_interval", &[gpu.stand[0], gpu.stand[1]], &[enter, exit], 0.0, |_| false);
    let (first, last) = optics::reflected_span(p, reflect_dir, boxes, sky);
    comparison.check(index, "reflected_span", &[gpu.stand[2], gpu.stand[3]], &[first, last], 0.0, |_| false);
    if first <= last {
        comparison.spans += 1;
    }

    let refracted = optics::refract(eye_dir, wave_normal, eta);
    let k_refract = 1.0 - eta * eta * (1.0 - cos * cos);
    let k_error = SCALE_ULPS * EPS * (1.0 + eta * eta);
    let sqrt_error = if k_refract.abs() <= k_error { k_error.sqrt() } else { k_error / (2.0 * k_refract.abs().sqrt()) };
    let refract_scale = eta * eye_dir.length() + (eta * cos.abs() + k_refract.max(0.0).sqrt()) * wave_normal.length();
    let gpu_refracted = xyz(gpu.refracted);
    comparison.check(index, "refract", &gpu_refracted.to_array(), &refracted.to_array(), refract_scale, |i| {
        let near_tir = k_refract.abs() <= k_error && (gpu_refracted == Vec3::ZERO || refracted == Vec3::ZERO);
        near_tir || difference(gpu_refracted[i], refracted[i]) <= tolerance(refracted[i], refract_scale) + sqrt_error
    });
    // The refraction lookups' T', held downwards: refract's error, or the
    // bound itself exactly.
    let down = optics::refracted_down(eye_dir, wave_normal, eta);
    let gpu_down = xyz(gpu.refraction);
    comparison.check(index, "refracted_down", &gpu_down.to_array(), &down.to_array(), refract_scale, |i| {
        let near_tir = k_refract.abs() <= k_error;
        let near_bound =
            i == 1 && (refracted.y + optics::MIN_DESCENT).abs() <= tolerance(refracted.y, refract_scale) + sqrt_error;
        near_tir || near_bound || difference(gpu_down[i], down[i]) <= tolerance(down[i], refract_scale) + sqrt_error
    });
    // The depth of a path: one normalisation and a product, a few ulp of s.
    let depth = optics::depth_of_path(beyond, s);
    comparison.check(index, "depth_of_path", &[gpu.refraction[3]], &[depth], s.abs(), |_| false);

    // The filtered waves. The moments' variance is a difference of terms of
    // the size of the squared slopes: a few ulp of those.
    let moments = Vec4::from_array(input.moments);
    let mean_normal = optics::mean_slope_normal(moments);
    let gpu_normal = xyz(gpu.filtered_normal).to_array();
    comparison.check(index, "mean_slope_normal", &gpu_normal, &mean_normal.to_array(), 1.0, |_| false);
    let variance = optics::slope_variance(moments);
    let moment_scale = moments.z.abs() + moments.w.abs() + moments.x * moments.x + moments.y * moments.y;
    let gpu_variance = [gpu.filtered[0], gpu.filtered[1]];
    comparison.check(index, "slope_variance", &gpu_variance, &variance.to_array(), moment_scale, |_| false);
    let along = optics::slope_variance_along(variance, eye_dir);
    comparison.check(index, "slope_variance_along", &[gpu.filtered_normal[3]], &[along], moment_scale, |_| false);
    // The mean reflectance: 64 reflectances, weighted; each as ill-conditioned
    // as one near the critical angle, so the bound of a reflectance (the
    // absolute part, 1 here) for their weighted mean.
    let sigma = input.fresnel[3];
    let mean = optics::mean_fresnel_reflectance(cos_i, sigma, n1, n2);
    comparison.check(index, "mean_fresnel_reflectance", &[gpu.filtered[2]], &[mean], 4.0, |_| {
        near_a_neighbour(gpu.filtered[2], cos_i, n2, |c, n| optics::mean_fresnel_reflectance(c, sigma, n1, n))
    });
    // The mip level: lod = 0.5 log2(X), X = footprint + 4 L at least 1, L
    // the lobe's squared length in texels: differences of map coordinates,
    // each projected to a few ulp of its size (about 1 + sqrt(L) / size
    // texels of the map) times the map's size, so L is off by up to
    // 2 sqrt(2 L) e + 2 e^2 for a coordinate error e, and the level by
    // 0.73 times 4 times that over X.
    let view_proj = Mat4::from_cols_array_2d(&input.lod_view_proj);
    let [t, footprint2, map_w, map_h] = input.lod_level;
    let map_size = Vec2::new(map_w, map_h);
    let lod = optics::reflection_lod(view_proj, p, eye_dir, moments, t, footprint2, map_size);
    let x = (2.0 * lod).exp2();
    let lobe2 = ((x - footprint2) / 4.0).max(0.0);
    let e = SCALE_ULPS * EPS * map_size.max_element() * (1.0 + lobe2.sqrt() / map_size.min_element());
    let lod_tolerance = 0.73 * 4.0 * (2.0 * (2.0 * lobe2).sqrt() * e + 2.0 * e * e) / x + 1e-4;
    let gpu_lod = gpu.filtered[3];
    comparison.check(index, "reflection_lod", &[gpu_lod], &[lod], 1.0, |_| {
        difference(gpu_lod, lod) <= lod_tolerance.max(1e-5 * lod.abs())
    });

    // The gradients: compared as the covariance they stand for, g1 g1' +
    // g2 g2' (an axis and its opposite are the same gradient). Its terms
    // are squares of differences of map coordinates, each projected to a
    // few ulp of its size: off by up to 2 |l| e + e^2 for a coordinate error
    // e, l the largest term's root.
    let view_proj = Mat4::from_cols_array_2d(&input.lod_view_proj);
    let [t, du_x, dv_x, dv_y] = input.lod;
    let (du, dv) = (Vec2::new(du_x, 0.0), Vec2::new(dv_x, dv_y));
    let (g1, g2) = optics::reflection_gradients(view_proj, p, eye_dir, moments, t, du, dv);
    let covariance =
        |g1: Vec2, g2: Vec2| [g1.x * g1.x + g2.x * g2.x, g1.x * g1.y + g2.x * g2.y, g1.y * g1.y + g2.y * g2.y];
    let gpu_gradients = gpu.gradients;
    let gpu_covariance =
        covariance(Vec2::new(gpu_gradients[0], gpu_gradients[1]), Vec2::new(gpu_gradients[2], gpu_gradients[3]));
    let rust_covariance = covariance(g1, g2);
    let clip = view_proj * p.extend(1.0);
    let centre = optics::clip_to_uv(
        clip + view_proj
            * (optics::mirror_direction(optics::reflect(eye_dir, optics::mean_slope_normal(moments))) * t).extend(0.0),
    );
    // The lobe's ends are as far from the map as the centre plus the lobe.
    let root = (rust_covariance[0] + rust_covariance[2]).sqrt();
    let e = SCALE_ULPS * EPS * (centre.abs().max_element() + root + 1.0);
    let bound = 2.0 * root * e + e * e + 1e-5 * root * root;
    // A lobe that ends far outside the map (over ten maps across) was
    // projected from a point near the map's eye plane, where a few ulp of
    // clip w move the coordinate by any amount; such a read takes the
    // map's coarsest level on either side.
    comparison.check(index, "reflection_gradients", &gpu_covariance, &rust_covariance, 0.0, |i| {
        root > 10.0 || difference(gpu_covariance[i], rust_covariance[i]) <= bound
    });

    // The wave's phase k.x - w t is formed in f32 from terms up to |k| |x|
    // and w t; its rounding, a few ulp of their size, moves the sine and
    // cosine by as much times the amplitude.
    let [px, pz, time, choppiness] = input.gerstner;
    let wave = Vec4::from(input.wave);
    let rust = optics::gerstner(wave, choppiness, Vec2::new(px, pz), time);
    let phase_size = wave.x.abs() * px.abs() + wave.y.abs() * pz.abs() + wave.w * time + 1.0;
    let phase_bound = SCALE_ULPS * EPS * phase_size * wave.z;
    comparison.check(index, "gerstner", &gpu.gerstner[..3], &rust.to_array(), 0.0, |i| {
        difference(gpu.gerstner[i], rust[i]) <= phase_bound + 1e-5 * wave.z
    });

    // The glint: its Gaussian's exponent x is rounded by a few ulp of its
    // size, and exp(x) then by |x| times as many (GLSL's exp is good to
    // 3 + 2|x| ulp), hence the relative bound.
    let to_eye = -eye_dir;
    let to_sun = xyz(input.sun);
    let [mx, mz, vx, vz] = input.glint;
    let (mean, variance) = (Vec2::new(mx, mz), Vec2::new(vx, vz));
    let glint = optics::sun_glint(to_eye, to_sun, mean, variance);
    let half = optics::glint_half_vector(to_eye, to_sun);
    let var = variance.max(Vec2::splat(optics::MIN_GLINT_VARIANCE));
    let off = Vec2::new(-half.x, -half.z) / half.y.max(1e-4) - mean;
    let exponent = 0.5 * (off * off).dot(Vec2::ONE / var);
    comparison.check(index, "sun_glint", &gpu.glint[..1], &[glint], 0.0, |_| {
        difference(gpu.glint[0], glint) <= (1e-4 + 8.0 * EPS * exponent) * glint.abs() + 1e-30
    });
    comparison.check(index, "glint_half_vector", &gpu.half_vector[..3], &half.to_array(), 1.0, |_| false);
    let erfc = optics::erfc(mx.abs() * 4.0);
    comparison.check(index, "erfc", &gpu.glint[1..2], &[erfc], 1.0, |_| false);
    let lambda = optics::cos_times_smith_lambda(to_eye.y.max(0.0), vx);
    comparison.check(index, "cos_times_smith_lambda", &gpu.glint[2..3], &[lambda], 1.0, |_| false);

    // The picture: values in 0..1.
    let radiance = xyz(input.picture);
    for (name, tone_mapping, out) in [
        ("picture clamp", ToneMapping::Clamp, gpu.picture_clamp),
        ("picture aces", ToneMapping::Aces, gpu.picture_aces),
    ] {
        let picture = Picture { exposure: input.picture[3].log2(), tone_mapping };
        let rust = picture.map(radiance);
        comparison.check(index, name, &out[..3], &rust.to_array(), 1.0, |_| false);
    }
}

/// The host structs have the layout the compiled shader gives them.
#[test]
fn records_match_the_shader_layout() {
    let bytes = waterline_shaders::spirv(SHADER).expect("optics_test.comp in build.rs");
    for (name, size, members) in [
        ("OpticsInput", std::mem::size_of::<OpticsInput>(), 21),
        ("OpticsOutput", std::mem::size_of::<OpticsOutput>(), 20),
    ] {
        let layout = spirv::block_layout(bytes, name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(layout.size as usize, size, "{name}: size in the SPIR-V vs the host struct");
        assert_eq!(layout.members.len(), members, "{name}: members");
        for (i, member) in layout.members.iter().enumerate() {
            // Every member is a vec4 but the last input's, a mat4.
            let expected = if member.name == "lod_view_proj" { 64 } else { 16 };
            assert_eq!((member.offset, member.size), (16 * i as u32, expected), "{name}.{}", member.name);
        }
    }
}

#[test]
fn glsl_optics_match_the_rust_optics() {
    let mut choices = Choices(0x0057_4154_4552);
    let (boxes, harbor_h) = harbor_boxes();
    let pixels = pixels(&mut choices, &boxes, harbor_h);
    let count = pixels.len();
    let inputs: Vec<OpticsInput> =
        pixels.iter().enumerate().map(|(i, pixel)| record(pixel, i, count, &mut choices)).collect();
    for input in &inputs {
        assert!(bytemuck::cast_slice::<_, f32>(std::slice::from_ref(input)).iter().all(|x| x.is_finite()));
    }

    let gpu = Gpu::new(&GpuOptions { validate: true, ..Default::default() })
        .expect("a Vulkan device with the validation layer");
    println!("device: {} ({})", gpu.info.name, gpu.info.driver);
    let outputs = run(&gpu, &inputs, &boxes);
    let errors = gpu.validation_errors();
    assert!(errors.is_empty(), "{} validation error(s), the first: {}", errors.len(), errors[0]);
    drop(gpu);

    let mut comparison = Comparison::new();
    for (index, (input, output)) in inputs.iter().zip(&outputs).enumerate() {
        compare(index, input, output, &boxes, &mut comparison);
    }
    println!("{} records enter one of harbor's boxes", comparison.spans);
    assert!(comparison.spans > 250, "too few rays meet a box ({}) to test reflected_span", comparison.spans);
    println!("{count} records; tolerance 1e-5 |rust| + 16 eps * scale");
    println!(
        "{:<30} {:>10} {:>10} {:>8} {:>7} {:>9} {:>10}",
        "function", "max |diff|", "max rel", "max/tol", "record", "by cond.", "their diff"
    );
    for (name, worst) in comparison.names.iter().zip(&comparison.worst) {
        println!(
            "{name:<30} {:>10.3e} {:>10.3e} {:>8.3} {:>7} {:>9} {:>10.3e}",
            worst.difference, worst.relative, worst.ratio, worst.record, worst.by_neighbour, worst.neighbour_difference
        );
    }
    let failures = &comparison.failures;
    for failure in failures.iter().take(20) {
        println!("{failure}");
    }
    assert!(
        failures.is_empty(),
        "{} component(s) differ beyond the tolerance; the first: {}",
        failures.len(),
        failures[0]
    );
}

/// Runs `optics_test.comp` over `inputs` and reads the outputs back.
fn run(gpu: &Gpu, inputs: &[OpticsInput], boxes: &[f32]) -> Vec<OpticsOutput> {
    let storage = vk::DescriptorType::STORAGE_BUFFER;
    let compute = vk::ShaderStageFlags::COMPUTE;
    let set_layout =
        set_layout(gpu, "optics test", &[(0, storage, compute), (1, storage, compute)]).expect("set layout");
    let layout = pipeline_layout(gpu, "optics test", &[*set_layout], 0, compute).expect("pipeline layout");
    let pipeline = compute_pipeline_with(
        gpu,
        "optics test",
        waterline::passes::shared::shader(SHADER).expect("the optics test shader"),
        *layout,
        boxes,
    )
    .expect("compute pipeline");

    // descriptors::pool has no storage-buffer sizes: a pool for the one set.
    let sizes = [vk::DescriptorPoolSize { ty: storage, descriptor_count: 2 }];
    let pool_info = vk::DescriptorPoolCreateInfo::default().max_sets(1).pool_sizes(&sizes);
    // SAFETY: valid create info; the pool is new.
    let pool = unsafe {
        Owned::create(gpu, "optics test", "vkCreateDescriptorPool", |device| {
            device.create_descriptor_pool(&pool_info, None)
        })
    }
    .expect("descriptor pool");
    let set = allocate(gpu, *pool, *set_layout, "optics test").expect("descriptor set");

    let input_bytes: &[u8] = bytemuck::cast_slice(inputs);
    let output_size = (inputs.len() * std::mem::size_of::<OpticsOutput>()) as u64;
    let mut input_buffer = Buffer::new(
        gpu,
        &BufferDesc {
            name: "optics inputs",
            size: input_bytes.len() as u64,
            usage: vk::BufferUsageFlags::STORAGE_BUFFER,
            location: MemoryLocation::CpuToGpu,
        },
    )
    .expect("input buffer");
    input_buffer.write(0, input_bytes).expect("write inputs");
    let output_buffer = Buffer::new(
        gpu,
        &BufferDesc {
            name: "optics outputs",
            size: output_size,
            usage: vk::BufferUsageFlags::STORAGE_BUFFER,
            location: MemoryLocation::GpuToCpu,
        },
    )
    .expect("output buffer");

    // descriptors::write has no storage buffers either: the two writes here.
    let infos = [
        [vk::DescriptorBufferInfo { buffer: input_buffer.buffer, offset: 0, range: vk::WHOLE_SIZE }],
        [vk::DescriptorBufferInfo { buffer: output_buffer.buffer, offset: 0, range: vk::WHOLE_SIZE }],
    ];
    let writes: Vec<_> = infos
        .iter()
        .enumerate()
        .map(|(binding, info)| {
            vk::WriteDescriptorSet::default()
                .dst_set(set)
                .dst_binding(binding as u32)
                .descriptor_type(storage)
                .buffer_info(info)
        })
        .collect();
    // SAFETY: the set and buffers belong to this device and are not in use.
    unsafe { gpu.device.update_descriptor_sets(&writes, &[]) };

    let groups = (inputs.len() as u32).div_ceil(LOCAL_SIZE);
    submit_once(gpu, |cmd| {
        // SAFETY: recording into a fresh command buffer of this device; the
        // host wrote the inputs before the submission, which makes them visible.
        unsafe {
            gpu.device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::COMPUTE, *pipeline);
            gpu.device.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::COMPUTE, *layout, 0, &[set], &[]);
            gpu.device.cmd_dispatch(cmd, groups, 1, 1);
            // The shader's writes, made available to the host's reads after the fence.
            let barrier = vk::BufferMemoryBarrier::default()
                .src_access_mask(vk::AccessFlags::SHADER_WRITE)
                .dst_access_mask(vk::AccessFlags::HOST_READ)
                .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .buffer(output_buffer.buffer)
                .offset(0)
                .size(vk::WHOLE_SIZE);
            gpu.device.cmd_pipeline_barrier(
                cmd,
                vk::PipelineStageFlags::COMPUTE_SHADER,
                vk::PipelineStageFlags::HOST,
                vk::DependencyFlags::empty(),
                &[],
                &[barrier],
                &[],
            );
        }
        Ok(())
    })
    .expect("dispatch");
    // submit_once waited for the GPU: everything made here may drop.
    bytemuck::pod_collect_to_vec(output_buffer.read().expect("read outputs"))
}
