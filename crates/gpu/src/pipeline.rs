//! Shader modules, render passes, framebuffers and pipelines.

use std::ffi::CStr;

use ash::vk;

use super::{Gpu, Owned};
use crate::error::{Error, Result};

const ENTRY: &CStr = c"main";

/// A shader's SPIR-V and the name it is known by (in labels and errors).
#[derive(Clone, Copy, Debug)]
pub struct Shader<'a> {
    pub name: &'a str,
    pub spirv: &'a [u8],
}

/// A shader module from SPIR-V.
pub fn shader_module(gpu: &Gpu, shader: Shader) -> Result<Owned<vk::ShaderModule>> {
    let Shader { name, spirv } = shader;
    let words = ash::util::read_spv(&mut std::io::Cursor::new(spirv))
        .map_err(|e| Error::Unsupported(format!("shader '{name}' is not SPIR-V: {e}")))?;
    let info = vk::ShaderModuleCreateInfo::default().code(&words);
    // SAFETY: valid SPIR-V words produced by shaderc; the module is new.
    unsafe { Owned::create(gpu, name, "vkCreateShaderModule", |device| device.create_shader_module(&info, None)) }
}

/// One colour target and one depth target, cleared (or loaded) at the
/// start, with the layouts and external dependencies that make the pass
/// safe to follow and be followed by shader reads.
#[derive(Clone, Copy, Debug)]
pub struct RenderPassDesc<'a> {
    pub name: &'a str,
    pub color_format: vk::Format,
    pub color_final_layout: vk::ImageLayout,
    pub depth_format: vk::Format,
    /// Keep the depth contents for a later pass (the analysis pass reads the
    /// main pass's depth).
    pub load_depth: bool,
    pub store_depth: bool,
    /// Load the colour target, which what came before left in this layout,
    /// rather than clearing it (the water drawn over the opaque scene).
    pub load_colour: Option<vk::ImageLayout>,
}

pub fn render_pass(gpu: &Gpu, desc: &RenderPassDesc) -> Result<Owned<vk::RenderPass>> {
    let attachments = [
        vk::AttachmentDescription::default()
            .format(desc.color_format)
            .samples(vk::SampleCountFlags::TYPE_1)
            .load_op(if desc.load_colour.is_some() { vk::AttachmentLoadOp::LOAD } else { vk::AttachmentLoadOp::CLEAR })
            .store_op(vk::AttachmentStoreOp::STORE)
            .stencil_load_op(vk::AttachmentLoadOp::DONT_CARE)
            .stencil_store_op(vk::AttachmentStoreOp::DONT_CARE)
            .initial_layout(desc.load_colour.unwrap_or(vk::ImageLayout::UNDEFINED))
            .final_layout(desc.color_final_layout),
        vk::AttachmentDescription::default()
            .format(desc.depth_format)
            .samples(vk::SampleCountFlags::TYPE_1)
            .load_op(if desc.load_depth { vk::AttachmentLoadOp::LOAD } else { vk::AttachmentLoadOp::CLEAR })
            .store_op(if desc.store_depth { vk::AttachmentStoreOp::STORE } else { vk::AttachmentStoreOp::DONT_CARE })
            .stencil_load_op(vk::AttachmentLoadOp::DONT_CARE)
            .stencil_store_op(vk::AttachmentStoreOp::DONT_CARE)
            .initial_layout(if desc.load_depth {
                vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL
            } else {
                vk::ImageLayout::UNDEFINED
            })
            .final_layout(vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL),
    ];
    let color_ref = [vk::AttachmentReference { attachment: 0, layout: vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL }];
    let depth_ref =
        vk::AttachmentReference { attachment: 1, layout: vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL };
    let subpass = [vk::SubpassDescription::default()
        .pipeline_bind_point(vk::PipelineBindPoint::GRAPHICS)
        .color_attachments(&color_ref)
        .depth_stencil_attachment(&depth_ref)];
    let fragment_tests = vk::PipelineStageFlags::EARLY_FRAGMENT_TESTS | vk::PipelineStageFlags::LATE_FRAGMENT_TESTS;
    let dependencies = [
        // Earlier reads of these targets (last frame's water pass, a readback
        // copy) and earlier depth use finish before this pass writes them.
        vk::SubpassDependency::default()
            .src_subpass(vk::SUBPASS_EXTERNAL)
            .dst_subpass(0)
            .src_stage_mask(
                vk::PipelineStageFlags::FRAGMENT_SHADER
                    | vk::PipelineStageFlags::TRANSFER
                    | vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT
                    | fragment_tests,
            )
            .src_access_mask(vk::AccessFlags::COLOR_ATTACHMENT_WRITE | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE)
            .dst_stage_mask(vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT | fragment_tests)
            .dst_access_mask(
                vk::AccessFlags::COLOR_ATTACHMENT_WRITE
                    | vk::AccessFlags::COLOR_ATTACHMENT_READ
                    | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_READ
                    | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE,
            ),
        // This pass's writes are visible to later fragment-shader reads,
        // later depth tests and readback copies.
        vk::SubpassDependency::default()
            .src_subpass(0)
            .dst_subpass(vk::SUBPASS_EXTERNAL)
            .src_stage_mask(vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT | fragment_tests)
            .src_access_mask(vk::AccessFlags::COLOR_ATTACHMENT_WRITE | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE)
            .dst_stage_mask(vk::PipelineStageFlags::FRAGMENT_SHADER | vk::PipelineStageFlags::TRANSFER | fragment_tests)
            .dst_access_mask(
                vk::AccessFlags::SHADER_READ
                    | vk::AccessFlags::TRANSFER_READ
                    | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_READ
                    | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE,
            ),
    ];
    let info =
        vk::RenderPassCreateInfo::default().attachments(&attachments).subpasses(&subpass).dependencies(&dependencies);
    // SAFETY: valid create info; the render pass is new.
    unsafe { Owned::create(gpu, desc.name, "vkCreateRenderPass", |device| device.create_render_pass(&info, None)) }
}

