//! Property tests of `crates/scene/src/optics.rs` at the extremes docs/testing.md lists
//! ("Tests"), which must stay finite and sensible: grazing views, `d` from 1e-6 m to the
//! sky distance, perturbed rays below the horizon, DBP's vanishing
//! denominator, steep waves, water points 1e5 m from the eye, and every
//! Fresnel angle on both sides of the surface.
//!
//! The scenes are built the way the water shader builds them: `P` on the
//! plane `y = h < 0`, `E = normalize(P)`, `R = M E`, `R' = reflect(E, N')`.
//! References are computed in f64. The f32 tolerances are a few units in the
//! last place of the largest term a result is summed from (`ULP_SCALE`),
//! plus a relative 1e-5 of the result.

use std::f64::consts::PI;

use glam::{DVec3, Vec2, Vec3, Vec4};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use waterline::optics::{self, AIR_IOR, WATER_IOR};

/// Four f32 units in the last place, relative to the largest term summed.
const ULP_SCALE: f64 = 4.0 * f32::EPSILON as f64;
const REL: f64 = 1e-5;

fn config(cases: u32) -> Config {
    // A fixed seed, so that a failure names the same input on every run, and
    // no regression files: this suite must not write into the source tree.
    // The DBP properties skip the pixels that look straight down (about one
    // in ten): allow that many rejections.
    Config {
        cases,
        max_global_rejects: cases,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(0x5741_5445_524c_494e),
        ..Config::default()
    }
}

/// Uniform in the logarithm between `lo` and `hi` (both positive).
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..=hi.ln()).prop_map(f64::exp)
}

/// The plane height: cameras from a micrometre to a kilometre above the water.
fn plane_height() -> impl Strategy<Value = f64> {
    prop_oneof![1 => Just(-1e-6), 1 => Just(-1e3), 8 => log_uniform(1e-6, 1e3).prop_map(|h| -h)]
}

/// The horizontal distance from the eye to a water point: straight down,
/// near, and far from the origin (1e5 m); with a small `h` the far ones are
/// grazing views, `E.y` down to about -1e-11.
fn horizontal_distance() -> impl Strategy<Value = f64> {
    prop_oneof![1 => Just(0.0), 1 => Just(1e5), 8 => log_uniform(1e-6, 1e5)]
}

/// `d` from a contact line (0, 1e-6 m) to the sky distance.
fn distance_and_sky() -> impl Strategy<Value = (f64, f64)> {
    let sky = prop_oneof![1 => Just(1e5), 3 => log_uniform(1.0, 1e5)];
    (sky, prop_oneof![1 => Just(0.0), 1 => Just(1e-6), 1 => Just(1.0), 6 => log_uniform(1e-6, 1e5), 1 => Just(1e9)])
        .prop_map(|(sky, d)| if d > 1e8 { (sky, sky) } else { (d.min(sky), sky) })
}

/// A wave normal tilted by up to 63 degrees (slope 2), any azimuth.
fn wave_normal() -> impl Strategy<Value = DVec3> {
    let tilt = prop_oneof![1 => Just(0.0), 1 => Just(63f64.to_radians()), 6 => 0.0..=63f64.to_radians()];
    (tilt, 0.0..2.0 * PI).prop_map(|(t, a)| DVec3::new(t.sin() * a.cos(), t.cos(), t.sin() * a.sin()))
}

/// One water pixel, in f32 as the shader has it.
#[derive(Clone, Copy, Debug)]
struct Pixel {
    h: f32,
    surface_point: Vec3,
    eye_dir: Vec3,
    wave_normal: Vec3,
    mirror_dir: Vec3,
    reflect_dir: Vec3,
    mirror_distance: f32,
    sky: f32,
}

fn pixel() -> impl Strategy<Value = Pixel> {
    (plane_height(), horizontal_distance(), 0.0..2.0 * PI, wave_normal(), distance_and_sky()).prop_map(
        |(h, r, azimuth, n, (d, sky))| {
            let p = DVec3::new(r * azimuth.cos(), h, r * azimuth.sin());
            let eye_dir = p.normalize().as_vec3();
            let wave_normal = n.as_vec3();
            Pixel {
                h: h as f32,
                surface_point: p.as_vec3(),
                eye_dir,
                wave_normal,
                mirror_dir: optics::mirror_direction(eye_dir),
                reflect_dir: optics::reflect(eye_dir, wave_normal),
                mirror_distance: d as f32,
                sky: sky as f32,
            }
        },
    )
}

