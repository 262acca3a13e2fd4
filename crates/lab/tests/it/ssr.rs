//! Screen-space reflection (`ssr`, `ssr-dbs`) where the answer is known: a
//! box and a post standing in flat water. SSR's hits are checked against
//! the CPU tracer's true hit along R'; the share of water pixels where SSR
//! has no answer against the share whose true hit the main view cannot
//! show; `ssr-dbs` against `ssr` and `dbs`; the objects drawn before the
//! water still hide it; frames of both kinds in flight together.

use crate::common;

use glam::{DVec3, Vec2, Vec4};
use waterline::frame::{place_objects, Frame};
use waterline::renderer::{Pass, Renderer, RendererOptions};
use waterline::scene::Scene;
use waterline::views::Views;
use waterline::Method;
use waterline_lab::raytrace::SceneTracer;
use waterline_lab::ssr;

const SIZE: [u32; 2] = [512, 384];
const TIME: f32 = 1.5;

fn method(name: &str) -> Method {
    name.parse().expect("a method of the table")
}

/// A box 1.2 m wide and 1 m deep, 8 m ahead, and a post 0.6 m across
/// beside and behind it, standing in flat water (no waves), seen from
/// 1.5 m above the water.
fn box_and_post(name: &str) -> Scene {
    let text = common::scene_header([0.0, 1.5, 0.0], [0.0, 0.3, -8.0], SIZE)
        + &common::water("")
        + &common::object("box", "box", [0.0, 0.5, -8.0], [1.2, 5.0, 1.0], [0.7, 0.3, 0.2])
        + &common::object("post", "post", [2.2, -3.0, -11.0], [0.6, 7.0, 0.6], [0.55, 0.4, 0.25]);
    common::inline_scene(name, &text)
}

fn renderer(gpu: &waterline::gpu::Gpu, scene: &Scene) -> Renderer {
    Renderer::new(gpu, scene, RendererOptions { analysis: true, ..Default::default() }).expect("renderer builds")
}

/// The eye ray through pixel (x, y)'s centre (eye-relative, unit), as
/// `lab::tradeoff::truth` builds it.
fn eye_ray(views: &Views, x: u32, y: u32) -> DVec3 {
    let size = views.output_size;
    let ndc = Vec2::new((x as f32 + 0.5) / size.width as f32, (y as f32 + 0.5) / size.height as f32) * 2.0 - 1.0;
    let near = views.view_proj.inverse() * Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
    (near.truncate() / near.w).as_dvec3().normalize()
}

/// Where the eye ray through (x, y) meets the water, and R' there: on flat
/// water the mirror ray R.
fn water_ray(views: &Views, x: u32, y: u32) -> Option<(DVec3, DVec3)> {
    let dir = eye_ray(views, x, y);
    if dir.y >= 0.0 {
        return None;
    }
    let surface = dir * (views.water_height as f64 / dir.y);
    Some((surface, DVec3::new(dir.x, -dir.y, dir.z)))
}

/// Where an eye-relative point shows in the main view, in pixels; None
/// behind the eye.
fn pixel_of(views: &Views, point: DVec3) -> Option<Vec2> {
    let clip = views.view_proj * point.as_vec3().extend(1.0);
    let size = Vec2::new(views.output_size.width as f32, views.output_size.height as f32);
    (clip.w > 0.0).then(|| (Vec2::new(clip.x, clip.y) / clip.w * 0.5 + 0.5) * size)
}