pub fn framebuffer(
    gpu: &Gpu,
    name: &str,
    pass: vk::RenderPass,
    views: &[vk::ImageView],
    extent: vk::Extent2D,
) -> Result<Owned<vk::Framebuffer>> {
    let info = vk::FramebufferCreateInfo::default()
        .render_pass(pass)
        .attachments(views)
        .width(extent.width)
        .height(extent.height)
        .layers(1);
    // SAFETY: the views match the pass's attachments; the framebuffer is new.
    unsafe { Owned::create(gpu, name, "vkCreateFramebuffer", |device| device.create_framebuffer(&info, None)) }
}

pub fn pipeline_layout(
    gpu: &Gpu,
    name: &str,
    set_layouts: &[vk::DescriptorSetLayout],
    push_constant_bytes: u32,
    push_stages: vk::ShaderStageFlags,
) -> Result<Owned<vk::PipelineLayout>> {
    let ranges = [vk::PushConstantRange { stage_flags: push_stages, offset: 0, size: push_constant_bytes }];
    let mut info = vk::PipelineLayoutCreateInfo::default().set_layouts(set_layouts);
    if push_constant_bytes > 0 {
        info = info.push_constant_ranges(&ranges);
    }
    // SAFETY: valid create info; the layout is new.
    unsafe { Owned::create(gpu, name, "vkCreatePipelineLayout", |device| device.create_pipeline_layout(&info, None)) }
}

/// The vertex formats of waterline's meshes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VertexLayout {
    /// No vertex buffer (full-screen triangle).
    None,
    /// The water grid: a `vec2` position in the water plane.
    WaterGrid,
    /// Scene meshes: position, normal, texture coordinate.
    Mesh,
}

#[derive(Clone, Copy, Debug)]
pub struct GraphicsPipelineDesc<'a> {
    pub name: &'a str,
    pub vertex_shader: Shader<'a>,
    pub fragment_shader: Shader<'a>,
    pub vertex_layout: VertexLayout,
    pub layout: vk::PipelineLayout,
    pub render_pass: vk::RenderPass,
    pub cull_mode: vk::CullModeFlags,
    pub front_face: vk::FrontFace,
    pub depth_write: bool,
    pub depth_compare: vk::CompareOp,
    /// The fragment shader's float specialization constants, constant_id 0,
    /// 1, ... in order (empty: none).
    pub fragment_constants: &'a [f32],
    /// Whether the colour is added to what the target holds (ONE, ONE)
    /// rather than replacing it, over a surface drawn before (its depth
    /// biased a little towards the eye).
    pub additive: bool,
}

