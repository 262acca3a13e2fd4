//! The reflection and refraction maps hold what docs/method.md says: d in the
//! reflection map's alpha, and the clip plane keeps each map to its side of
//! the water.

use crate::common;

use glam::{Vec3, Vec4};
use waterline::frame::Frame;
use waterline::gpu::readback::FloatImage;
use waterline::views::Views;
use waterline::Method;

/// The eye-relative direction through the centre of texel (x, y) of a target
/// of `width` x `height` rendered with `view_proj`.
fn texel_direction(view_proj: glam::Mat4, x: u32, y: u32, width: u32, height: u32) -> Vec3 {
    let ndc_x = (x as f32 + 0.5) / width as f32 * 2.0 - 1.0;
    let ndc_y = (y as f32 + 0.5) / height as f32 * 2.0 - 1.0;
    // Reverse Z: the near plane is at depth 1.
    let near = view_proj.inverse() * Vec4::new(ndc_x, ndc_y, 1.0, 1.0);
    (near.truncate() / near.w).normalize()
}

fn is_sky(texel: [f32; 4], views: &Views) -> bool {
    texel[3] >= views.sky_distance * 0.999
}

/// A wall 20 m wide and 6 m tall (1 m of it under water) whose front face
/// is the plane z = -9.95, seen from 2 m above flat water.
fn wall_scene() -> waterline::scene::Scene {
    let text = common::scene_header([0.0, 2.0, 0.0], [0.0, 0.5, -10.0], [320, 240])
        + &common::water("")
        + &common::object("wall", "wall", [0.0, -1.0, -10.0], [20.0, 6.0, 1.0], [0.8, 0.7, 0.6]);
    common::inline_scene("wall", &text)
}

#[test]
fn reflection_distance_matches_the_analytic_distance_to_a_wall() {
    let scene = wall_scene();
    let gpu = common::gpu();
    let renderer = common::render(&gpu, &scene, Method::DBS, false);
    let views = renderer.views().clone();
    let map = renderer.read_reflection_map(&gpu).expect("reflection map");
    drop(renderer);
    common::finish(&gpu);
    let (checked, sky_checked, worst) = check_wall_distances(&map, &views, 1.0, 2.0f32.powi(-10));
    println!(
        "checked d at {checked} wall texels (worst error {worst:.2} of the tolerance) and {sky_checked} sky texels"
    );
    assert!(checked > 5000, "only {checked} texels of the wall were checked");
    assert!(sky_checked > 1000, "only {sky_checked} sky texels were checked");
}

/// Compares the map's d with the analytic distance to the wall of
/// `wall_scene` scaled by `scale`, within `relative` of d (plus a millimetre
/// at scale 1); returns (wall texels, sky texels, worst error over tolerance).
fn check_wall_distances(map: &FloatImage, views: &Views, scale: f32, relative: f32) -> (usize, usize, f32) {
    let (w, h) = (map.width, map.height);
    let h_rel = views.water_height;
    let wall_z = -9.95f32 * scale;
    let (mut checked, mut sky_checked, mut worst) = (0, 0, 0.0f32);
    for y in 0..h {
        for x in 0..w {
            let dir = texel_direction(views.reflection_view_proj, x, y, w, h);
            let texel = map.at(x, y);
            if dir.y >= -1e-3 || dir.z >= -1e-3 {
                continue;
            }
            // The eye ray meets the water at t_p and the (mirrored) wall at t_w.
            let t_p = h_rel / dir.y;
            let t_w = wall_z / dir.z;
            let hit = dir * t_w;
            // Keep clear of the wall's edges and of the waterline, where a
            // texel covers two surfaces.
            let inside = hit.x.abs() < 9.0 * scale && hit.y < h_rel - 0.2 * scale && hit.y > h_rel - 4.5 * scale;
            let outside = hit.x.abs() > 11.0 * scale || hit.y < h_rel - 5.5 * scale;
            if t_w > t_p && inside {
                let expected = t_w - t_p;
                // The format's significant bits, plus interpolation.
                let tolerance = expected * relative + 1e-3 * scale;
                let error = (texel[3] - expected).abs();
                worst = worst.max(error / tolerance);
                assert!(
                    error <= tolerance,
                    "texel ({x}, {y}): d = {} but the wall is {expected} m from the water along the ray",
                    texel[3]
                );
                checked += 1;
            } else if outside || t_w <= t_p {
                assert!(is_sky(texel, views), "texel ({x}, {y}) should see sky: alpha {}", texel[3]);
                sky_checked += 1;
            }
        }
    }
    (checked, sky_checked, worst)
}

/// The largest relative error of d against the analytic distance over the
/// wall's texels, for `wall_scene` scaled by `scale`.
fn wall_relative_error(map: &FloatImage, views: &Views, scale: f32) -> f64 {
    let h_rel = views.water_height;
    let mut worst = 0.0f64;
    for y in 0..map.height {
        for x in 0..map.width {
            let dir = texel_direction(views.reflection_view_proj, x, y, map.width, map.height);
            if dir.y >= -1e-3 || dir.z >= -1e-3 {
                continue;
            }
            let dir = dir.as_dvec3();
            let (t_p, t_w) = (h_rel as f64 / dir.y, -9.95 * scale as f64 / dir.z);
            let hit = dir * t_w;
            let s = scale as f64;
            let inside = hit.x.abs() < 9.0 * s && hit.y < h_rel as f64 - 0.2 * s && hit.y > h_rel as f64 - 4.5 * s;
            if t_w > t_p && inside {
                let expected = t_w - t_p;
                worst = worst.max((map.at(x, y)[3] as f64 - expected).abs() / expected);
            }
        }
    }
    worst
}

