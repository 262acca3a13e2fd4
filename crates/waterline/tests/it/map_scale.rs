//! The maps' sizes follow `RendererOptions::reflection_scale` and
//! `refraction_scale`: about that fraction of the output's pixels (the
//! reflection map's over what it has at scale 1), the targets read back at
//! the layout's sizes, and a frame at a small scale is valid and finite.

use crate::common;

use waterline::frame::Frame;
use waterline::renderer::{Renderer, RendererOptions};
use waterline::views::MapScales;
use waterline::Method;

fn pixels(size: ash::vk::Extent2D) -> f64 {
    size.width as f64 * size.height as f64
}

fn assert_near(what: &str, scale: f64, got: f64, want: f64) {
    let error = (got - want).abs() / want;
    assert!(error <= 0.02, "{what} at scale {scale}: {got} pixels, want {want} within 2 % ({:.2} %)", error * 100.0);
}

#[test]
fn the_maps_sizes_follow_the_scales() {
    let mut scene = common::bundled("harbor");
    scene.set_size([320, 240]).expect("size");
    let output = 320.0 * 240.0;
    let gpu = common::gpu();
    let aspect = |s: ash::vk::Extent2D| s.width as f64 / s.height as f64;
    // The reflection map's pixels and shape at scale 1.
    let mut at_one = None;
    for scale in [1.0, 0.25, 2.0] {
        let scales = MapScales::new(scale, scale).expect("a scale in range");
        let options = RendererOptions { scales, ..Default::default() };
        let mut renderer = Renderer::new(&gpu, &scene, options).expect("renderer builds");
        renderer.render(&gpu, &Frame::at(&scene, Method::DBS, 1.5)).expect("frame renders");
        let layout = renderer.layout().clone();
        if scale == 1.0 {
            // Scale 1: the refraction map at the output size, the reflection
            // map with as many pixels as the output over the widened view.
            assert_eq!((layout.refraction_size.width, layout.refraction_size.height), (320, 240));
            assert_near("the reflection map", scale, pixels(layout.reflection_size), output);
            at_one = Some((pixels(layout.reflection_size), aspect(layout.reflection_size)));
        }
        let (reflection_at_one, shape_at_one) = at_one.expect("scale 1 first");
        assert_near("the refraction map", scale, pixels(layout.refraction_size), scale * output);
        assert_near("the reflection map", scale, pixels(layout.reflection_size), scale * reflection_at_one);
        let shape = aspect(layout.reflection_size);
        assert!(
            (shape / shape_at_one - 1.0).abs() < 0.02,
            "the reflection map's shape at {scale}: {shape} for {shape_at_one}"
        );
        let refraction_shape = aspect(layout.refraction_size);
        assert!((refraction_shape / (320.0 / 240.0) - 1.0).abs() < 0.02, "the refraction map's shape at {scale}");

        // The targets are the layout's sizes.
        let reflection = renderer.read_reflection_map(&gpu).expect("reflection map");
        let refraction = renderer.read_refraction_map(&gpu).expect("refraction map");
        assert_eq!(
            (reflection.width, reflection.height),
            (layout.reflection_size.width, layout.reflection_size.height)
        );
        assert_eq!(
            (refraction.width, refraction.height),
            (layout.refraction_size.width, layout.refraction_size.height)
        );
        common::assert_finite(&reflection);
        common::assert_finite(&refraction);
        let colour = renderer.read_colour(&gpu).expect("colour");
        assert_eq!((colour.width, colour.height), (320, 240));
        common::assert_finite(&colour);
    }
    common::finish(&gpu);
}

#[test]
fn scales_outside_the_range_are_refused() {
    // Refused where they are made: a renderer is only ever given scales in
    // range (`RendererOptions::scales` is a `MapScales`).
    for (reflection_scale, refraction_scale, named) in [
        (0.0, 1.0, "reflection scale"),
        (1.0, 5.0, "refraction scale"),
        (f64::NAN, 1.0, "reflection scale"),
        (1.0, -1.0, "refraction scale"),
    ] {
        let error = MapScales::new(reflection_scale, refraction_scale).expect_err("refused").to_string();
        assert!(error.contains(named) && error.contains("1/64..4"), "{error}");
    }
}