/// A graphics pipeline; its shader modules are freed once it is made.
pub fn graphics_pipeline(gpu: &Gpu, desc: &GraphicsPipelineDesc) -> Result<Owned<vk::Pipeline>> {
    let vertex = shader_module(gpu, desc.vertex_shader)?;
    let fragment = shader_module(gpu, desc.fragment_shader)?;
    let entries = float_constant_entries(desc.fragment_constants);
    let specialization =
        vk::SpecializationInfo::default().map_entries(&entries).data(bytemuck::cast_slice(desc.fragment_constants));
    let mut fragment_stage = vk::PipelineShaderStageCreateInfo::default()
        .stage(vk::ShaderStageFlags::FRAGMENT)
        .module(*fragment)
        .name(ENTRY);
    if !entries.is_empty() {
        fragment_stage = fragment_stage.specialization_info(&specialization);
    }
    let stages = [
        vk::PipelineShaderStageCreateInfo::default().stage(vk::ShaderStageFlags::VERTEX).module(*vertex).name(ENTRY),
        fragment_stage,
    ];
    let (bindings, attributes): (Vec<_>, Vec<_>) = match desc.vertex_layout {
        VertexLayout::None => (vec![], vec![]),
        VertexLayout::WaterGrid => (
            vec![vk::VertexInputBindingDescription { binding: 0, stride: 8, input_rate: vk::VertexInputRate::VERTEX }],
            vec![vk::VertexInputAttributeDescription {
                location: 0,
                binding: 0,
                format: vk::Format::R32G32_SFLOAT,
                offset: 0,
            }],
        ),
        VertexLayout::Mesh => (
            vec![vk::VertexInputBindingDescription { binding: 0, stride: 44, input_rate: vk::VertexInputRate::VERTEX }],
            vec![
                vk::VertexInputAttributeDescription {
                    location: 0,
                    binding: 0,
                    format: vk::Format::R32G32B32_SFLOAT,
                    offset: 0,
                },
                vk::VertexInputAttributeDescription {
                    location: 1,
                    binding: 0,
                    format: vk::Format::R32G32B32_SFLOAT,
                    offset: 12,
                },
                vk::VertexInputAttributeDescription {
                    location: 2,
                    binding: 0,
                    format: vk::Format::R32G32_SFLOAT,
                    offset: 24,
                },
                vk::VertexInputAttributeDescription {
                    location: 3,
                    binding: 0,
                    format: vk::Format::R32G32B32_SFLOAT,
                    offset: 32,
                },
            ],
        ),
    };
    let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
        .vertex_binding_descriptions(&bindings)
        .vertex_attribute_descriptions(&attributes);
    let input_assembly =
        vk::PipelineInputAssemblyStateCreateInfo::default().topology(vk::PrimitiveTopology::TRIANGLE_LIST);
    let viewport = vk::PipelineViewportStateCreateInfo::default().viewport_count(1).scissor_count(1);
    let mut rasterization = vk::PipelineRasterizationStateCreateInfo::default()
        .polygon_mode(vk::PolygonMode::FILL)
        .cull_mode(desc.cull_mode)
        .front_face(desc.front_face)
        .line_width(1.0);
    if desc.additive {
        // What is added lies on a surface drawn before it (a decal): moved
        // towards the eye (reverse Z: up) by a few of depth's least units,
        // so that it passes at that surface's depth however the two
        // pipelines round their positions.
        rasterization = rasterization.depth_bias_enable(true).depth_bias_constant_factor(16.0);
    }
    let multisample =
        vk::PipelineMultisampleStateCreateInfo::default().rasterization_samples(vk::SampleCountFlags::TYPE_1);
    let depth = vk::PipelineDepthStencilStateCreateInfo::default()
        .depth_test_enable(true)
        .depth_write_enable(desc.depth_write)
        .depth_compare_op(desc.depth_compare);
    let mut attachment =
        vk::PipelineColorBlendAttachmentState::default().color_write_mask(vk::ColorComponentFlags::RGBA);
    if desc.additive {
        attachment = attachment
            .blend_enable(true)
            .src_color_blend_factor(vk::BlendFactor::ONE)
            .dst_color_blend_factor(vk::BlendFactor::ONE)
            .color_blend_op(vk::BlendOp::ADD)
            .src_alpha_blend_factor(vk::BlendFactor::ZERO)
            .dst_alpha_blend_factor(vk::BlendFactor::ONE)
            .alpha_blend_op(vk::BlendOp::ADD);
    }
    let blend_attachments = [attachment];
    let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&blend_attachments);
    let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
    let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
    let info = vk::GraphicsPipelineCreateInfo::default()
        .stages(&stages)
        .vertex_input_state(&vertex_input)
        .input_assembly_state(&input_assembly)
        .viewport_state(&viewport)
        .rasterization_state(&rasterization)
        .multisample_state(&multisample)
        .depth_stencil_state(&depth)
        .color_blend_state(&blend)
        .dynamic_state(&dynamic)
        .layout(desc.layout)
        .render_pass(desc.render_pass)
        .subpass(0);
    // SAFETY: every referenced object is alive for the call; one create
    // info makes one new pipeline (none when it fails).
    unsafe {
        Owned::create(gpu, desc.name, "vkCreateGraphicsPipelines", |device| {
            device.create_graphics_pipelines(gpu.pipeline_cache, &[info], None).map(|p| p[0]).map_err(|(_, e)| e)
        })
    }
}