#[test]
fn sixteen_and_thirty_two_bit_distances_across_scene_scales() {
    // The same wall scene from 6 cm to 600 m tall: d's relative error in a
    // 16-bit and a 32-bit float reflection map.
    let gpu = common::gpu();
    let base = wall_scene();
    println!("scale   16-bit max relative error   32-bit max relative error");
    for scale in [0.01f64, 1.0, 100.0] {
        let scene = common::transformed(&base, scale, glam::DVec3::ZERO);
        let mut errors = Vec::new();
        for f32_distances in [false, true] {
            let options = waterline::renderer::RendererOptions { f32_distances, ..Default::default() };
            let mut renderer = waterline::renderer::Renderer::new(&gpu, &scene, options).expect("renderer");
            renderer.render(&gpu, &Frame::at(&scene, Method::DBS, 0.0)).expect("frame");
            let views = renderer.views().clone();
            let map = renderer.read_reflection_map(&gpu).expect("map");
            drop(renderer);
            errors.push(wall_relative_error(&map, &views, scale as f32));
        }
        println!("{scale:>6}   {:>25.2e}   {:>25.2e}", errors[0], errors[1]);
        // 16-bit floats keep 11 significant bits: storing d rounds it by up
        // to 2^-11 of itself; the rasteriser's interpolation adds about as
        // much. Two ulps, 2^-9, is the bound.
        assert!(errors[0] < 2.0f64.powi(-9), "16-bit error {} at scale {scale}", errors[0]);
        assert!(errors[1] < 1e-4, "32-bit error {} at scale {scale}", errors[1]);
        assert!(errors[1] <= errors[0], "32-bit floats were less precise than 16-bit ones at scale {scale}");
    }
    common::finish(&gpu);
}

/// Texels of `a` that hold geometry where `b`, dilated by one texel, holds none.
fn geometry_not_in(a: &FloatImage, b: &FloatImage, views: &Views) -> usize {
    let (w, h) = (a.width, a.height);
    let mut count = 0;
    for y in 0..h {
        for x in 0..w {
            if is_sky(a.at(x, y), views) {
                continue;
            }
            let mut covered = false;
            for dy in -1i32..=1 {
                for dx in -1i32..=1 {
                    let (nx, ny) = (x as i32 + dx, y as i32 + dy);
                    if nx >= 0
                        && ny >= 0
                        && (nx as u32) < w
                        && (ny as u32) < h
                        && !is_sky(b.at(nx as u32, ny as u32), views)
                    {
                        covered = true;
                    }
                }
            }
            if !covered {
                count += 1;
            }
        }
    }
    count
}

#[test]
fn the_clip_plane_keeps_each_map_to_its_side_of_the_water() {
    // A post from 3 m below to 3 m above the water, compared with the same
    // post cut at the water: the reflection map of the whole post must hold
    // nothing that the upper half does not, and its refraction map nothing
    // that the lower half does not.
    let scene_with = |y: f64, height: f64| {
        let text = common::scene_header([0.0, 2.0, 0.0], [0.0, 0.0, -8.0], [320, 240])
            + &common::water("")
            + &common::object("post", "post", [0.0, y, -8.0], [1.0, height, 1.0], [0.8, 0.2, 0.2]);
        common::inline_scene("post", &text)
    };
    let gpu = common::gpu();
    let maps = |scene| {
        let renderer = common::render(&gpu, &scene, Method::DBS, false);
        (
            renderer.views().clone(),
            renderer.read_reflection_map(&gpu).unwrap(),
            renderer.read_refraction_map(&gpu).unwrap(),
        )
    };
    let (views, whole_reflection, whole_refraction) = maps(scene_with(-3.0, 6.0));
    let (_, upper_reflection, _) = maps(scene_with(0.0, 3.0));
    let (_, _, lower_refraction) = maps(scene_with(-3.0, 3.0));
    common::finish(&gpu);

    let geometry = |m: &FloatImage| m.texels.iter().filter(|t| !is_sky(**t, &views)).count();
    assert!(geometry(&upper_reflection) > 500, "the post's upper half barely shows in the reflection map");
    assert!(geometry(&lower_refraction) > 500, "the post's lower half barely shows in the refraction map");
    let below_in_reflection = geometry_not_in(&whole_reflection, &upper_reflection, &views);
    let above_in_refraction = geometry_not_in(&whole_refraction, &lower_refraction, &views);
    println!(
        "reflection map: {} post texels, {below_in_reflection} from below the water; refraction map: {} post texels, {above_in_refraction} from above it",
        geometry(&whole_reflection),
        geometry(&whole_refraction)
    );
    assert_eq!(below_in_reflection, 0, "geometry below the water appears in the reflection map");
    assert_eq!(above_in_refraction, 0, "geometry above the water appears in the refraction map");
}