/// The DBP plane normal `n` as crates/scene/src/optics.rs computes it, in f64.
fn dbp_normal(mirror_dir: Vec3) -> (f64, DVec3) {
    let r = mirror_dir.as_dvec3();
    let horizontal = (r.x * r.x + r.z * r.z).sqrt();
    (horizontal, DVec3::new(r.x, 0.0, r.z) / horizontal.max(1e-300))
}

/// A unit vector whose component along the horizontal unit vector `n` is
/// `along`, the rest split between up and sideways.
fn with_component_along(n: Vec3, along: f32) -> Vec3 {
    let side = Vec3::Y.cross(n);
    (along * n + (1.0 - along * along).max(0.0).sqrt() * (0.6 * Vec3::Y + 0.8 * side)).normalize()
}

proptest! {
    #![proptest_config(config(4096))]

    /// Every angle from 0 to 90 degrees, from air into water and back: the
    /// reflectance and both polarisations are finite and in [0, 1], and the
    /// unpolarised one is their mean. Cosines a hair outside [0, 1] (a dot
    /// product of nearly unit vectors, a back-facing wave normal) are held.
    #[test]
    fn fresnel_is_a_reflectance_at_every_angle(
        cos_i in prop_oneof![1 => Just(0.0f32), 1 => Just(1.0f32), 1 => -1.0f32..=2.0, 6 => 0.0f32..=1.0],
        water_side in any::<bool>(),
    ) {
        let (n1, n2) = if water_side { (WATER_IOR, AIR_IOR) } else { (AIR_IOR, WATER_IOR) };
        let r = optics::fresnel_reflectance(cos_i, n1, n2);
        let (rs, rp) = optics::fresnel_polarised(cos_i, n1, n2);
        prop_assert!(r.is_finite() && (0.0..=1.0).contains(&r), "R({cos_i}, {n1}, {n2}) = {r}");
        prop_assert!(rs.is_finite() && (0.0..=1.0).contains(&rs), "Rs({cos_i}, {n1}, {n2}) = {rs}");
        prop_assert!(rp.is_finite() && (0.0..=1.0).contains(&rp), "Rp({cos_i}, {n1}, {n2}) = {rp}");
        prop_assert!((r - 0.5 * (rs + rp)).abs() <= 1e-6, "R = {r}, (Rs + Rp) / 2 = {}", 0.5 * (rs + rp));
    }

    /// Reflectance grows with the angle of incidence on both sides (for
    /// unpolarised light it does, Brewster's angle notwithstanding), within
    /// the f32 rounding of two nearby angles.
    #[test]
    fn fresnel_grows_with_the_angle(
        a in 0.0f32..=90.0,
        b in 0.0f32..=90.0,
        water_side in any::<bool>(),
    ) {
        let (n1, n2) = if water_side { (WATER_IOR, AIR_IOR) } else { (AIR_IOR, WATER_IOR) };
        let (low, high) = if a <= b { (a, b) } else { (b, a) };
        let r_low = optics::fresnel_reflectance(low.to_radians().cos(), n1, n2);
        let r_high = optics::fresnel_reflectance(high.to_radians().cos(), n1, n2);
        prop_assert!(r_low <= r_high + 1e-6, "{n1} -> {n2}: R({low} deg) = {r_low} > R({high} deg) = {r_high}");
    }

    /// The two terms of the lookup table: reflectance and transmittance of
    /// the same interface at matching angles add to one (Stokes), both in
    /// [0, 1], and the first is the air-to-water reflectance itself. Within
    /// half a degree of grazing (cos(alpha) below about 1e-2) crates/scene/src/optics.rs
    /// misses this by up to 1e-3: theta is then within f32 rounding of the
    /// critical angle, where the water-side reflectance has an infinite
    /// slope, and T comes out anywhere from 0 (a false total internal
    /// reflection) to twice its value.
    #[test]
    fn fresnel_terms_conserve_energy(
        cos_alpha in prop_oneof![1 => Just(0.0f32), 1 => Just(1.0f32), 1 => Just(1e-7f32), 6 => 0.0f32..=1.0],
        other_ior in 1.01f32..=2.5,
    ) {
        for ior in [WATER_IOR, other_ior] {
            let (r, t) = optics::fresnel_terms(cos_alpha, ior);
            prop_assert!(r.is_finite() && (0.0..=1.0).contains(&r), "R({cos_alpha}, {ior}) = {r}");
            prop_assert!(t.is_finite() && (0.0..=1.0).contains(&t), "T({cos_alpha}, {ior}) = {t}");
            prop_assert!((r + t - 1.0).abs() <= 1e-4, "cos(alpha) = {cos_alpha}, n = {ior}: R {r} + T {t} = {}", r + t);
            prop_assert_eq!(r, optics::fresnel_reflectance(cos_alpha, AIR_IOR, ior));
        }
    }

    /// `distance_beyond_plane` is never negative, is 0 for a point not below
    /// the plane, and otherwise the distance from the eye ray's crossing of
    /// the plane to the point (f64 geometry), to a few f32 units of `|point|`.
    #[test]
    fn distance_beyond_plane_is_the_geometric_distance(
        h in plane_height(),
        x in -1e5f64..=1e5,
        y in prop_oneof![1 => Just(0.0), 1 => Just(1.0), 8 => log_uniform(1e-6, 1e5)],
        z in -1e5f64..=1e5,
        below in any::<bool>(),
    ) {
        // `y` is how far below (or above) the plane the point lies.
        let point = DVec3::new(x, if below { h - y } else { h + y }, z).as_vec3();
        let h = h as f32;
        let d = optics::distance_beyond_plane(point, h);
        prop_assert!(d.is_finite() && d >= 0.0, "distance_beyond_plane({point}, {h}) = {d}");
        if point.y >= h {
            prop_assert_eq!(d, 0.0, "point {} not below the plane {}", point, h);
        } else {
            let p = point.as_dvec3();
            let crossing = p * (h as f64 / p.y);
            let expected = (p - crossing).length();
            let tolerance = REL * expected + ULP_SCALE * p.length();
            prop_assert!(
                (d as f64 - expected).abs() <= tolerance,
                "distance_beyond_plane({point}, {h}) = {d}, geometry says {expected}"
            );
        }
    }

    /// In the reflection map, the mirrored hit `Xm = P + d E` lies `d` beyond
    /// the plane along the eye ray: the alpha channel gives back `d`.
    #[test]
    fn distance_beyond_plane_gives_back_d(pixel in pixel()) {
        let mirrored = pixel.surface_point.as_dvec3() + pixel.mirror_distance as f64 * pixel.eye_dir.as_dvec3();
        let d = optics::distance_beyond_plane(mirrored.as_vec3(), pixel.h);
        let tolerance = REL * pixel.mirror_distance as f64 + ULP_SCALE * mirrored.length();
        prop_assert!(d.is_finite() && d >= 0.0, "{pixel:?}: {d}");
        prop_assert!((d as f64 - pixel.mirror_distance as f64).abs() <= tolerance, "{pixel:?}: d back is {d}");
    }

    /// `M` exchanges above and below, keeps the distance to the plane and,
    /// for directions, is exact and its own inverse.
    #[test]
    fn mirror_keeps_distances(pixel in pixel(), offset in -1e5f32..=1e5) {
        let point = pixel.surface_point + Vec3::new(0.0, offset, 0.0);
        let mirrored = optics::mirror_point(point, pixel.h);
        prop_assert!(mirrored.is_finite());
        let tolerance = (ULP_SCALE * (2.0 * pixel.h.abs() as f64 + point.y.abs() as f64)) as f32;
        prop_assert!(((mirrored.y - pixel.h) + (point.y - pixel.h)).abs() <= tolerance, "{point} -> {mirrored}");
        prop_assert_eq!(optics::mirror_direction(optics::mirror_direction(pixel.eye_dir)), pixel.eye_dir);
        prop_assert_eq!(pixel.mirror_dir.y, -pixel.eye_dir.y);
    }

    /// `R' = reflect(E, N')` is a unit vector, keeps the angle with `N'`, and
    /// is `R` on flat water; with steep waves at grazing views it may point
    /// below the horizon, and stays finite there.
    #[test]
    fn reflect_is_a_mirror_about_the_wave_normal(pixel in pixel()) {
        let r = pixel.reflect_dir;
        prop_assert!(r.is_finite(), "{pixel:?}");
        prop_assert!((r.length() - 1.0).abs() <= 1e-5, "{pixel:?}: |R'| = {}", r.length());
        let (e, n) = (pixel.eye_dir, pixel.wave_normal);
        prop_assert!((r.dot(n) + e.dot(n)).abs() <= 1e-5, "{pixel:?}: R'.N' = {}, E.N' = {}", r.dot(n), e.dot(n));
        let flat = optics::reflect(e, Vec3::Y);
        prop_assert!((flat - pixel.mirror_dir).length() <= 1e-6, "{pixel:?}: reflect(E, N) = {flat}");
    }

    /// `refract` follows Snell's law into the water for any eye ray that
    /// meets the wave's front, and out of it up to the critical angle; beyond
    /// it (total internal reflection) it gives zero.
    #[test]
    fn refract_follows_snell(pixel in pixel()) {
        let (e, n) = (pixel.eye_dir, pixel.wave_normal);
        let cos_i = -(e.dot(n) as f64);
        let sin_i = (1.0 - cos_i * cos_i).max(0.0).sqrt();
        for eta in [AIR_IOR / WATER_IOR, WATER_IOR / AIR_IOR] {
            let t = optics::refract(e, n, eta);
            prop_assert!(t.is_finite(), "{pixel:?}: refract(.., {eta}) = {t}");
            let k = 1.0 - (eta as f64).powi(2) * (1.0 - cos_i * cos_i);
            if k < -1e-6 {
                prop_assert_eq!(t, Vec3::ZERO, "{:?}: beyond the critical angle", pixel);
            } else if k > 1e-6 && cos_i > 0.0 {
                prop_assert!((t.length() - 1.0).abs() <= 1e-5, "{pixel:?}: |T| = {}", t.length());
                let cos_t = -(t.dot(n) as f64);
                let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
                // sin is ill-conditioned near 90 degrees: compare as sin^2.
                prop_assert!(
                    (sin_t * sin_t - (eta as f64 * sin_i).powi(2)).abs() <= 1e-5,
                    "{pixel:?}: sin(t) = {sin_t}, eta sin(i) = {}", eta as f64 * sin_i
                );
            }
        }
    }

    /// DBS: `AP` lies at distance `d` from `P` along `R'`, for `d` from 0 to
    /// the sky and `P` up to 1e5 m away (where a micrometre of `d` is below
    /// the resolution of `P` itself: hence the tolerance in units of `|P|`).
    #[test]
    fn dbs_point_is_d_along_the_perturbed_ray(pixel in pixel()) {
        let ap = optics::dbs_approx_point(pixel.surface_point, pixel.reflect_dir, pixel.mirror_distance);
        prop_assert!(ap.is_finite(), "{pixel:?}: AP = {ap}");
        let offset = ap.as_dvec3() - pixel.surface_point.as_dvec3();
        let d = pixel.mirror_distance as f64;
        let tolerance = REL * d + ULP_SCALE * (pixel.surface_point.length() as f64 + d);
        prop_assert!((offset.length() - d).abs() <= tolerance, "{pixel:?}: |AP - P| = {}", offset.length());
        prop_assert!(
            (offset - d * pixel.reflect_dir.as_dvec3()).length() <= 2.0 * tolerance,
            "{pixel:?}: AP - P = {offset}, not along R'"
        );
    }

    /// DBP with an unperturbed ray (`R' = R`) finds the mirror hit itself:
    /// `AP = RP = P + d R`.
    #[test]
    fn dbp_on_flat_water_is_the_mirror_hit(pixel in pixel()) {
        let ap = optics::dbp_approx_point(
            pixel.surface_point, pixel.mirror_dir, pixel.mirror_dir, pixel.mirror_distance, pixel.sky,
        );
        let d = pixel.mirror_distance as f64;
        let rp = pixel.surface_point.as_dvec3() + d * pixel.mirror_dir.as_dvec3();
        let tolerance = REL * d + ULP_SCALE * (pixel.surface_point.length() as f64 + d);
        prop_assert!(ap.is_finite(), "{pixel:?}: AP = {ap}");
        prop_assert!((ap.as_dvec3() - rp).length() <= tolerance, "{pixel:?}: AP = {ap}, RP = {rp}");
    }

    /// DBP for any wave: `AP = P + t R'` with `0 <= t <= sky`, finite also
    /// where `R'` runs nearly parallel to the plane or below the horizon;
    /// looking straight down it is DBS.
    #[test]
    fn dbp_parameter_stays_between_zero_and_the_sky(pixel in pixel()) {
        let ap = optics::dbp_approx_point(
            pixel.surface_point, pixel.mirror_dir, pixel.reflect_dir, pixel.mirror_distance, pixel.sky,
        );
        prop_assert!(ap.is_finite(), "{pixel:?}: AP = {ap}");
        let offset = ap.as_dvec3() - pixel.surface_point.as_dvec3();
        let t = offset.dot(pixel.reflect_dir.as_dvec3());
        let sky = pixel.sky as f64;
        let slack = REL * sky + ULP_SCALE * (pixel.surface_point.length() as f64 + sky);
        prop_assert!(t >= -slack && t <= sky + slack, "{pixel:?}: t = {t}");
        let (horizontal, _) = dbp_normal(pixel.mirror_dir);
        if horizontal <= 1e-3 {
            let dbs = optics::dbs_approx_point(pixel.surface_point, pixel.reflect_dir, pixel.mirror_distance);
            prop_assert_eq!(ap, dbs, "{:?}: straight down, DBP is not DBS", pixel);
        }
    }

    /// DBP where `R'` runs nearly parallel to the vertical plane (`R'.n`
    /// around the 1e-4 guard, on both sides of 0): finite, `0 <= t <= sky`,
    /// and `t` never shrinks as `R'` turns further from the plane's normal.
    #[test]
    fn dbp_near_parallel_is_bounded(
        pixel in pixel(),
        along in prop_oneof![1 => Just(0.0f32), 1 => Just(1e-4f32), 4 => -1e-3f32..=1e-3],
        further in 0.0f32..=1e-3,
    ) {
        let (horizontal, n) = dbp_normal(pixel.mirror_dir);
        prop_assume!(horizontal > 2e-3);
        let sky = pixel.sky as f64;
        let slack = REL * sky + ULP_SCALE * (pixel.surface_point.length() as f64 + sky);
        let mut last = f64::INFINITY;
        for along in [along, along - further] {
            let reflect_dir = with_component_along(n.as_vec3(), along);
            let ap = optics::dbp_approx_point(
                pixel.surface_point, pixel.mirror_dir, reflect_dir, pixel.mirror_distance, pixel.sky,
            );
            prop_assert!(ap.is_finite(), "{pixel:?}, R'.n = {along}: AP = {ap}");
            let t = (ap.as_dvec3() - pixel.surface_point.as_dvec3()).dot(reflect_dir.as_dvec3());
            prop_assert!(t >= -slack && t <= sky + slack, "{pixel:?}, R'.n = {along}: t = {t}");
            if last.is_finite() {
                prop_assert!(t >= last - slack, "{pixel:?}: t = {last} at R'.n = {}, {t} at {along}", along + further);
            }
            last = t;
        }
    }

    /// DBP where `R'` runs parallel to the vertical plane or turns away from
    /// it (`R'.n <= 1e-4`, the guard `max(R'.n, 1e-4)`): `t` is the value at
    /// the guard, `min(d (R.n) 1e4, sky)`, so it is continuous there, within
    /// `[0, sky]`, and vanishes with `d` (at a contact line the lookup stays
    /// at the object's base instead of jumping into the sky). Note: the doc
    /// comments of `dbp_approx_point` (Rust and GLSL) say `t` is "held at the
    /// sky distance" here, which holds only for `d >= sky / (1e4 R.n)`.
    #[test]
    fn dbp_never_meeting_the_plane_is_the_guarded_value(pixel in pixel(), turn in 0.0f32..=1.0) {
        let (horizontal, n) = dbp_normal(pixel.mirror_dir);
        prop_assume!(horizontal > 2e-3);
        let t_along = |along: f32| {
            let reflect_dir = with_component_along(n.as_vec3(), along);
            let ap = optics::dbp_approx_point(
                pixel.surface_point, pixel.mirror_dir, reflect_dir, pixel.mirror_distance, pixel.sky,
            );
            (ap.is_finite(), (ap.as_dvec3() - pixel.surface_point.as_dvec3()).dot(reflect_dir.as_dvec3()))
        };
        let (finite, t) = t_along(-turn);
        let sky = pixel.sky as f64;
        let guarded = (pixel.mirror_distance as f64 * horizontal * 1e4).min(sky);
        let slack = REL * guarded + ULP_SCALE * (pixel.surface_point.length() as f64 + guarded);
        prop_assert!(finite, "{pixel:?}, R'.n = {}", -turn);
        prop_assert!(t >= -slack && t <= sky + slack, "{pixel:?}, R'.n = {}: t = {t}", -turn);
        prop_assert!(
            (t - guarded).abs() <= slack,
            "{pixel:?}, R'.n = {}: t = {t}, min(d (R.n) 1e4, sky) = {guarded}", -turn
        );
    }

    /// The typical method's shift is `k N'.xz` and no more: at most `|k|`.
    #[test]
    fn typical_uv_shift_is_bounded(pixel in pixel(), kx in 0.0f32..=10.0, ky in 0.0f32..=10.0, u in -2.0f32..=2.0) {
        let uv0 = Vec2::new(u, 1.0 - u);
        let k = Vec2::new(kx, ky);
        let uv = optics::typical_uv(uv0, pixel.wave_normal, k);
        prop_assert!(uv.is_finite());
        prop_assert!((uv - uv0).abs().cmple(k * 1.000001).all(), "uv0 {uv0} k {k} N' {}: {uv}", pixel.wave_normal);
    }

    /// `clip_to_uv` is finite for any clip position with coordinates up to
    /// 1e30, `w <= 0` (behind the eye) included. (Clip coordinates of a
    /// scene 1e5 m across stay near 1e5; beyond about 3e32 the division by a
    /// held `w` overflows f32, as any f32 division by 1e-6 would.)
    #[test]
    fn clip_to_uv_is_finite(
        x in prop_oneof![1 => Just(0.0f32), 4 => -1e30f32..=1e30, 4 => -1e3f32..=1e3],
        y in prop_oneof![1 => Just(0.0f32), 4 => -1e30f32..=1e30, 4 => -1e3f32..=1e3],
        w in prop_oneof![1 => Just(0.0f32), 1 => Just(-0.0f32), 1 => Just(1e-30f32), 4 => -1e6f32..=1e6],
    ) {
        let uv = optics::clip_to_uv(Vec4::new(x, y, 0.5, w));
        prop_assert!(uv.is_finite(), "clip_to_uv({x}, {y}, _, {w}) = {uv}");
        if w >= 1e-6 {
            let expected = Vec2::new(x / w, y / w) * 0.5 + 0.5;
            prop_assert!((uv - expected).abs().cmple(expected.abs() * 1e-6 + 1e-6).all());
        }
    }

    /// A point behind the eye (`w <= 0`) must not be read from inside the
    /// map: the GLSL says it "lands far outside [0, 1]". With `w` held at
    /// 1e-6 that is true only for `|x|` or `|y|` above 1e-6: a point on the
    /// eye's backward axis (or within 1e-6 clip units of it) lands inside,
    /// at the map's centre.
    #[test]
    fn clip_to_uv_behind_the_eye_lands_outside_the_map(
        x in prop_oneof![1 => Just(0.0f32), 4 => -10.0f32..=10.0],
        y in prop_oneof![1 => Just(0.0f32), 4 => -10.0f32..=10.0],
        w in prop_oneof![1 => Just(-1.0f32), 4 => -1e3f32..=-1e-3],
    ) {
        let uv = optics::clip_to_uv(Vec4::new(x, y, 0.5, w));
        let inside = (0.0..=1.0).contains(&uv.x) && (0.0..=1.0).contains(&uv.y);
        prop_assert!(!inside, "clip ({x}, {y}, _, {w}) behind the eye reads the map at {uv}");
    }

    /// The march's parameter (`segment_t`) runs from P at s = 0 to the far
    /// end at s = 1, never decreases, stays finite, and `segment_s` undoes
    /// it: for segments from a millimetre to 1e9 m long, from near and far
    /// points, whose clip w grows or shrinks a thousandfold on the way. The
    /// round trip is exact to a few ulp of s, and to a few ulp of s times
    /// w0 / far_w where the far end's w is the smaller: there t is nearly
    /// constant over the far part of the image and `far_t - t` keeps fewer
    /// digits (at 1e3 that is a hundredth of a pixel on a 100-pixel image).
    #[test]
    fn segment_parameter_runs_the_segment_and_inverts(
        s in prop_oneof![1 => Just(0.0f32), 1 => Just(1.0f32), 1 => 0.0f32..=1e-3, 8 => 0.0f32..=1.0],
        far_t in log_uniform(1e-3, 1e9),
        w0 in log_uniform(1e-3, 1e5),
        ratio in log_uniform(1e-3, 1e3),
    ) {
        let (far_t, w0) = (far_t as f32, w0 as f32);
        let far_w = w0 * ratio as f32;
        let t = optics::segment_t(s, far_t, w0, far_w);
        prop_assert!(t.is_finite() && (0.0..=far_t * (1.0 + 1e-5)).contains(&t), "t({s}) = {t} of {far_t}");
        prop_assert_eq!(optics::segment_t(0.0, far_t, w0, far_w), 0.0);
        let end = optics::segment_t(1.0, far_t, w0, far_w);
        prop_assert!((end - far_t).abs() <= 1e-6 * far_t, "t(1) = {end}, not {far_t}");
        let later = optics::segment_t((s + 1e-3).min(1.0), far_t, w0, far_w);
        prop_assert!(later >= t, "t decreases: t({s}) = {t} > {later}");
        let back = optics::segment_s(t, far_t, w0, far_w);
        let bound = s * (1e-5 + 16.0 * f32::EPSILON * (w0 / far_w).max(1.0));
        prop_assert!((back - s).abs() <= bound, "s(t({s})) = {back}, off by more than {bound}");
    }

    /// And it is the perspective-correct one: the point t(s) along the ray,
    /// projected, lands a fraction s of the way along the segment's image
    /// (where uniform steps in t would bunch up towards the far end).
    #[test]
    fn segment_parameter_is_perspective_correct(
        s in 0.0f32..=1.0,
        start in (-3.0f64..=3.0, -3.0f64..=3.0, log_uniform(0.05, 1e3)),
        dir in (-1.0f64..=1.0, -1.0f64..=1.0, -1.0f64..=1.0),
        far_t in log_uniform(1e-2, 1e4),
    ) {
        let (c0, d) = (glam::DVec3::new(start.0, start.1, start.2), glam::DVec3::new(dir.0, dir.1, dir.2));
        // Where w falls, the segment ends at half of P's w, as the shader ends it.
        let far_t = if d.z < 0.0 { far_t.min(0.5 * c0.z / -d.z) } else { far_t };
        let c1 = c0 + far_t * d;
        let uv = |c: glam::DVec3| glam::DVec2::new(c.x / c.z, c.y / c.z);
        let t = optics::segment_t(s, far_t as f32, c0.z as f32, c1.z as f32) as f64;
        let expected = uv(c0).lerp(uv(c1), s as f64);
        let got = uv(c0 + t * d);
        let span = (uv(c1) - uv(c0)).length() + uv(c0).length() * 1e-6;
        prop_assert!((got - expected).length() <= 1e-4 * span + 1e-9, "s {s}: {got} against {expected} (span {span})");
    }

    /// The march's bound. For a box standing on the water (from a millimetre
    /// to 100 km across, around, beside or under P's xz, its top from below
    /// the water to 100 km up) and the pixel's own R' (grazing, steep, below
    /// the horizon, 1e5 m out): every point of the ray inside the box has its
    /// t within `standing_box_interval`'s, whose ends are the exact ones to
    /// a few ulp (the slab test in f64 on the same f32 inputs). Both ends
    /// stay finite, as does `safe_inverse_direction`.
    #[test]
    fn standing_box_interval_is_the_part_inside(
        pixel in pixel(),
        corner in (-1.2f64..=0.2, -1.2f64..=0.2),
        size in (log_uniform(1e-3, 1e5), log_uniform(1e-3, 1e5)),
        height in prop_oneof![1 => Just(0.0), 1 => -10.0f64..=0.0, 8 => log_uniform(1e-4, 1e5)],
        u in 0.0f64..=1.0,
    ) {
        let p = pixel.surface_point;
        let dir = pixel.reflect_dir;
        let min_xz = Vec2::new((p.x as f64 + corner.0 * size.0) as f32, (p.z as f64 + corner.1 * size.1) as f32);
        let max_xz = min_xz + Vec2::new(size.0 as f32, size.1 as f32);
        let top = (pixel.h as f64 + height) as f32;
        let inverse = optics::safe_inverse_direction(dir);
        prop_assert!(inverse.is_finite(), "1 / {dir} = {inverse}");
        let (enter, exit) = optics::standing_box_interval(p, inverse, min_xz, max_xz, top);
        prop_assert!(enter.is_finite() && exit.is_finite(), "{dir} through the box: {enter}, {exit}");

        // The f64 slab test: x and z, then from the water up to the top.
        let (o, d) = (p.as_dvec3(), dir.as_dvec3());
        let slab = |lo: f64, hi: f64, o: f64, d: f64| {
            if d == 0.0 {
                if (lo..=hi).contains(&o) { (f64::NEG_INFINITY, f64::INFINITY) } else { (f64::INFINITY, f64::NEG_INFINITY) }
            } else {
                let (a, b) = ((lo - o) / d, (hi - o) / d);
                (a.min(b), a.max(b))
            }
        };
        let (x0, x1) = slab(min_xz.x as f64, max_xz.x as f64, o.x, d.x);
        let (z0, z1) = slab(min_xz.y as f64, max_xz.y as f64, o.z, d.z);
        let y1 = if d.y > 0.0 { (top as f64 - o.y) / d.y } else { f64::NEG_INFINITY };
        let (t0, t1) = (x0.max(z0).max(0.0), x1.min(z1).min(y1));

        // Each end is a difference of two f32s (correctly rounded) times a
        // rounded reciprocal, then exact min and max: a few ulp of itself.
        // Not compared: rays with a component under 1e-20 in size but not
        // zero, or falling (`safe_inverse_direction` has them rise that
        // slowly; the exact ray leaves the box at once, and the bound may
        // only be longer).
        let ordinary = dir.to_array().iter().all(|c| *c == 0.0 || c.abs() > 1e-20) && dir.y > 1e-20;
        let close = |f: f32, t: f64| (f as f64 - t).abs() <= 8.0 * f32::EPSILON as f64 * t.abs();
        if ordinary && t0 <= t1 {
            prop_assert!(close(enter, t0) && close(exit, t1), "[{enter}, {exit}], exactly [{t0}, {t1}]");
        } else if ordinary {
            prop_assert!(enter > exit || close(enter, t0) || close(exit, t1), "[{enter}, {exit}] for a miss ([{t0}, {t1}])");
        } else if t0 <= t1 {
            let t = t0 + u * (t1 - t0);
            prop_assert!(enter as f64 <= t * (1.0 + 1e-6) && exit as f64 >= t * (1.0 - 1e-6), "t = {t} not in [{enter}, {exit}]");
        }
    }

    /// The extra field of view of the reflection map: twice the steepest
    /// tilt, finite and within [0, pi) for any slope, negative or NaN ones
    /// read as flat.
    #[test]
    fn reflection_deviation_is_twice_the_tilt(slope in prop_oneof![1 => Just(f32::NAN), 8 => -10.0f32..=1e6]) {
        let deviation = optics::max_reflection_deviation(slope);
        prop_assert!(deviation.is_finite() && (0.0..std::f32::consts::PI).contains(&deviation), "{slope}: {deviation}");
        if slope > 0.0 {
            prop_assert!((deviation - 2.0 * slope.atan()).abs() <= 1e-6);
        }
    }
}

