//! Section 4, step 5: the water surface. One pipeline per lookup method
//! (and one per method for the analysis output), all reading the reflection
//! map, the refraction map, the normal map and the Fresnel table.

use std::collections::HashMap;

use ash::vk;

use super::geometry::SceneGeometry;
use super::shared::{self, SharedResources};
use crate::error::Result;
use crate::gpu::descriptors::{self, Resource};
use crate::gpu::pipeline::{self, GraphicsPipelineDesc, VertexLayout};
use crate::gpu::{image, Gpu, Image, Owned};
use crate::method::{Method, Shading};
use crate::passes::frame::reflected_boxes;
use crate::scene::Scene;
use crate::views::Views;

/// How many boxes around what the reflection map shows the march's pipeline
/// bakes in (`BOX(0)` to `BOX(23)` in `shaders-glsl/lib/reflected_bounds.glsl`;
/// `tests/layout.rs` holds the two to each other). The choice is measured
/// in the README ("The march's bounds are what make it affordable").
pub const MARCH_BOXES: usize = 24;
/// Per box: min x, min z, max x, max z, top.
const BOX_FLOATS: usize = 5;
/// The march's specialization constants, constant_id 0 to this less one.
pub const MARCH_CONSTANTS: usize = MARCH_BOXES * BOX_FLOATS;

/// The march's specialization constants: `MARCH_BOXES` boxes around the
/// part above the water of everything the reflection map shows
/// (`frame::reflected_boxes`), eye-relative, each as min x, min z, max x,
/// max z and top (every box stands on the water). Each is widened by a
/// millionth of its distance and size, more than rounding to f32 can take
/// away. Spare slots repeat the first box (a ray's span over the boxes is
/// the same); with nothing above the water, one box below it, which no
/// rising ray enters.
///
/// Constants rather than uniforms, because the camera and the scene are
/// fixed for a renderer's life, and because on lavapipe boxes read per
/// pixel from the frame's uniform block cost much more (README).
pub fn march_constants(scene: &Scene, views: &Views) -> [f32; MARCH_CONSTANTS] {
    let boxes = reflected_boxes(scene, views, MARCH_BOXES);
    let h = views.water_height;
    let mut constants: Vec<f32> = boxes
        .iter()
        .flat_map(|b| {
            let (lo, hi) = (b.min - views.eye, b.max - views.eye);
            let pad = 1e-6 * (lo.abs().max(hi.abs()).max_element() + (hi - lo).length());
            let (lo, hi) = ((lo - pad).as_vec3(), (hi + pad).as_vec3());
            [lo.x, lo.z, hi.x, hi.z, hi.y]
        })
        .collect();
    let spare: Vec<f32> = match constants.get(..BOX_FLOATS) {
        Some(first) => first.to_vec(),
        None => vec![0.0, 0.0, 0.0, 0.0, h - 1.0],
    };
    while constants.len() < MARCH_CONSTANTS {
        constants.extend_from_slice(&spare);
    }
    constants.try_into().expect("at most MARCH_BOXES boxes, then spares")
}

/// The images the water shader samples.
pub struct WaterInputs<'a> {
    pub reflection_map: &'a Image,
    pub refraction_map: &'a Image,
    pub normal_map: &'a Image,
    pub fresnel_table: &'a Image,
}

/// Fields are declared in the order they are destroyed: dependents first.
/// Fields named `_x` are held only to be freed with the pass.
pub struct WaterPass {
    pipelines: HashMap<(Method, bool), Owned<vk::Pipeline>>,
    /// The benchmark's floor: the water drawn with a constant colour.
    floor: Option<Owned<vk::Pipeline>>,
    layout: Owned<vk::PipelineLayout>,
    set: vk::DescriptorSet,
    _pool: Owned<vk::DescriptorPool>,
    _set_layout: Owned<vk::DescriptorSetLayout>,
    _clamp_sampler: Owned<vk::Sampler>,
    _repeat_sampler: Owned<vk::Sampler>,
    _nearest_sampler: Owned<vk::Sampler>,
}

