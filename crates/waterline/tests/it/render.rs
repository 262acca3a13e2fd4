//! Every bundled scene renders with the paper's methods and the
//! screen-space ones, on lavapipe with
//! validation: the images are not blank and no float target holds NaN or
//! infinity.

use crate::common;

use waterline::frame::Frame;
use waterline::renderer::{Renderer, RendererOptions};
use waterline::Method;

/// One test per bundled scene, so that the test threads share them out.
macro_rules! renders_with_every_method {
    ($($test:ident: $name:literal),* $(,)?) => {
        $(
            #[test]
            fn $test() {
                renders_with_every_method($name);
            }
        )*
        /// Every bundled scene has its test here.
        #[test]
        fn every_bundled_scene_is_rendered() {
            let tested = [$($name),*];
            let dir = crate::common::repo().join("assets/scenes");
            for entry in std::fs::read_dir(&dir).expect("assets/scenes") {
                let path = entry.expect("a directory entry").path();
                if path.extension().is_some_and(|e| e == "toml") {
                    let stem = path.file_stem().and_then(|s| s.to_str()).expect("a name");
                    assert!(tested.contains(&stem), "{stem} is bundled but not rendered here");
                }
            }
        }
    };
}

renders_with_every_method! {
    harbor_renders_with_every_method: "harbor",
    pillars_renders_with_every_method: "pillars",
    grazing_renders_with_every_method: "grazing",
    marina_renders_with_every_method: "marina",
    gltf_renders_with_every_method: "gltf",
    quay_renders_with_every_method: "quay",
    pier_renders_with_every_method: "pier",
    shore_renders_with_every_method: "shore",
    harbour_dense_renders_with_every_method: "harbour-dense",
    harbor_swell_renders_with_every_method: "harbor-swell",
    harbor_sunset_renders_with_every_method: "harbor-sunset",
    marina_sunset_renders_with_every_method: "marina-sunset",
}

fn renders_with_every_method(name: &str) {
    let gpu = common::gpu();
    {
        let scene = common::bundled(name);
        let mut renderer = Renderer::new(&gpu, &scene, RendererOptions { analysis: true, ..Default::default() })
            .expect("renderer builds");
        // The paper's three, and the screen-space methods, which draw the
        // main view in two render passes.
        for method in Method::paper().chain(Method::every().filter(|m| m.row().screen_space)) {
            let stats = renderer.render(&gpu, &Frame::at(&scene, method, 2.0)).expect("frame renders");
            let colour = renderer.read_colour(&gpu).expect("colour reads back");
            common::assert_finite(&colour);
            // Not blank: the picture has many distinct grey levels and both
            // bright sky and darker water or objects.
            let luminance: Vec<f32> =
                colour.texels.iter().map(|t| 0.2126 * t[0] + 0.7152 * t[1] + 0.0722 * t[2]).collect();
            let mean = luminance.iter().sum::<f32>() / luminance.len() as f32;
            let variance = luminance.iter().map(|l| (l - mean).powi(2)).sum::<f32>() / luminance.len() as f32;
            assert!(mean > 0.05 && mean < 0.95, "{name}/{method}: mean luminance {mean}");
            assert!(variance > 1e-3, "{name}/{method}: the image is nearly uniform (variance {variance})");
            let analysis = renderer.read_analysis(&gpu).expect("analysis reads back").expect("analysis was asked for");
            common::assert_finite(&analysis);
            // Zero where no water shows (the screen-space methods write -1
            // where their march had no answer).
            let water_pixels = analysis.texels.iter().filter(|t| t[3] != 0.0).count();
            assert!(water_pixels > colour.texels.len() / 10, "{name}/{method}: only {water_pixels} water pixels");
            for image in [
                renderer.read_reflection_map(&gpu).expect("reflection map"),
                renderer.read_refraction_map(&gpu).expect("refraction map"),
                renderer.read_normal_map(&gpu).expect("normal map"),
                renderer.read_height_map(&gpu).expect("height map"),
                renderer.read_fresnel_table(&gpu).expect("fresnel table"),
            ] {
                common::assert_finite(&image);
            }
            assert!(stats.main_triangles > 0 && stats.water_triangles > 0, "{name}/{method}: nothing drawn");
            println!(
                "{name}/{method}: {:.1} ms wall; triangles reflection {}, refraction {}, main {}, water {}",
                stats.wall_ms,
                stats.reflection_triangles,
                stats.refraction_triangles,
                stats.main_triangles,
                stats.water_triangles
            );
        }
    }
    common::finish(&gpu);
}

#[test]
fn a_scene_with_nothing_below_the_water_gets_a_one_texel_refraction_map() {
    // Only what the scene requires: a wall standing on the water, nothing
    // under it; the refraction map can hold only deep water.
    let text = common::scene_header([0.0, 2.0, 0.0], [0.0, 0.5, -10.0], [160, 120])
        + &common::water(common::HARBOR_WAVES)
        + &common::object("wall", "wall", [0.0, 0.0, -10.0], [20.0, 6.0, 1.0], [0.8, 0.7, 0.6]);
    let scene = common::inline_scene("dry", &text);
    let gpu = common::gpu();
    let renderer = common::render(&gpu, &scene, Method::DBS, false);
    let refraction = renderer.read_refraction_map(&gpu).expect("refraction map");
    let colour = renderer.read_colour(&gpu).expect("colour");
    drop(renderer);
    common::finish(&gpu);
    assert_eq!((refraction.width, refraction.height), (1, 1));
    common::assert_finite(&colour);
}
