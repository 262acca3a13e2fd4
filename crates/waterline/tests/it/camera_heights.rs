//! Any camera height the scene check accepts renders the water where it
//! is: from the lowest accepted height up, the water each picture shows
//! (its analysis output) covers the pixels whose eye ray meets the water,
//! which reaches the horizon, counted on the host.

use crate::common;

use glam::{DVec3, Vec4};
use waterline::frame::Frame;
use waterline::renderer::{Renderer, RendererOptions};
use waterline::scene::{Camera, MIN_CAMERA_HEIGHT};
use waterline::views::Views;
use waterline::Method;

/// Water pixels on the host: the eye ray through the pixel's centre goes
/// down, so it meets the water plane.
fn expected_water(views: &Views) -> usize {
    let size = views.output_size;
    let inverse = views.view_proj.inverse();
    let mut count = 0;
    for y in 0..size.height {
        for x in 0..size.width {
            let ndc = glam::Vec2::new(
                (x as f32 + 0.5) / size.width as f32 * 2.0 - 1.0,
                (y as f32 + 0.5) / size.height as f32 * 2.0 - 1.0,
            );
            let near = inverse * Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
            let dir = (near.truncate() / near.w).as_dvec3().normalize();
            if dir.y < 0.0 {
                count += 1;
            }
        }
    }
    count
}

#[test]
fn every_accepted_camera_height_shows_the_water_where_it_is() {
    let gpu = common::gpu();
    let text = format!(
        "{}{}{}",
        common::scene_header([0.0, 2.0, 20.0], [0.0, 1.0, 0.0], [128, 96]),
        common::water(common::HARBOR_WAVES),
        // Only a sea floor: nothing above the water hides it.
        common::object("floor", "box", [0.0, -5.0, -60.0], [200.0, 1.0, 200.0], [0.5, 0.5, 0.4]),
    );
    let base = common::inline_scene("camera-heights", &text);
    let mut renderer =
        Renderer::new(&gpu, &base, RendererOptions { analysis: true, ..Default::default() }).expect("renderer");
    // Looking along the water, and down onto it (for the high cameras).
    let forwards = [DVec3::new(0.0, -0.05, -1.0), DVec3::new(0.0, -0.6, -1.0)];
    let mut heights = vec![MIN_CAMERA_HEIGHT];
    heights.extend([3e-6, 1e-5, 1e-4, 1e-3, 1e-2, 0.1, 1.0, 10.0, 100.0, 1000.0]);
    for (h, forward) in heights.into_iter().flat_map(|h| forwards.map(|f| (h, f))) {
        let position = DVec3::new(0.0, base.water.height + h, 20.0);
        let camera = Camera { position, target: position + forward, ..base.camera };
        renderer.render(&gpu, &Frame::at(&base, Method::DBS, 1.0).with_camera(camera)).expect("frame");
        let analysis = renderer.read_analysis(&gpu).expect("analysis").expect("asked for");
        let shown = analysis.texels.iter().filter(|t| t.iter().any(|c| *c != 0.0)).count();
        let expected = expected_water(renderer.views());
        let pixels = analysis.texels.len();
        println!("height {h:e} m, looking {forward}: {shown} water pixels shown, {expected} expected of {pixels}");
        // Only pixels whose centre lies on the horizon line may go either way.
        let allowed = 128;
        assert!(shown.abs_diff(expected) <= allowed, "height {h:e} m: {shown} water pixels, {expected} expected");
    }
    drop(renderer);
    // Below the limit, the camera is refused, naming it.
    let mut low = base.clone();
    low.camera.position.y = base.water.height + MIN_CAMERA_HEIGHT * 0.5;
    let message = Views::new(&low).expect_err("refused").to_string();
    assert!(message.contains("less than 2e-6 m above it"), "{message}");
    common::finish(&gpu);
}
