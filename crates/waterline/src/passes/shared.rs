//! GPU objects the passes share: the per-frame uniform buffer with its
//! descriptor set (set 0 of every pipeline) and the pipeline layouts.

use ash::vk;
use gpu_allocator::MemoryLocation;

use super::frame::{DrawPush, FrameInputs, FrameUniforms, ScenePass};
use super::geometry::SceneGeometry;
use crate::error::Error;
use crate::error::Result;
use crate::gpu::descriptors::{self, Resource};
use crate::gpu::pipeline::Shader;
use crate::gpu::{pipeline, Buffer, BufferDesc, Gpu, Owned};

/// How many frames may be in flight at once. Each has its own uniform
/// buffer and descriptor set here, and its own command buffer, fence and
/// timestamps in the renderer; the targets are shared, and the barriers at
/// the start of each pass order a frame after the one before.
pub const FRAMES_IN_FLIGHT: usize = 2;

/// Fields are declared in the order they are destroyed: dependents first.
/// `_pool` is held only to be freed with them.
pub struct SharedResources {
    /// Scene draws: set 0 frame, set 1 material, push constants `DrawPush`.
    pub scene_layout: Owned<vk::PipelineLayout>,
    /// The sky: set 0 only.
    pub sky_layout: Owned<vk::PipelineLayout>,
    /// One set per frame in flight, each over that frame's uniform buffer.
    frame_sets: Vec<vk::DescriptorSet>,
    /// The frame in flight that is being recorded (`select`).
    slot: usize,
    _pool: Owned<vk::DescriptorPool>,
    pub frame_layout: Owned<vk::DescriptorSetLayout>,
    uniforms: Vec<Buffer>,
}

impl SharedResources {
    pub fn new(gpu: &Gpu, material_layout: vk::DescriptorSetLayout) -> Result<SharedResources> {
        let all_graphics = vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT;
        let bindings = [(0, vk::DescriptorType::UNIFORM_BUFFER, all_graphics)];
        let frame_layout = descriptors::set_layout(gpu, "frame set layout", &bindings)?;
        let pool = descriptors::pool(gpu, "frame descriptor pool", FRAMES_IN_FLIGHT as u32, &bindings)?;
        let mut uniforms = Vec::new();
        let mut frame_sets = Vec::new();
        for slot in 0..FRAMES_IN_FLIGHT {
            let buffer = Buffer::new(
                gpu,
                &BufferDesc {
                    name: &format!("frame {slot} uniforms"),
                    size: std::mem::size_of::<FrameUniforms>() as u64,
                    usage: vk::BufferUsageFlags::UNIFORM_BUFFER,
                    location: MemoryLocation::CpuToGpu,
                },
            )?;
            let set = descriptors::allocate(gpu, *pool, *frame_layout, &format!("frame {slot} set"))?;
            descriptors::write(gpu, set, &[(0, Resource::Uniform(buffer.buffer))]);
            uniforms.push(buffer);
            frame_sets.push(set);
        }
        let scene_layout = pipeline::pipeline_layout(
            gpu,
            "scene pipeline layout",
            &[*frame_layout, material_layout],
            std::mem::size_of::<DrawPush>() as u32,
            all_graphics,
        )?;
        let sky_layout = pipeline::pipeline_layout(gpu, "sky pipeline layout", &[*frame_layout], 0, all_graphics)?;
        Ok(SharedResources { scene_layout, sky_layout, frame_sets, slot: 0, _pool: pool, frame_layout, uniforms })
    }

    /// Makes `slot` the frame in flight that the next writes and binds use.
    /// The caller has waited for that slot's last frame.
    pub fn select(&mut self, slot: usize) {
        self.slot = slot % FRAMES_IN_FLIGHT;
    }

    pub fn write_uniforms(&mut self, uniforms: &FrameUniforms) -> Result<()> {
        Ok(self.uniforms[self.slot].write(0, bytemuck::bytes_of(uniforms))?)
    }

    pub fn bind_frame(&self, gpu: &Gpu, cmd: vk::CommandBuffer, layout: vk::PipelineLayout) {
        let set = self.frame_sets[self.slot];
        // SAFETY: `layout` has the frame set layout at set 0.
        unsafe { gpu.device.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::GRAPHICS, layout, 0, &[set], &[]) };
    }
}

/// Binds a graphics pipeline.
pub fn bind(gpu: &Gpu, cmd: vk::CommandBuffer, pipeline: vk::Pipeline) {
    // SAFETY: recording inside a compatible render pass.
    unsafe { gpu.device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline) };
}

/// Draws the full-screen sky triangle.
pub fn draw_fullscreen(gpu: &Gpu, cmd: vk::CommandBuffer) {
    // SAFETY: a pipeline with no vertex input is bound.
    unsafe { gpu.device.cmd_draw(cmd, 3, 1, 0, 0) };
}