/// `fresnel_terms` for water near grazing, every f32 cosine step of 1e-6 up
/// to 1e-2 (alpha above 89.4 degrees): R + T = 1 within 1e-4, as at the
/// other angles. crates/scene/src/optics.rs misses it by up to about 1e-3 here (see
/// `fresnel_terms_conserve_energy`).
#[test]
fn fresnel_terms_conserve_energy_near_grazing_in_water() {
    let mut worst = (0.0f32, 0.0f32, 0.0f32, 0.0f32);
    for i in 0..=10_000 {
        let cos_alpha = i as f32 * 1e-6;
        let (r, t) = optics::fresnel_terms(cos_alpha, WATER_IOR);
        if (r + t - 1.0).abs() > worst.0 {
            worst = ((r + t - 1.0).abs(), cos_alpha, r, t);
        }
    }
    let (error, cos_alpha, r, t) = worst;
    assert!(error <= 1e-4, "cos(alpha) = {cos_alpha:e}, n = {WATER_IOR}: R = {r}, T = {t}, |R + T - 1| = {error:e}");
}

/// The physical facts at the ends of the Fresnel range (docs/testing.md).
#[test]
fn fresnel_at_the_ends() {
    assert!((optics::fresnel_reflectance(1.0, AIR_IOR, WATER_IOR) - 0.0204).abs() < 1e-4);
    assert_eq!(optics::fresnel_reflectance(0.0, AIR_IOR, WATER_IOR), 1.0);
    assert_eq!(optics::fresnel_reflectance(0.0, WATER_IOR, AIR_IOR), 1.0);
    assert!((optics::fresnel_reflectance(1.0, WATER_IOR, AIR_IOR) - 0.0204).abs() < 1e-4);
    let (r, t) = optics::fresnel_terms(0.0, WATER_IOR);
    assert!((r - 1.0).abs() < 1e-6 && t.abs() < 1e-4, "at grazing R = {r}, T = {t}");
}