impl WaterPass {
    /// `main_pass` is the render pass of the shaded image, `analysis_pass`
    /// that of the analysis image, when one is wanted.
    pub fn new(
        gpu: &Gpu,
        shared: &SharedResources,
        inputs: &WaterInputs,
        main_pass: vk::RenderPass,
        analysis_pass: Option<vk::RenderPass>,
        with_floor: bool,
        march_constants: &[f32; MARCH_CONSTANTS],
    ) -> Result<WaterPass> {
        let fragment = vk::ShaderStageFlags::FRAGMENT;
        let sampled = vk::DescriptorType::COMBINED_IMAGE_SAMPLER;
        let set_layout = descriptors::set_layout(
            gpu,
            "water set layout",
            &[
                (0, sampled, fragment),
                (1, sampled, fragment),
                (2, sampled, fragment),
                (3, sampled, fragment),
                (4, sampled, fragment),
                (5, sampled, fragment),
            ],
        )?;
        let layout =
            pipeline::pipeline_layout(gpu, "water pipeline layout", &[*shared.frame_layout, *set_layout], 0, fragment)?;
        let pool = descriptors::pool(gpu, "water descriptor pool", 1)?;
        let set = descriptors::allocate(gpu, *pool, *set_layout, "water set")?;
        let clamp_sampler = image::create_sampler(
            gpu,
            "clamped linear sampler",
            vk::Filter::LINEAR,
            vk::SamplerAddressMode::CLAMP_TO_EDGE,
        )?;
        let repeat_sampler =
            image::create_sampler(gpu, "repeating linear sampler", vk::Filter::LINEAR, vk::SamplerAddressMode::REPEAT)?;
        let nearest_sampler = image::create_sampler(
            gpu,
            "clamped nearest sampler",
            vk::Filter::NEAREST,
            vk::SamplerAddressMode::CLAMP_TO_EDGE,
        )?;
        let read = vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL;
        descriptors::write(
            gpu,
            set,
            &[
                (0, Resource::Sampled(inputs.reflection_map.view, *clamp_sampler, read)),
                (1, Resource::Sampled(inputs.refraction_map.view, *clamp_sampler, read)),
                (2, Resource::Sampled(inputs.normal_map.view, *repeat_sampler, read)),
                (3, Resource::Sampled(inputs.fresnel_table.view, *clamp_sampler, read)),
                (4, Resource::Sampled(inputs.reflection_map.view, *nearest_sampler, read)),
                (5, Resource::Sampled(inputs.refraction_map.view, *nearest_sampler, read)),
            ],
        );
        let mut pipelines = HashMap::new();
        for method in Method::EVERY {
            let mut variants = vec![(false, main_pass, vk::CompareOp::GREATER)];
            if let Some(analysis) = analysis_pass {
                // The analysis image is drawn over the main pass's depth: the
                // water shows where its own depth is what the main pass kept.
                variants.push((true, analysis, vk::CompareOp::GREATER_OR_EQUAL));
            }
            for (analysis, render_pass, compare) in variants {
                let name = format!("water {method}{} pipeline", if analysis { " analysis" } else { "" });
                let pipeline = pipeline::graphics_pipeline(
                    gpu,
                    &GraphicsPipelineDesc {
                        name: &name,
                        vertex_shader: "water.vert",
                        fragment_shader: method.fragment_shader(analysis),
                        vertex_layout: VertexLayout::WaterGrid,
                        layout: *layout,
                        render_pass,
                        cull_mode: vk::CullModeFlags::NONE,
                        front_face: vk::FrontFace::COUNTER_CLOCKWISE,
                        depth_write: !analysis,
                        depth_compare: compare,
                        fragment_constants: if method == Method::March { march_constants } else { &[] },
                    },
                )?;
                pipelines.insert((method, analysis), pipeline);
            }
        }
        let floor = if with_floor {
            Some(pipeline::graphics_pipeline(
                gpu,
                &GraphicsPipelineDesc {
                    name: "water pipeline (floor)",
                    vertex_shader: "water.vert",
                    fragment_shader: shared::FLOOR_FRAGMENT_SHADER,
                    vertex_layout: VertexLayout::WaterGrid,
                    layout: *layout,
                    render_pass: main_pass,
                    cull_mode: vk::CullModeFlags::NONE,
                    front_face: vk::FrontFace::COUNTER_CLOCKWISE,
                    depth_write: true,
                    depth_compare: vk::CompareOp::GREATER,
                    fragment_constants: &[],
                },
            )?)
        } else {
            None
        };
        Ok(WaterPass {
            pipelines,
            floor,
            layout,
            set,
            _pool: pool,
            _set_layout: set_layout,
            _clamp_sampler: clamp_sampler,
            _repeat_sampler: repeat_sampler,
            _nearest_sampler: nearest_sampler,
        })
    }