/// A pass's pipeline and, when the benchmark asks for it, the same pipeline
/// with the constant-output fragment shader of the floor measurement.
pub struct Pipelines {
    shaded: Owned<vk::Pipeline>,
    floor: Option<Owned<vk::Pipeline>>,
}

impl Pipelines {
    pub fn new(gpu: &Gpu, desc: &pipeline::GraphicsPipelineDesc, with_floor: bool) -> Result<Pipelines> {
        let shaded = pipeline::graphics_pipeline(gpu, desc)?;
        let floor = if with_floor {
            let name = format!("{} (floor)", desc.name);
            // The floor's fragment shader has no specialization constants.
            let floor_desc = pipeline::GraphicsPipelineDesc {
                name: &name,
                fragment_shader: shader(FLOOR_FRAGMENT_SHADER)?,
                fragment_constants: &[],
                additive: false,
                ..*desc
            };
            Some(pipeline::graphics_pipeline(gpu, &floor_desc)?)
        } else {
            None
        };
        Ok(Pipelines { shaded, floor })
    }

    /// The floor pipeline when `floor` is asked for and was built, else the shaded one.
    pub fn get(&self, floor: bool) -> vk::Pipeline {
        match (floor, &self.floor) {
            (true, Some(p)) => **p,
            _ => *self.shaded,
        }
    }
}

/// The description of a pipeline that draws the scene's meshes into
/// `render_pass`: back faces culled, depth tested (greater, reverse Z) and
/// written. The main view's objects and the two maps differ only in their
/// shaders and, mirrored, in their winding.
pub fn scene_pipeline<'a>(
    name: &'a str,
    (vertex, fragment): (&str, &str),
    shared: &SharedResources,
    render_pass: vk::RenderPass,
    front_face: vk::FrontFace,
) -> Result<pipeline::GraphicsPipelineDesc<'a>> {
    Ok(pipeline::GraphicsPipelineDesc {
        name,
        vertex_shader: shader(vertex)?,
        fragment_shader: shader(fragment)?,
        vertex_layout: pipeline::VertexLayout::Mesh,
        layout: *shared.scene_layout,
        render_pass,
        cull_mode: vk::CullModeFlags::BACK,
        front_face,
        depth_write: true,
        depth_compare: vk::CompareOp::GREATER,
        fragment_constants: &[],
        additive: false,
    })
}

/// The description of a pipeline that draws the sky's full-screen triangle
/// into `render_pass`, at the far plane (depth 0 with reverse Z): only where
/// the depth is still clear, writing none. The main view's sky and the
/// reflection map's differ only in their shaders.
pub fn sky_pipeline<'a>(
    name: &'a str,
    (vertex, fragment): (&str, &str),
    shared: &SharedResources,
    render_pass: vk::RenderPass,
) -> Result<pipeline::GraphicsPipelineDesc<'a>> {
    Ok(pipeline::GraphicsPipelineDesc {
        name,
        vertex_shader: shader(vertex)?,
        fragment_shader: shader(fragment)?,
        vertex_layout: pipeline::VertexLayout::None,
        layout: *shared.sky_layout,
        render_pass,
        cull_mode: vk::CullModeFlags::NONE,
        front_face: vk::FrontFace::COUNTER_CLOCKWISE,
        depth_write: false,
        depth_compare: vk::CompareOp::GREATER_OR_EQUAL,
        fragment_constants: &[],
        additive: false,
    })
}

/// Draws the sky's full-screen triangle with `pipeline` (`sky_pipeline`'s).
pub fn draw_sky(gpu: &Gpu, cmd: vk::CommandBuffer, pipeline: vk::Pipeline, shared: &SharedResources) {
    bind(gpu, cmd, pipeline);
    shared.bind_frame(gpu, cmd, *shared.sky_layout);
    draw_fullscreen(gpu, cmd);
}

/// Draws the objects `frame` puts in `pass` with `pipeline`, inside the
/// pass's render pass; nothing where it puts none.
pub fn draw_scene(
    gpu: &Gpu,
    cmd: vk::CommandBuffer,
    pipeline: vk::Pipeline,
    pass: ScenePass,
    frame: &FrameInputs,
    shared: &SharedResources,
    geometry: &SceneGeometry,
) {
    let draws = frame.draws(pass);
    if draws.is_empty() {
        return;
    }
    bind(gpu, cmd, pipeline);
    shared.bind_frame(gpu, cmd, *shared.scene_layout);
    geometry.draw_objects(gpu, cmd, *shared.scene_layout, frame, draws);
}

/// The fragment shader of the benchmark's floor: a constant colour.
pub const FLOOR_FRAGMENT_SHADER: &str = "scene_floor.frag";

/// The compiled module `name`, as the Vulkan layer takes it.
pub fn shader(name: &str) -> Result<Shader<'static>> {
    let module = crate::shaders::module(name)
        .ok_or_else(|| Error::Unsupported(format!("no compiled shader named '{name}' (crates/shaders/build.rs)")))?;
    Ok(Shader { name: module.name, spirv: module.spirv })
}
