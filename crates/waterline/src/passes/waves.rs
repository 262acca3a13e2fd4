//! Section 4, step 4: the water's normal map, from a height map animated in
//! real time. Two compute dispatches per frame: the sum of waves into the
//! height map (Gerstner waves, `lib/waves.glsl`: a sum of sines when the
//! water is not displaced), then central differences into the normal map and into level
//! 0 of the slope moments, whose mip chain the filtered waves read
//! (`WaveFilter`) and blits then make.

use ash::vk;

use crate::error::Result;
use crate::gpu::commands::{image_barrier, Label, Use};
use crate::gpu::descriptors::{self, Resource};
use crate::gpu::{mipmaps, pipeline, Gpu, Image, ImageDesc, Owned};
use crate::scene::{Water, MAX_WAVES};

/// Texels per side of the height and normal maps (one tile of water).
pub const WAVE_MAP_SIZE: u32 = 256;

/// Push constants of `waves_height.comp`.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct HeightPush {
    /// Per wave: kx, kz, amplitude, angular frequency.
    waves: [[f32; 4]; MAX_WAVES],
    /// x: tile size, y: time, z: wave count, w: choppiness.
    params: [f32; 4],
}

/// The waves as the shaders take them (the height map's push constants and
/// the frame's uniforms, for the displaced mesh): per wave kx, kz,
/// amplitude, angular frequency.
pub fn wave_constants(water: &Water) -> [[f32; 4]; MAX_WAVES] {
    let mut waves = [[0.0; 4]; MAX_WAVES];
    for (slot, wave) in waves.iter_mut().zip(&water.waves) {
        *slot = [
            wave.wave_vector.x as f32,
            wave.wave_vector.y as f32,
            wave.amplitude as f32,
            wave.angular_frequency as f32,
        ];
    }
    waves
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
    /// (dh/dx, dh/dz, (dh/dx)^2, (dh/dz)^2), with a full mip chain: each
    /// level the mean over its texel's footprint (LEAN mapping).
    pub slope_moments: Image,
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
                // (dx, height, dz): the water point's displacement, in f32
                // for the central differences of the normal map.
                format: vk::Format::R32G32B32A32_SFLOAT,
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
        // Half floats hold the moments to about 1e-3 of a squared slope; the
        // variance, their difference, is kept off negative values where it
        // is read (`wl_slope_variance`).
        let moments_desc = ImageDesc {
            name: "slope moments",
            extent,
            format: vk::Format::R16G16B16A16_SFLOAT,
            usage: vk::ImageUsageFlags::STORAGE
                | vk::ImageUsageFlags::SAMPLED
                | vk::ImageUsageFlags::TRANSFER_SRC
                | vk::ImageUsageFlags::TRANSFER_DST,
        };
        let slope_moments = Image::with_mips(gpu, &moments_desc, Image::full_chain(extent))?;
        let stage = vk::ShaderStageFlags::COMPUTE;
        let storage = vk::DescriptorType::STORAGE_IMAGE;
        let bindings = [(0, storage, stage), (1, storage, stage), (2, storage, stage)];
        let set_layout = descriptors::set_layout(gpu, "waves set layout", &bindings)?;
        let pool = descriptors::pool(gpu, "waves descriptor pool", 1, &bindings)?;
        let set = descriptors::allocate(gpu, *pool, *set_layout, "waves set")?;
        descriptors::write(
            gpu,
            set,
            &[
                (0, Resource::Storage(height_map.view)),
                (1, Resource::Storage(normal_map.view)),
                (2, Resource::Storage(slope_moments.level_zero_view)),
            ],
        );
        let height_layout = pipeline::pipeline_layout(
            gpu,
            "height map layout",
            &[*set_layout],
            std::mem::size_of::<HeightPush>() as u32,
            stage,
        )?;
        let normal_layout = pipeline::pipeline_layout(gpu, "normal map layout", &[*set_layout], 16, stage)?;
        let height_pipeline = pipeline::compute_pipeline(
            gpu,
            "height map pipeline",
            super::shared::shader("waves_height.comp")?,
            *height_layout,
        )?;
        let normal_pipeline = pipeline::compute_pipeline(
            gpu,
            "normal map pipeline",
            super::shared::shader("waves_normal.comp")?,
            *normal_layout,
        )?;

        let height_push = HeightPush {
            waves: wave_constants(water),
            params: [water.tile as f32, 0.0, water.waves.len() as f32, water.choppiness() as f32],
        };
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
            slope_moments,
            height_push,
            texel_size: (water.tile / WAVE_MAP_SIZE as f64) as f32,
        })
    }

    /// Records the two dispatches, each inside its debug label (`waves:
    /// height map`, `waves: normal map`), and, for a frame that filters the
    /// waves (`filtered`), the moments' mip chain (`waves: slope moments`).
    /// Without it, the moments are left for the fragment shader unfiltered
    /// (no unfiltered pipeline reads them), and the frame does the paper's
    /// work.
    pub fn record(&self, gpu: &Gpu, cmd: vk::CommandBuffer, time: f32, filtered: bool) {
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
        let normal = Label::begin(gpu, cmd, "waves: normal map");
        // The normal map and the moments (every level): last frame's water
        // pass (and any readback) has read them; their contents are remade.
        let read_last_frame = Use::new(
            vk::ImageLayout::UNDEFINED,
            vk::PipelineStageFlags::FRAGMENT_SHADER | vk::PipelineStageFlags::TRANSFER,
            vk::AccessFlags::empty(),
        );
        for image in [&self.normal_map, &self.slope_moments] {
            image_barrier(gpu, cmd, image.barrier(read_last_frame, Use::COMPUTE_WRITE));
        }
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
        drop(normal);
        if !filtered {
            image_barrier(gpu, cmd, self.slope_moments.barrier(Use::COMPUTE_WRITE, Use::FRAGMENT_READ));
            return;
        }
        let _moments = Label::begin(gpu, cmd, "waves: slope moments");
        // Levels 1.. were left in GENERAL by the barrier above, unread since.
        mipmaps::record_mip_chain(
            gpu,
            cmd,
            &self.slope_moments,
            Use::COMPUTE_WRITE,
            vk::PipelineStageFlags::COMPUTE_SHADER,
            Use::FRAGMENT_READ,
        );
    }
}
