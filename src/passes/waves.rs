//! Section 4, step 4: the water's normal map, from a height map animated in
//! real time. Two compute dispatches per frame: the sum of sines into the
//! height map, then central differences into the normal map.

use ash::vk;

use crate::error::Result;
use crate::gpu::commands::{image_barrier, Label, Use};
use crate::gpu::descriptors::{self, Resource};
use crate::gpu::{pipeline, Gpu, Image, ImageDesc, Owned};
use crate::scene::{Water, MAX_WAVES};

/// Texels per side of the height and normal maps (one tile of water).
pub const WAVE_MAP_SIZE: u32 = 256;

/// Push constants of `waves_height.comp`.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct HeightPush {
    /// Per wave: kx, kz, amplitude, angular frequency.
    waves: [[f32; 4]; MAX_WAVES],
    /// x: tile size, y: time, z: wave count.
    params: [f32; 4],
}

/// GPU fields are declared in the order they are destroyed: dependents first.
/// Fields named `_x` are held only to be freed with the pass.
pub struct WavesPass {
    height_pipeline: Owned<vk::Pipeline>,
    normal_pipeline: Owned<vk::Pipeline>,
    height_layout: Owned<vk::PipelineLayout>,
    normal_layout: Owned<vk::PipelineLayout>,
    set: vk::DescriptorSet,
    _pool: Owned<vk::DescriptorPool>,
    _set_layout: Owned<vk::DescriptorSetLayout>,
    pub height_map: Image,
    pub normal_map: Image,
    height_push: HeightPush,
    texel_size: f32,
}

impl WavesPass {
    pub fn new(gpu: &Gpu, water: &Water) -> Result<WavesPass> {
        let extent = vk::Extent2D { width: WAVE_MAP_SIZE, height: WAVE_MAP_SIZE };
        let height_map = Image::new(
            gpu,
            &ImageDesc {
                name: "height map",
                extent,
                format: vk::Format::R32_SFLOAT,
                usage: vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC,
            },
        )?;
        let normal_map = Image::new(
            gpu,
            &ImageDesc {
                name: "normal map",
                extent,
                format: vk::Format::R16G16B16A16_SFLOAT,
                usage: vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_SRC,
            },
        )?;
        let stage = vk::ShaderStageFlags::COMPUTE;
        let bindings = [(0, vk::DescriptorType::STORAGE_IMAGE, stage), (1, vk::DescriptorType::STORAGE_IMAGE, stage)];
        let set_layout = descriptors::set_layout(gpu, "waves set layout", &bindings)?;
        let pool = descriptors::pool(gpu, "waves descriptor pool", 1, &bindings)?;
        let set = descriptors::allocate(gpu, *pool, *set_layout, "waves set")?;
        descriptors::write(
            gpu,
            set,
            &[(0, Resource::Storage(height_map.view)), (1, Resource::Storage(normal_map.view))],
        );
        let height_layout = pipeline::pipeline_layout(
            gpu,
            "height map layout",
            &[*set_layout],
            std::mem::size_of::<HeightPush>() as u32,
            stage,
        )?;
        let normal_layout = pipeline::pipeline_layout(gpu, "normal map layout", &[*set_layout], 16, stage)?;
        let height_pipeline =
            pipeline::compute_pipeline(gpu, "height map pipeline", "waves_height.comp", *height_layout)?;
        let normal_pipeline =
            pipeline::compute_pipeline(gpu, "normal map pipeline", "waves_normal.comp", *normal_layout)?;

        let mut height_push = HeightPush {
            waves: [[0.0; 4]; MAX_WAVES],
            params: [water.tile as f32, 0.0, water.waves.len() as f32, 0.0],
        };
        for (slot, wave) in height_push.waves.iter_mut().zip(&water.waves) {
            *slot = [
                wave.wave_vector.x as f32,
                wave.wave_vector.y as f32,
                wave.amplitude as f32,
                wave.angular_frequency as f32,
            ];
        }
        Ok(WavesPass {
            height_pipeline,
            normal_pipeline,
            height_layout,
            normal_layout,
            set,
            _pool: pool,
            _set_layout: set_layout,
            height_map,
            normal_map,
            height_push,
            texel_size: (water.tile / WAVE_MAP_SIZE as f64) as f32,
        })
    }

    /// Records the two dispatches, each inside its debug label (`waves:
    /// height map`, `waves: normal map`).
    pub fn record(&self, gpu: &Gpu, cmd: vk::CommandBuffer, time: f32) {
        let groups = WAVE_MAP_SIZE.div_ceil(8);
        let mut push = self.height_push;
        push.params[1] = time;
        let height = Label::begin(gpu, cmd, "waves: height map");
        // The height map: last frame's normal pass has read it.
        image_barrier(
            gpu,
            cmd,
            self.height_map.barrier(
                Use::new(
                    vk::ImageLayout::UNDEFINED,
                    vk::PipelineStageFlags::COMPUTE_SHADER | vk::PipelineStageFlags::TRANSFER,
                    vk::AccessFlags::empty(),
                ),
                Use::COMPUTE_WRITE,
            ),
        );
        pipeline::dispatch(
            gpu,
            cmd,
            *self.height_pipeline,
            *self.height_layout,
            self.set,
            bytemuck::bytes_of(&push),
            [groups, groups, 1],
        );
        image_barrier(gpu, cmd, self.height_map.barrier(Use::COMPUTE_WRITE, Use::COMPUTE_READ));
        drop(height);
        let _normal = Label::begin(gpu, cmd, "waves: normal map");
        // The normal map: last frame's water pass (and any readback) has read it.
        image_barrier(
            gpu,
            cmd,
            self.normal_map.barrier(
                Use::new(
                    vk::ImageLayout::UNDEFINED,
                    vk::PipelineStageFlags::FRAGMENT_SHADER | vk::PipelineStageFlags::TRANSFER,
                    vk::AccessFlags::empty(),
                ),
                Use::COMPUTE_WRITE,
            ),
        );
        let params = [self.texel_size, 0.0f32, 0.0, 0.0];
        pipeline::dispatch(
            gpu,
            cmd,
            *self.normal_pipeline,
            *self.normal_layout,
            self.set,
            bytemuck::bytes_of(&params),
            [groups, groups, 1],
        );
        image_barrier(gpu, cmd, self.normal_map.barrier(Use::COMPUTE_WRITE, Use::FRAGMENT_READ));
    }
}
