//! The inputs the GLSL and the Rust optics are compared on: a deterministic
//! mix of water pixels, the extremes one by one, and rays from harbor's water
//! under its march boxes.

use super::*;

/// splitmix64: the deterministic choices of the input mix.
pub(super) struct Choices(pub(super) u64);

impl Choices {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }
    fn pick<T: Copy>(&mut self, values: &[T]) -> T {
        values[(self.next() % values.len() as u64) as usize]
    }
    /// Log-uniform in [lo, hi].
    fn log(&mut self, lo: f32, hi: f32) -> f32 {
        (lo.ln() + self.unit() * (hi.ln() - lo.ln())).exp()
    }
}

/// One water pixel as the water shader sees it.
pub(super) struct Pixel {
    h: f32,
    surface_point: Vec3,
    wave_normal: Vec3,
    mirror_distance: f32,
    sky: f32,
    /// R' when it is not `reflect(E, N')` (the DBP denominator cases).
    reflect_dir: Option<Vec3>,
}

pub(super) fn harbor_pixel(surface_point: Vec3, reflect_dir: Vec3) -> Pixel {
    Pixel {
        h: surface_point.y,
        surface_point,
        wave_normal: Vec3::Y,
        mirror_distance: 5.0,
        sky: 1e3,
        reflect_dir: Some(reflect_dir),
    }
}

pub(super) fn wave_normal(tilt_degrees: f32, azimuth: f32) -> Vec3 {
    let t = tilt_degrees.to_radians();
    Vec3::new(t.sin() * azimuth.cos(), t.cos(), t.sin() * azimuth.sin())
}

/// The reflection camera of a scene: looking along `forward` from the eye,
/// a 50 degree field of view widened for the waves, reflection map 4:3, as
/// crates/waterline/src/views.rs builds it (reversed infinite depth).
pub(super) fn reflection_view_proj(forward: Vec3) -> Mat4 {
    let up = if forward.cross(Vec3::Y).length() > 1e-3 { Vec3::Y } else { Vec3::Z };
    use glam::camera::rh::{proj::vulkan::perspective_infinite_reverse, view::look_to_mat4};
    perspective_infinite_reverse(70f32.to_radians(), 4.0 / 3.0, 0.05) * look_to_mat4(Vec3::ZERO, forward, up)
}

