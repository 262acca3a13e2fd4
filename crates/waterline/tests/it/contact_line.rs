//! The paper's point: a post standing in wavy water. At its base the typical
//! method samples sky (a gap between the post and its reflection) where DBS
//! samples the post. Counted from the analysis readback.

use crate::common;

use waterline::Method;

/// A post 0.6 m across standing 8 m ahead in harbor-like waves, seen from
/// 1.5 m above the water.
fn post_in_water(name: &str) -> waterline::scene::Scene {
    let text = common::scene_header([0.0, 1.5, 0.0], [0.0, 0.3, -8.0], [512, 384])
        + &common::water(common::HARBOR_WAVES)
        + &common::object("post", "post", [0.0, -3.0, -8.0], [0.6, 7.0, 0.6], [0.55, 0.4, 0.25]);
    common::inline_scene(name, &text)
}

#[test]
fn dbs_closes_the_gap_that_typical_leaves_at_the_base_of_a_post() {
    let scene = post_in_water("contact");
    let gpu = common::gpu();
    let counts = common::gap_counts(&gpu, &scene, &[Method::TYPICAL, Method::DBS, Method::DBP], "post");
    common::finish(&gpu);
    let (band, typical) = counts[0];
    let (_, dbs) = counts[1];
    assert!(band > 100, "the band along the waterline has only {band} pixels");
    assert!(typical > 50, "typical leaves only {typical} gap pixels: the test scene does not show the artefact");
    assert!(dbs * 10 <= typical, "DBS samples sky at {dbs} pixels, typical at {typical}: not a small fraction");
}

/// The edge fade engines ship with the typical lookup: in front of a
/// post's base the water behind P is shallow (the eye ray meets the post's
/// submerged part), so the fade shrinks the shift there. It narrows the
/// gap, but at a post in deep water most of it stays (measured 111 of
/// typical's 133 pixels here): even a third of typical's shift jumps past a
/// thin reflection. Over open water it is typical, pixel for pixel.
#[test]
fn the_edge_fade_narrows_typicals_gap_at_the_base_of_a_post() {
    let scene = post_in_water("contact-fade");
    let gpu = common::gpu();
    let mut counts = Vec::new();
    let mut far_uv = Vec::new();
    for method in [Method::TYPICAL, Method::TYPICAL_FADE] {
        let renderer = common::render(&gpu, &scene, method, true);
        let analysis = renderer.read_analysis(&gpu).expect("analysis").expect("analysis was asked for");
        common::assert_finite(&analysis);
        let (band, gaps) = common::gap_count(&analysis, renderer.views().sky_distance);
        println!("{method}: {gaps} of {band} pixels along the post's waterline sample sky");
        counts.push(gaps);
        // The lookup of the bottom-left corner's water, far from the post.
        far_uv.push(analysis.texels[383 * 512 + 8]);
    }
    common::finish(&gpu);
    let (typical, fade) = (counts[0], counts[1]);
    assert!(typical > 50, "typical leaves only {typical} gap pixels");
    assert!(fade < typical, "the fade leaves {fade} gap pixels, typical {typical}: it narrowed nothing");
    assert_eq!(far_uv[0], far_uv[1], "over open water the fade changed typical's lookup");
}

/// typical-eye, three.js's Water's lookup: typical's shift scaled by
/// 20 m (0.001 / m + 1 / |P - C|). Read from the analysis at every water
/// pixel against typical's shift and the lookup with no shift (typical at
/// k = 0), its shift is typical's, parallel, times that factor of the eye's
/// distance to P, which the test finds from the pixel's ray and the water
/// plane: so near water shifts more than typical, far water less.
#[test]
fn typical_eye_scales_typicals_shift_by_the_eyes_distance() {
    let scene = post_in_water("contact-eye");
    let gpu = common::gpu();
    let mut renderer = waterline::renderer::Renderer::new(
        &gpu,
        &scene,
        waterline::renderer::RendererOptions { analysis: true, ..Default::default() },
    )
    .expect("renderer builds");
    let mut lookups = Vec::new();
    for (method, k) in
        [(Method::TYPICAL, 0.0), (Method::TYPICAL, scene.water.typical_k), (Method::TYPICAL_EYE, scene.water.typical_k)]
    {
        let mut frame = waterline::frame::Frame::at(&scene, method, 1.5);
        frame.lookup.typical_k = k;
        renderer.render(&gpu, &frame).expect("frame renders");
        let analysis = renderer.read_analysis(&gpu).expect("analysis").expect("analysis was asked for");
        common::assert_finite(&analysis);
        lookups.push(analysis);
    }
    common::finish(&gpu);
    let views = renderer.views();
    let (width, height) = (views.output_size.width, views.output_size.height);
    let inverse = views.view_proj.inverse();
    let (mut checked, mut nearer, mut farther) = (0, 0, 0);
    for y in 0..height {
        for x in 0..width {
            let i = (y * width + x) as usize;
            let [uv0, typical, eye] =
                [0, 1, 2].map(|m| glam::Vec2::new(lookups[m].texels[i][0], lookups[m].texels[i][1]));
            let shift = typical - uv0;
            if lookups[0].texels[i].iter().all(|c| *c == 0.0) || shift.length() < 2e-3 {
                continue;
            }
            // P on the water plane (y = 0, the eye 1.5 m above it) along the pixel centre's ray.
            let ndc = glam::Vec2::new((x as f32 + 0.5) / width as f32, (y as f32 + 0.5) / height as f32) * 2.0 - 1.0;
            let near = inverse * glam::Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
            let dir = (near.truncate() / near.w).normalize();
            if dir.y > -1e-3 {
                continue;
            }
            let distance = 1.5 / -dir.y;
            let factor = waterline::optics::TYPICAL_EYE_REFERENCE * (0.001 + 1.0 / distance);
            let expected = shift * factor;
            let got = eye - uv0;
            assert!(
                (got - expected).length() <= 0.01 * expected.length() + 2e-6,
                "pixel ({x}, {y}), {distance:.2} m away: typical-eye shifted {got:?}, expected {expected:?} (typical's {shift:?} times {factor:.4})"
            );
            checked += 1;
            nearer += (distance < 19.0) as usize;
            farther += (distance > 21.0) as usize;
        }
    }
    assert!(
        checked > 10_000 && nearer > 1000 && farther > 1000,
        "{checked} pixels checked, {nearer} near, {farther} far"
    );
}
