//! The Fresnel lookup table: two channels (air-to-water reflectance,
//! water-to-air transmittance) indexed by cos(alpha) across and by the
//! slopes' standard deviation down (row 0: a still mirror, the paper's
//! table; the rows below averaged over the slopes of filtered waves), built
//! once on the GPU from the GLSL optics and left for the water pass to
//! sample.

use ash::vk;

use crate::error::Result;
use crate::gpu::commands::{image_barrier, submit_once, Label, Use};
use crate::gpu::descriptors::{self, Resource};
use crate::gpu::{pipeline, Gpu, Image, ImageDesc};

/// Entries of the table across; `crates/shaders/shaders-glsl/lib/fresnel_table.glsl` has the same constant.
pub const FRESNEL_TABLE_SIZE: u32 = 256;
/// Rows of the table, from sigma 0 to `FRESNEL_MAX_SIGMA`; `lib/fresnel_table.glsl`
/// has the same constants.
pub const FRESNEL_SLOPE_ROWS: u32 = 32;
/// The slopes' standard deviation of the last row: the table's reach.
/// Cox and Munk's sea at 14 m/s wind has about 0.25 per axis; the far
/// footprints of harbor's waves (mip level 8) about 0.12.
pub const FRESNEL_MAX_SIGMA: f32 = 0.5;

pub struct FresnelTable {
    pub image: Image,
}

impl FresnelTable {
    pub fn new(gpu: &Gpu, ior: f32) -> Result<FresnelTable> {
        let image = Image::new(
            gpu,
            &ImageDesc {
                name: "fresnel table",
                extent: vk::Extent2D { width: FRESNEL_TABLE_SIZE, height: FRESNEL_SLOPE_ROWS },
                format: vk::Format::R32G32B32A32_SFLOAT,
                usage: vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_SRC,
            },
        )?;
        // The objects that build the table are freed when this returns,
        // after `submit_once` has waited for the build.
        let stage = vk::ShaderStageFlags::COMPUTE;
        let set_layout =
            descriptors::set_layout(gpu, "fresnel set layout", &[(0, vk::DescriptorType::STORAGE_IMAGE, stage)])?;
        let pool =
            descriptors::pool(gpu, "fresnel descriptor pool", 1, &[(0, vk::DescriptorType::STORAGE_IMAGE, stage)])?;
        let set = descriptors::allocate(gpu, *pool, *set_layout, "fresnel set")?;
        descriptors::write(gpu, set, &[(0, Resource::Storage(image.view))]);
        let layout = pipeline::pipeline_layout(gpu, "fresnel layout", &[*set_layout], 16, stage)?;
        let pipeline =
            pipeline::compute_pipeline(gpu, "fresnel pipeline", super::shared::shader("fresnel.comp")?, *layout)?;
        submit_once(gpu, |cmd| {
            let _label = Label::begin(gpu, cmd, "fresnel table");
            image_barrier(gpu, cmd, image.barrier(Use::NOTHING, Use::COMPUTE_WRITE));
            let params = [ior, FRESNEL_MAX_SIGMA, 0.0, 0.0];
            let groups = [FRESNEL_TABLE_SIZE.div_ceil(64), FRESNEL_SLOPE_ROWS, 1];
            pipeline::dispatch(gpu, cmd, *pipeline, *layout, set, bytemuck::bytes_of(&params), groups);
            image_barrier(gpu, cmd, image.barrier(Use::COMPUTE_WRITE, Use::FRAGMENT_READ));
            Ok(())
        })?;
        Ok(FresnelTable { image })
    }
}
