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
use crate::gpu::{image, Gpu, Image};
use crate::method::{Method, Shading};

/// The images the water shader samples.
pub struct WaterInputs<'a> {
    pub reflection_map: &'a Image,
    pub refraction_map: &'a Image,
    pub normal_map: &'a Image,
    pub fresnel_table: &'a Image,
}

pub struct WaterPass {
    layout: vk::PipelineLayout,
    set_layout: vk::DescriptorSetLayout,
    pool: vk::DescriptorPool,
    set: vk::DescriptorSet,
    clamp_sampler: vk::Sampler,
    repeat_sampler: vk::Sampler,
    nearest_sampler: vk::Sampler,
    pipelines: HashMap<(Method, bool), vk::Pipeline>,
    /// The benchmark's floor: the water drawn with a constant colour.
    floor: Option<vk::Pipeline>,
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
            pipeline::pipeline_layout(gpu, "water pipeline layout", &[shared.frame_layout, set_layout], 0, fragment)?;
        let pool = descriptors::pool(gpu, "water descriptor pool", 1)?;
        let set = descriptors::allocate(gpu, pool, set_layout, "water set")?;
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
                (0, Resource::Sampled(inputs.reflection_map.view, clamp_sampler, read)),
                (1, Resource::Sampled(inputs.refraction_map.view, clamp_sampler, read)),
                (2, Resource::Sampled(inputs.normal_map.view, repeat_sampler, read)),
                (3, Resource::Sampled(inputs.fresnel_table.view, clamp_sampler, read)),
                (4, Resource::Sampled(inputs.reflection_map.view, nearest_sampler, read)),
                (5, Resource::Sampled(inputs.refraction_map.view, nearest_sampler, read)),
            ],
        );
        let mut pass = WaterPass {
            layout,
            set_layout,
            pool,
            set,
            clamp_sampler,
            repeat_sampler,
            nearest_sampler,
            pipelines: HashMap::new(),
            floor: None,
        };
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
                        layout,
                        render_pass,
                        cull_mode: vk::CullModeFlags::NONE,
                        front_face: vk::FrontFace::COUNTER_CLOCKWISE,
                        depth_write: !analysis,
                        depth_compare: compare,
                    },
                );
                match pipeline {
                    Ok(p) => {
                        pass.pipelines.insert((method, analysis), p);
                    }
                    Err(e) => {
                        pass.destroy(gpu);
                        return Err(e);
                    }
                }
            }
        }
        if with_floor {
            let floor = pipeline::graphics_pipeline(
                gpu,
                &GraphicsPipelineDesc {
                    name: "water pipeline (floor)",
                    vertex_shader: "water.vert",
                    fragment_shader: shared::FLOOR_FRAGMENT_SHADER,
                    vertex_layout: VertexLayout::WaterGrid,
                    layout,
                    render_pass: main_pass,
                    cull_mode: vk::CullModeFlags::NONE,
                    front_face: vk::FrontFace::COUNTER_CLOCKWISE,
                    depth_write: true,
                    depth_compare: vk::CompareOp::GREATER,
                },
            );
            match floor {
                Ok(p) => pass.floor = Some(p),
                Err(e) => {
                    pass.destroy(gpu);
                    return Err(e);
                }
            }
        }
        Ok(pass)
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
            Shading::Lookup(method) => self.pipelines.get(&(method, analysis)).copied(),
            Shading::Floor => self.floor,
        };
        let Some(pipeline) = pipeline else { return };
        shared::bind(gpu, cmd, pipeline);
        shared.bind_frame(gpu, cmd, self.layout);
        // SAFETY: the water layout has the water set at set 1.
        unsafe {
            gpu.device.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::GRAPHICS, self.layout, 1, &[self.set], &[])
        };
        geometry.draw_water(gpu, cmd, chunks);
    }

    pub fn destroy(self, gpu: &Gpu) {
        // SAFETY: the GPU is idle.
        unsafe {
            for p in self.pipelines.into_values().chain(self.floor) {
                gpu.device.destroy_pipeline(p, None);
            }
            gpu.device.destroy_sampler(self.clamp_sampler, None);
            gpu.device.destroy_sampler(self.repeat_sampler, None);
            gpu.device.destroy_sampler(self.nearest_sampler, None);
            gpu.device.destroy_descriptor_pool(self.pool, None);
            gpu.device.destroy_pipeline_layout(self.layout, None);
            gpu.device.destroy_descriptor_set_layout(self.set_layout, None);
        }
    }
}