pub(super) fn record(pixel: &Pixel, index: usize, count: usize, choices: &mut Choices) -> OpticsInput {
    let p = pixel.surface_point;
    let eye_dir = p.normalize();
    let mirror_dir = optics::mirror_direction(eye_dir);
    let reflect_dir = pixel.reflect_dir.unwrap_or_else(|| optics::reflect(eye_dir, pixel.wave_normal));
    let d = pixel.mirror_distance;

    // The point for distance_beyond_plane: usually the mirrored hit `P + d E`
    // (the reflection map's alpha), sometimes a point a hair below, on, or
    // above the plane.
    let beyond = match choices.next() % 8 {
        0 => Vec3::new(p.x, pixel.h * (1.0 + 1e-6), p.z),
        1 => Vec3::new(p.x, pixel.h, p.z),
        2 => Vec3::new(p.x, pixel.h + choices.log(1e-6, 10.0), p.z),
        _ => p + d * eye_dir,
    };

    // The clip position: the reflection lookup of the DBS point from a camera
    // looking somewhere ahead (sometimes behind it), or an arbitrary one
    // with w around and below 0.
    let clip = if choices.next().is_multiple_of(3) {
        let w = choices.pick(&[-1e3, -1.0, -1e-6, -1e-7, -0.0, 0.0, 1e-7, 1e-6, 1e-3, 0.5, 1.0, 1e5]);
        let x = choices.pick(&[0.0, 1e-7, -1e-3, 0.7, -3.0, 1e3, -1e5]);
        let y = choices.pick(&[0.0, -1e-7, 1e-3, -0.4, 2.0, -1e3, 1e5]);
        Vec4::new(x, y, 0.5, w)
    } else {
        let forward = wave_normal(choices.pick(&[90.0, 80.0, 60.0, 10.0, 0.0]), choices.unit() * 6.3);
        let forward = Vec3::new(forward.x, -forward.y, forward.z);
        let ap = optics::dbs_approx_point(p, reflect_dir, d);
        reflection_view_proj(forward) * optics::mirror_point(ap, pixel.h).extend(1.0)
    };
    let uv0 = optics::clip_to_uv(clip);
    let k = choices.pick(&[Vec2::ZERO, Vec2::splat(1.2), Vec2::new(0.05, 0.1), Vec2::splat(10.0)]);
    let eta = choices.pick(&[AIR_IOR / WATER_IOR, WATER_IOR / AIR_IOR, 1.0]);

    // Every Fresnel angle, from 0 to 90 degrees across the records, and the
    // cosines just outside [0, 1] that a dot product of unit vectors gives.
    let cos_incidence = match index % 97 {
        0 => 0.0,
        1 => 1.0,
        2 => 1.0 + EPS,
        3 => -1e-7,
        4 => 1e-7,
        5 => (1.0 / WATER_IOR).asin().cos(),
        _ => (90.0 * index as f32 / (count - 1) as f32).to_radians().cos(),
    };
    let n2 = if index % 5 == 4 { choices.pick(&[1.1, 1.5, 2.4]) } else { WATER_IOR };

    // The march's segment: from P (clip w0) to the sky along R', whose w
    // grows, barely changes or shrinks (but stays positive) on the way.
    let w0 = choices.log(1e-3, 1e5);
    let far_t = pixel.sky;
    let slope = choices.pick(&[1.0, 1e-3, 0.0, -0.5 * w0 / far_t, -0.999 * w0 / far_t]);
    let far_w = w0 + far_t * slope;
    let s = match index % 7 {
        0 => 0.0,
        1 => 1.0,
        2 => 1e-7,
        3 => 1.0 - 1e-7,
        _ => choices.unit(),
    };

    // A box standing on the water around P, beside it, or under the water
    // (its top below h), from a millimetre to 100 km across; a box edge
    // sometimes exactly at P.
    let size = Vec2::new(choices.log(1e-3, 1e5), choices.log(1e-3, 1e5));
    let min_xz = match choices.next() % 4 {
        0 => Vec2::new(p.x, p.z) - 0.5 * size,
        1 => Vec2::new(p.x, p.z),
        2 => Vec2::new(p.x, p.z) + Vec2::new(choices.log(1e-3, 1e5), -choices.log(1e-3, 1e5)),
        _ => Vec2::new(p.x, p.z) - size,
    };
    let top = match choices.next() % 5 {
        0 => pixel.h - choices.log(1e-3, 10.0),
        1 => pixel.h,
        _ => pixel.h + choices.log(1e-4, 1e5),
    };

    // Filtered waves' slope moments: a mean slope up to 0.5, a variance up
    // to 0.25 (sometimes none, sometimes rounding below none), and the
    // Fresnel average's spread from a still mirror to the table's reach.
    let mean = Vec2::new(choices.unit() - 0.5, choices.unit() - 0.5) * choices.pick(&[0.0, 0.1, 1.0]);
    let spread = Vec2::new(choices.unit(), choices.unit()) * choices.pick(&[0.0, 0.01, 0.25]);
    let rounding = choices.pick(&[0.0, 0.0, -1e-7]);
    let moments = [mean.x, mean.y, mean.x * mean.x + spread.x + rounding, mean.y * mean.y + spread.y];
    let sigma = choices.pick(&[0.0, 0.01, 0.1, 0.3, 0.5]);
    // The lobe's gradients in a reflection map from a camera like the clip
    // position's, t up to the sky, the pixel's footprint from none to a
    // tenth of the map.
    // One Gerstner wave, from the sweeps' ripples to swell, at a rest
    // position up to 200 m out and a time up to 10 minutes on, with a
    // choppiness from none to the folding limit.
    let wavenumber = choices.log(0.05, 60.0);
    let direction = choices.unit() * 6.3;
    let amplitude = choices.log(1e-3, 0.9) / wavenumber;
    let gerstner_wave =
        [wavenumber * direction.cos(), wavenumber * direction.sin(), amplitude, (9.81 * wavenumber).sqrt()];
    let gerstner_at = [
        (choices.unit() * 2.0 - 1.0) * choices.log(0.1, 200.0),
        (choices.unit() * 2.0 - 1.0) * choices.log(0.1, 200.0),
        choices.log(1e-3, 600.0),
        choices.pick(&[0.0, 0.3, 0.7, 1.0]),
    ];
    let lod_forward = wave_normal(choices.pick(&[80.0, 60.0, 10.0]), choices.unit() * 6.3);
    let lod_view_proj = reflection_view_proj(Vec3::new(lod_forward.x, -lod_forward.y, lod_forward.z));
    let footprint = choices.pick(&[0.0, 1e-3, 0.1]);
    let lod = [
        choices.pick(&[0.0, 0.5, 5.0, 50.0, pixel.sky]),
        footprint * choices.unit(),
        footprint * (choices.unit() - 0.5),
        footprint * choices.unit(),
    ];
    let lod_level = [lod[0], choices.pick(&[0.0, 1.0, 16.0, 1e4]), 1008.0, 780.0];
    // The sun: at every elevation from straight down to straight up, the
    // horizon's neighbourhood among them, and sometimes just where the wave
    // normal mirrors it to the eye (the glint's peak). The slopes' variance
    // from none (the lobe's floor) to a slope of 1 per axis.
    let elevation = choices.pick(&[-90.0f32, -10.0, -1e-3, 0.0, 1e-5, 0.5, 5.0, 30.0, 60.0, 89.99, 90.0]).to_radians();
    let azimuth = choices.unit() * 6.3;
    let sun = match choices.next() % 4 {
        0 => optics::reflect(eye_dir, pixel.wave_normal).normalize(),
        _ => Vec3::new(elevation.cos() * azimuth.cos(), elevation.sin(), elevation.cos() * azimuth.sin()),
    };
    let glint_variance = [0.0f32, 1e-8, optics::MIN_GLINT_VARIANCE, 1e-3, 0.01, 0.1, 1.0];
    let glint = [mean.x, mean.y, choices.pick(&glint_variance), choices.pick(&glint_variance)];
    // Radiance from none to a sun's, at exposures of -10 to +10 stops.
    let brightness = choices.pick(&[0.0, 1e-4, 0.5, 1.0, 30.0, 1e6]);
    let radiance = Vec3::new(choices.unit(), choices.unit(), choices.unit()) * brightness;
    let exposure = choices.pick(&[1.0f32, 0.25, 4.0, (-10.0f32).exp2(), 10.0f32.exp2()]);

    OpticsInput {
        surface: v4(p, pixel.h),
        eye: v4(eye_dir, d),
        wave_normal: v4(pixel.wave_normal, pixel.sky),
        mirror: v4(mirror_dir, eta),
        perturbed: v4(reflect_dir, 0.0),
        beyond: v4(beyond, 0.0),
        clip: clip.to_array(),
        typical: [uv0.x, uv0.y, k.x, k.y],
        fresnel: [cos_incidence, AIR_IOR, n2, sigma],
        segment: [s, far_t, w0, far_w],
        stand: [min_xz.x, min_xz.y, min_xz.x + size.x, min_xz.y + size.y],
        stand_top: [top, 0.0, 0.0, 0.0],
        moments,
        lod,
        lod_level,
        wave: gerstner_wave,
        gerstner: gerstner_at,
        sun: v4(sun, 0.0),
        glint,
        picture: v4(radiance, exposure),
        lod_view_proj: lod_view_proj.to_cols_array_2d(),
    }
}