    pub fn record(
        &self,
        gpu: &Gpu,
        cmd: vk::CommandBuffer,
        shared: &SharedResources,
        geometry: &SceneGeometry,
        chunks: &[usize],
        shading: Shading,
        analysis: bool,
    ) {
        let pipeline = match shading {
            Shading::Lookup(method) => self.pipelines.get(&(method, analysis)).map(|p| p.raw()),
            Shading::Floor => self.floor.as_ref().map(|p| p.raw()),
        };
        let Some(pipeline) = pipeline else { return };
        shared::bind(gpu, cmd, pipeline);
        shared.bind_frame(gpu, cmd, *self.layout);
        // SAFETY: the water layout has the water set at set 1.
        unsafe {
            gpu.device.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::GRAPHICS, *self.layout, 1, &[self.set], &[])
        };
        geometry.draw_water(gpu, cmd, chunks);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::passes::frame::reflection_draws;
    use crate::scene::Bounds;
    use glam::DVec3;

    fn harbor() -> Scene {
        Scene::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/harbor.toml"))
            .expect("the harbor scene")
    }

    /// Box `i` of the constants, back in f64: (min, max).
    fn slot(constants: &[f32], i: usize, h: f64) -> (DVec3, DVec3) {
        let c = &constants[BOX_FLOATS * i..BOX_FLOATS * (i + 1)];
        (DVec3::new(c[0] as f64, h, c[1] as f64), DVec3::new(c[2] as f64, c[4] as f64, c[3] as f64))
    }

    #[test]
    fn march_boxes_hold_everything_the_reflection_map_shows() {
        let scene = harbor();
        let views = Views::new(&scene).expect("views");
        let constants = march_constants(&scene, &views);
        assert_eq!(constants.len(), MARCH_BOXES * BOX_FLOATS);
        assert!(constants.iter().all(|c| c.is_finite()));
        let h = views.water_height as f64;
        let draws = reflection_draws(&scene, &views);
        assert!(draws.len() > MARCH_BOXES, "harbor has more objects ({}) than boxes: some share", draws.len());
        for i in draws {
            let b = scene.objects[i].bounds;
            let above = Bounds { min: DVec3::new(b.min.x, b.min.y.max(scene.water.height), b.min.z), max: b.max };
            let (lo, hi) = (above.min - views.eye, above.max - views.eye);
            let held = (0..MARCH_BOXES).any(|k| {
                let (min, max) = slot(&constants, k, h);
                min.x <= lo.x && min.z <= lo.z && max.x >= hi.x && max.z >= hi.z && max.y >= hi.y
            });
            assert!(held, "{} ({lo} .. {hi}, eye-relative) is in no box", scene.objects[i].name);
        }
    }

    #[test]
    fn march_boxes_with_nothing_above_the_water_stay_under_it() {
        let mut scene = harbor();
        scene.objects.retain(|o| o.bounds.max.y <= scene.water.height);
        assert!(!scene.objects.is_empty(), "the sea floor stays");
        let views = Views::new(&scene).expect("views");
        let constants = march_constants(&scene, &views);
        let h = views.water_height;
        for box_constants in constants.chunks(BOX_FLOATS) {
            assert_eq!(box_constants, [0.0, 0.0, 0.0, 0.0, h - 1.0]);
        }
        // So no ray from the water enters one.
        let inverse = crate::optics::safe_inverse_direction(glam::Vec3::new(0.3, 0.5, -0.8));
        let origin = glam::Vec3::new(0.0, h, 0.0);
        let (enter, exit) =
            crate::optics::standing_box_interval(origin, inverse, glam::Vec2::ZERO, glam::Vec2::ZERO, h - 1.0);
        assert!(enter > exit);
    }

    #[test]
    fn spare_march_boxes_repeat_the_first() {
        let mut scene = harbor();
        let keep = ["boat", "rock-1", "tower-left"];
        scene.objects.retain(|o| keep.contains(&o.name.as_str()));
        let views = Views::new(&scene).expect("views");
        let constants = march_constants(&scene, &views);
        let first = &constants[..BOX_FLOATS];
        assert_eq!(constants.chunks(BOX_FLOATS).filter(|c| *c != first).count(), 2, "three boxes, then copies");
        assert!(constants.chunks(BOX_FLOATS).skip(3).all(|c| c == first));
    }
}