/// One map entry per float of `constants`: constant_id i at byte 4 i.
fn float_constant_entries(constants: &[f32]) -> Vec<vk::SpecializationMapEntry> {
    let size = std::mem::size_of::<f32>();
    (0..constants.len())
        .map(|i| vk::SpecializationMapEntry { constant_id: i as u32, offset: (i * size) as u32, size })
        .collect()
}

pub fn compute_pipeline(
    gpu: &Gpu,
    name: &str,
    shader: Shader,
    layout: vk::PipelineLayout,
) -> Result<Owned<vk::Pipeline>> {
    compute_pipeline_with(gpu, name, shader, layout, &[])
}

/// A compute pipeline whose float specialization constants 0, 1, ... are
/// `constants`.
pub fn compute_pipeline_with(
    gpu: &Gpu,
    name: &str,
    shader: Shader,
    layout: vk::PipelineLayout,
    constants: &[f32],
) -> Result<Owned<vk::Pipeline>> {
    let module = shader_module(gpu, shader)?;
    let entries = float_constant_entries(constants);
    let specialization = vk::SpecializationInfo::default().map_entries(&entries).data(bytemuck::cast_slice(constants));
    let mut stage =
        vk::PipelineShaderStageCreateInfo::default().stage(vk::ShaderStageFlags::COMPUTE).module(*module).name(ENTRY);
    if !entries.is_empty() {
        stage = stage.specialization_info(&specialization);
    }
    let info = vk::ComputePipelineCreateInfo::default().stage(stage).layout(layout);
    // SAFETY: the module and layout are alive for the call; one create info
    // makes one new pipeline (none when it fails).
    unsafe {
        Owned::create(gpu, name, "vkCreateComputePipelines", |device| {
            device.create_compute_pipelines(gpu.pipeline_cache, &[info], None).map(|p| p[0]).map_err(|(_, e)| e)
        })
    }
}

/// Sets a viewport and scissor covering `extent`.
pub fn set_viewport(gpu: &Gpu, cmd: vk::CommandBuffer, extent: vk::Extent2D) {
    let viewport = vk::Viewport {
        x: 0.0,
        y: 0.0,
        width: extent.width as f32,
        height: extent.height as f32,
        min_depth: 0.0,
        max_depth: 1.0,
    };
    let scissor = vk::Rect2D { offset: vk::Offset2D { x: 0, y: 0 }, extent };
    // SAFETY: recording into a command buffer of this device.
    unsafe {
        gpu.device.cmd_set_viewport(cmd, 0, &[viewport]);
        gpu.device.cmd_set_scissor(cmd, 0, &[scissor]);
    }
}

/// Records one compute dispatch: binds `pipeline` and `set` (set 0 of
/// `layout`), pushes `push` and dispatches `groups` workgroups.
pub fn dispatch(
    gpu: &Gpu,
    cmd: vk::CommandBuffer,
    pipeline: vk::Pipeline,
    layout: vk::PipelineLayout,
    set: vk::DescriptorSet,
    push: &[u8],
    groups: [u32; 3],
) {
    // SAFETY: recording outside a render pass; the set and push constants
    // match the layout the pipeline was built with.
    unsafe {
        gpu.device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::COMPUTE, pipeline);
        gpu.device.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::COMPUTE, layout, 0, &[set], &[]);
        gpu.device.cmd_push_constants(cmd, layout, vk::ShaderStageFlags::COMPUTE, 0, push);
        gpu.device.cmd_dispatch(cmd, groups[0], groups[1], groups[2]);
    }
}
