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