/// Whether the main view shows `point` (eye-relative): on screen, and
/// nothing in front of it along the eye ray.
fn shown(views: &Views, tracer: &SceneTracer, point: DVec3) -> bool {
    let size = Vec2::new(views.output_size.width as f32, views.output_size.height as f32);
    let on_screen = pixel_of(views, point).is_some_and(|p| p.x >= 0.0 && p.y >= 0.0 && p.x < size.x && p.y < size.y);
    let distance = point.length();
    on_screen && tracer.trace(DVec3::ZERO, point / distance, distance).is_none_or(|hit| hit.distance >= distance - 2e-3)
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

/// Per water pixel where SSR reports a hit, the hit it reports (P + t R',
/// t from the analysis output) against the tracer's first hit along R';
/// and the water pixels where it reports none against those whose true
/// hit the main view shows, which a march through its depth could find.
#[test]
fn ssr_hits_agree_with_the_traced_truth_on_a_box_and_a_post_in_flat_water() {
    let scene = box_and_post("ssr-truth");
    let gpu = common::gpu();
    let mut renderer = renderer(&gpu, &scene);
    let frame = Frame::at(&scene, method("ssr"), TIME);
    renderer.render(&gpu, &frame).expect("frame renders");
    let analysis = renderer.read_analysis(&gpu).expect("analysis").expect("analysis was asked for");
    let normals = renderer.read_normal_map(&gpu).expect("normal map");
    common::finish(&gpu);
    common::assert_finite(&analysis);
    let tilt = normals.texels.iter().map(|n| n[0].hypot(n[2]) / n[1]).fold(0.0f32, f32::max);
    assert!(tilt < 1e-4, "the water is not flat (normals tilt by {tilt}): R' is not R");

    let views = renderer.views();
    let placements = place_objects(&scene, &frame.transforms).expect("placements");
    let tracer = SceneTracer::new(&scene, &placements, views.eye).expect("tracer");
    let sky = views.sky_distance as f64;
    let size = Vec2::new(SIZE[0] as f32, SIZE[1] as f32);
    let (mut water, mut shown_hits, mut false_hits, mut missed_shown, mut found_hidden) = (0, 0, 0, 0, 0);
    let (mut screen_px, mut texel_px, mut t_relative) = (Vec::new(), Vec::new(), Vec::new());
    for y in 0..SIZE[1] {
        for x in 0..SIZE[0] {
            let texel = analysis.at(x, y);
            if texel[3] == 0.0 {
                continue;
            }
            assert!(texel[3] == 1.0 || texel[3] == -1.0, "({x}, {y}): flag {}", texel[3]);
            let (surface, reflect) = water_ray(views, x, y).expect("water shows only below the horizon");
            water += 1;
            let truth = tracer.trace(surface + reflect * 1e-6, reflect, sky);
            let truth_shown = truth.is_some_and(|hit| shown(views, &tracer, hit.point));
            shown_hits += truth_shown as usize;
            if texel[3] == -1.0 {
                missed_shown += truth_shown as usize;
                continue;
            }
            let Some(hit) = truth else {
                false_hits += 1;
                continue;
            };
            found_hidden += !truth_shown as usize;
            let t = texel[2] as f64;
            let reported = pixel_of(views, surface + reflect * t).expect("the reported hit is in front of the eye");
            let true_pixel = pixel_of(views, hit.point).expect("the true hit is in front of the eye");
            screen_px.push((reported - true_pixel).length() as f64);
            // The uv written is the centre of the texel the march stopped in,
            // which holds the ray's point at t.
            texel_px.push((Vec2::new(texel[0], texel[1]) * size - reported).abs().max_element() as f64);
            t_relative.push((t - hit.distance).abs() / hit.distance);
        }
    }
    let hits = screen_px.len();
    for v in [&mut screen_px, &mut texel_px, &mut t_relative] {
        v.sort_by(f64::total_cmp);
    }
    let coverage = ssr::coverage(&analysis).expect("an SSR analysis image");
    let unseen_share = (water - shown_hits) as f64 / water as f64;
    println!(
        "{water} water pixels, {hits} SSR hits ({false_hits} where the true ray meets nothing, {found_hidden} whose \
         true hit the view hides); screen error to the true hit: median {:.2} px, 99th percentile {:.2}, max {:.2}; \
         t error: median {:.2} %, 99th percentile {:.2} %; reported texel to ray point: max {:.2} px",
        percentile(&screen_px, 0.5),
        percentile(&screen_px, 0.99),
        screen_px[hits - 1],
        100.0 * percentile(&t_relative, 0.5),
        100.0 * percentile(&t_relative, 0.99),
        texel_px[hits - 1]
    );
    println!(
        "SSR has no answer at {} of {water} water pixels ({:.2} %); the true hit is not shown in the view at {:.2} %; \
         {missed_shown} of the {shown_hits} pixels whose true hit the view shows were missed",
        coverage.misses,
        100.0 * coverage.miss_share(),
        100.0 * unseen_share
    );
    assert_eq!(coverage.water, water, "the coverage counts other water pixels than the analysis shows");
    assert!(hits > 2000, "only {hits} SSR hits: the scene does not test the march");
    // A ray that passes within a pixel of a silhouette meets the object's
    // edge texel in the depth, which the truth's thin ray misses: about 1 %
    // of the hits here, the fringe around the box's and the post's edges.
    assert!(false_hits * 75 <= hits, "{false_hits} of {hits} hits where the true ray meets nothing");
    assert!(texel_px[hits - 1] <= 0.6, "a reported texel does not hold the ray's point at t");
    // A march of one-pixel steps stops within a step of where the ray
    // enters the surface; a wrong depth, thickness or step is off by many.
    assert!(percentile(&screen_px, 0.5) <= 0.75, "median screen error {:.2} px", percentile(&screen_px, 0.5));
    assert!(percentile(&screen_px, 0.99) <= 2.0, "99th-percentile screen error {:.2} px", percentile(&screen_px, 0.99));
    assert!(percentile(&t_relative, 0.99) <= 0.05, "99th-percentile t error {:.3}", percentile(&t_relative, 0.99));
    // The share SSR cannot answer is the share whose truth it cannot see.
    assert!(
        (0.5..0.99).contains(&coverage.miss_share()),
        "a miss share of {:.3} is not this scene's",
        coverage.miss_share()
    );
    assert!(
        (coverage.miss_share() - unseen_share).abs() <= 0.01,
        "SSR misses {:.2} % of the water, the view does not show the true hit at {:.2} %",
        100.0 * coverage.miss_share(),
        100.0 * unseen_share
    );
    assert!(missed_shown * 50 <= shown_hits, "{missed_shown} of {shown_hits} shown true hits missed");
}

/// `ssr-dbs` takes `ssr`'s answer where the march hit and DBS's lookup
/// where it did not: colour and analysis, pixel by pixel.
#[test]
fn ssr_dbs_is_ssr_where_the_march_hits_and_dbs_where_it_does_not() {
    let scene = box_and_post("ssr-dbs");
    let gpu = common::gpu();
    let mut renderer = renderer(&gpu, &scene);
    let mut shots = Vec::new();
    for name in ["ssr", "ssr-dbs", "dbs"] {
        renderer.render(&gpu, &Frame::at(&scene, method(name), TIME)).expect("frame renders");
        let colour = renderer.read_colour(&gpu).expect("colour");
        let analysis = renderer.read_analysis(&gpu).expect("analysis").expect("analysis was asked for");
        shots.push((colour, analysis));
    }
    common::finish(&gpu);
    let close = |a: &[f32], b: &[f32]| a.iter().zip(b).all(|(a, b)| (a - b).abs() <= 1e-4 * (1.0 + b.abs()));
    let [(ssr_colour, ssr_analysis), (mixed_colour, mixed_analysis), (dbs_colour, dbs_analysis)] = &shots[..] else {
        unreachable!("three shots")
    };
    let (mut hits, mut misses, mut other_flag, mut hit_differs, mut miss_differs, mut ssr_not_dbs) = (0, 0, 0, 0, 0, 0);
    for i in 0..ssr_analysis.texels.len() {
        let (s, m, d) = (ssr_analysis.texels[i], mixed_analysis.texels[i], dbs_analysis.texels[i]);
        if s[3] != m[3] {
            other_flag += 1;
        } else if s[3] == 1.0 {
            hits += 1;
            hit_differs += !(close(&mixed_colour.texels[i][..3], &ssr_colour.texels[i][..3]) && close(&m, &s)) as usize;
        } else if s[3] == -1.0 {
            misses += 1;
            miss_differs +=
                !(close(&mixed_colour.texels[i][..3], &dbs_colour.texels[i][..3]) && close(&m[..3], &d[..3])) as usize;
            ssr_not_dbs += !close(&ssr_colour.texels[i][..3], &dbs_colour.texels[i][..3]) as usize;
        }
    }
    println!(
        "{hits} hits, {misses} misses; ssr-dbs differs from ssr at {hit_differs} hits, from dbs at {miss_differs} \
         misses; ssr differs from dbs at {ssr_not_dbs} misses; {other_flag} pixels where the two marches disagree"
    );
    assert_eq!(other_flag, 0, "the two variants' marches disagree");
    assert!(hits > 2000 && misses > 20_000, "{hits} hits and {misses} misses do not test both sides");
    assert_eq!(hit_differs, 0, "where the march hit, ssr-dbs is not ssr");
    assert_eq!(miss_differs, 0, "where the march did not hit, ssr-dbs is not dbs");
    // ssr's fallback, the sky along R', is not DBS's lookup: the comparison
    // above could tell a wrong fallback.
    assert!(ssr_not_dbs > 1000, "ssr and dbs differ at only {ssr_not_dbs} misses");
}

/// The objects are drawn before the water, which is depth-tested against
/// them: where the eye ray meets an object before the water no water shows
/// (the analysis output, drawn over the main view's depth, is zero) and the
/// picture is the object's whatever the lookup; where it meets the water
/// first, the water shows. For the single-pass methods and for the
/// screen-space ones, whose water is drawn in a second render pass.
#[test]
fn objects_in_front_of_the_water_hide_it() {
    let scene = box_and_post("ssr-hides");
    let gpu = common::gpu();
    let mut renderer = renderer(&gpu, &scene);
    let frame = Frame::at(&scene, Method::DBS, TIME);
    let placements = place_objects(&scene, &frame.transforms).expect("placements");
    let mut colours = Vec::new();
    for m in [Method::DBS, Method::TYPICAL, method("ssr")] {
        renderer.render(&gpu, &Frame::at(&scene, m, TIME)).expect("frame renders");
        let analysis = renderer.read_analysis(&gpu).expect("analysis").expect("analysis was asked for");
        let views = renderer.views();
        let tracer = SceneTracer::new(&scene, &placements, views.eye).expect("tracer");
        let (mut hidden, mut open, mut wrong) = (0, 0, 0);
        for y in 0..SIZE[1] {
            for x in 0..SIZE[0] {
                let dir = eye_ray(views, x, y);
                let water_at = if dir.y < 0.0 { views.water_height as f64 / dir.y } else { f64::INFINITY };
                let object_at = tracer.trace(DVec3::ZERO, dir, 1e4).map_or(f64::INFINITY, |h| h.distance);
                if !water_at.is_finite() {
                    continue;
                }
                let water_shows = analysis.at(x, y)[3] != 0.0;
                if object_at < water_at {
                    hidden += 1;
                    wrong += water_shows as usize;
                } else {
                    open += 1;
                    wrong += !water_shows as usize;
                }
            }
        }
        println!("{m}: {hidden} pixels where an object hides the water, {open} where it shows, {wrong} wrong");
        assert!(hidden > 3000 && open > 50_000, "{m}: the scene does not test the order");
        // Pixel centres on a silhouette edge may round either way.
        assert!(wrong <= 10, "{m}: {wrong} pixels show water behind an object, or hide water in front of one");
        colours.push((renderer.read_colour(&gpu).expect("colour"), analysis));
    }
    common::finish(&gpu);
    // Where no water shows, the picture does not depend on the lookup.
    let (reference, reference_analysis) = &colours[0];
    for (colour, _) in &colours[1..] {
        let differing = (0..reference.texels.len())
            .filter(|&i| reference_analysis.texels[i][3] == 0.0 && reference.texels[i] != colour.texels[i])
            .count();
        assert_eq!(differing, 0, "pixels without water differ between lookups");
    }
}

/// Frames of the screen-space methods (two render passes and a copy in the
/// main view) and of the others, two in flight, one after another: the
/// synchronization validation sees no hazard between them, and each frame
/// times every pass it draws.
#[test]
fn screen_space_and_single_pass_frames_alternate_in_flight() {
    let scene = box_and_post("ssr-in-flight");
    let gpu = common::gpu();
    let mut renderer = renderer(&gpu, &scene);
    let sequence = ["dbs", "ssr", "ssr-dbs", "typical", "ssr", "dbs", "ssr-dbs", "ssr"];
    let mut stats = Vec::new();
    for (i, name) in sequence.iter().enumerate() {
        let frame = Frame::at(&scene, method(name), TIME + 0.1 * i as f32);
        let (_, retired) = renderer.submit(&gpu, &frame).expect("frame submits");
        stats.extend(retired);
    }
    stats.extend(renderer.finish(&gpu).expect("frames finish"));
    common::finish(&gpu);
    assert_eq!(stats.len(), sequence.len());
    for s in &stats {
        let rounded: Vec<(Pass, f64)> = s.pass_ms.iter().map(|(p, ms)| (p, (ms * 100.0).round() / 100.0)).collect();
        println!("{}: {rounded:?} ms", s.shading);
        for (pass, ms) in s.pass_ms.iter() {
            assert!(ms >= 0.0, "{}: the {pass} pass took {ms} ms", s.shading);
        }
        assert!(s.pass_ms[Pass::Water] > 0.0, "{}: the water pass was not timed", s.shading);
    }
}