/// Harbor's march boxes and its eye-relative water height.
pub(super) fn harbor_boxes() -> ([f32; MARCH_CONSTANTS], f32) {
    let path = crate::common::repo().join("assets/scenes/harbor.toml");
    let scene = Scene::load(&path).expect("the harbor scene");
    let views = Views::new(&scene).expect("its views");
    (march_fixed_constants(&scene, views.eye), views.water_height)
}

/// The mix of water pixels, then the extremes one by one, then harbor's
/// water under its boxes.
pub(super) fn pixels(choices: &mut Choices, boxes: &[f32], harbor_h: f32) -> Vec<Pixel> {
    let mut pixels = Vec::new();
    // Harbor's water, 40 m either side and 120 m ahead, rays rising out of
    // it at any angle; then one ray out of the middle of every box.
    for _ in 0..1000 {
        let p = Vec3::new(80.0 * choices.unit() - 40.0, harbor_h, -120.0 * choices.unit());
        let up = choices.pick(&[0.02, 0.2, 0.5, 1.0]);
        let dir = Vec3::new(choices.unit() - 0.5, up * choices.unit(), -choices.unit()).normalize();
        pixels.push(harbor_pixel(p, dir));
    }
    for b in boxes.chunks_exact(5) {
        let p = Vec3::new(0.5 * (b[0] + b[2]), harbor_h, 0.5 * (b[1] + b[3]));
        pixels.push(harbor_pixel(p, Vec3::new(0.05, 1.0, -0.1).normalize()));
    }
    for _ in 0..3500 {
        let h = -choices.pick(&[1e-6, 1e-3, 0.05, 1.0, 2.0, 10.0, 1e3]);
        let r = match choices.next() % 6 {
            0 => choices.pick(&[0.0, 1e-5, 1e5]),
            _ => choices.log(1e-4, 1e5),
        };
        let azimuth = choices.unit() * 6.3;
        let any_tilt = choices.unit() * 63.0;
        let tilt = choices.pick(&[0.0, 5.0, 20.0, 45.0, 63.0, any_tilt]);
        let sky = choices.pick(&[1e5, 1e3, 50.0]);
        let d = match choices.next() % 5 {
            0 => choices.pick(&[0.0, 1e-6, 1e-3, sky]),
            _ => choices.log(1e-6, sky),
        };
        pixels.push(Pixel {
            h,
            surface_point: Vec3::new(r * azimuth.cos(), h, r * azimuth.sin()),
            wave_normal: wave_normal(tilt, choices.unit() * 6.3),
            mirror_distance: d,
            sky,
            reflect_dir: None,
        });
    }
    // Grazing views: E.y from -1e-3 down to -1e-11, steep waves on them.
    for (i, r) in [1e3f32, 1e4, 1e5].into_iter().enumerate() {
        for h in [-1e-6f32, -1e-3, -1.0] {
            for tilt in [0.0, 30.0, 63.0] {
                for azimuth in [0.0, 1.5, 3.1] {
                    pixels.push(Pixel {
                        h,
                        surface_point: Vec3::new(r, h, -0.5 * i as f32),
                        wave_normal: wave_normal(tilt, azimuth),
                        mirror_distance: 3.0,
                        sky: 1e5,
                        reflect_dir: None,
                    });
                }
            }
        }
    }
    // DBP's denominator: R' with R'.n from 1e-3 down through the 1e-4 guard
    // to 0 and negative (turning away), for d from a contact line to the sky.
    for (x, z) in [(8.0f32, -3.0f32), (-1e5, 2.0), (0.01, 40.0)] {
        let p = Vec3::new(x, -2.0, z);
        let n = Vec3::new(p.x, 0.0, p.z).normalize();
        let side = Vec3::Y.cross(n);
        for along in [1e-3f32, 2e-4, 1.0001e-4, 1e-4, 0.9999e-4, 1e-5, 0.0, -1e-5, -0.3, -1.0] {
            for d in [0.0f32, 1e-6, 0.5, 10.0, 1e5] {
                let rest = (1.0 - along * along).max(0.0).sqrt();
                let reflect_dir = along * n + rest * (0.6 * Vec3::Y + 0.8 * side);
                pixels.push(Pixel {
                    h: -2.0,
                    surface_point: p,
                    wave_normal: Vec3::Y,
                    mirror_distance: d,
                    sky: 1e5,
                    reflect_dir: Some(reflect_dir),
                });
            }
        }
    }
    // Looking straight down and around DBP's fallback to DBS (|R.xz| = 1e-3).
    for r in [0.0f32, 1e-7, 1e-4, 5e-4, 2e-3, 1e-2] {
        for tilt in [0.0, 20.0, 63.0] {
            pixels.push(Pixel {
                h: -1.0,
                surface_point: Vec3::new(r, -1.0, 0.0),
                wave_normal: wave_normal(tilt, 0.7),
                mirror_distance: 4.0,
                sky: 1e5,
                reflect_dir: None,
            });
        }
    }
    pixels
}
