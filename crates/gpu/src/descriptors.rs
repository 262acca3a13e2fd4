//! Descriptor set layouts, one pool, and the writes that fill sets.

use ash::vk;

use super::{Gpu, Owned};
use crate::error::{Result, VkResultExt};

/// `(binding, type, stages)` for each binding of a set layout.
pub type Binding = (u32, vk::DescriptorType, vk::ShaderStageFlags);

pub fn set_layout(gpu: &Gpu, name: &str, bindings: &[Binding]) -> Result<Owned<vk::DescriptorSetLayout>> {
    let bindings: Vec<_> = bindings
        .iter()
        .map(|&(binding, ty, stages)| {
            vk::DescriptorSetLayoutBinding::default()
                .binding(binding)
                .descriptor_type(ty)
                .descriptor_count(1)
                .stage_flags(stages)
        })
        .collect();
    let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&bindings);
    // SAFETY: valid create info; the layout is new.
    unsafe {
        Owned::create(gpu, name, "vkCreateDescriptorSetLayout", |device| {
            device.create_descriptor_set_layout(&info, None)
        })
    }
}

/// A pool for `max_sets` sets of the layout made from `bindings`; they are
/// freed with it. It holds exactly as many descriptors of each type as
/// those sets need.
pub fn pool(gpu: &Gpu, name: &str, max_sets: u32, bindings: &[Binding]) -> Result<Owned<vk::DescriptorPool>> {
    let max_sets = max_sets.max(1);
    let mut sizes: Vec<vk::DescriptorPoolSize> = Vec::new();
    for &(_, ty, _) in bindings {
        match sizes.iter_mut().find(|s| s.ty == ty) {
            Some(size) => size.descriptor_count += max_sets,
            None => sizes.push(vk::DescriptorPoolSize { ty, descriptor_count: max_sets }),
        }
    }
    let info = vk::DescriptorPoolCreateInfo::default().max_sets(max_sets).pool_sizes(&sizes);
    // SAFETY: valid create info; the pool is new.
    unsafe { Owned::create(gpu, name, "vkCreateDescriptorPool", |device| device.create_descriptor_pool(&info, None)) }
}

/// A set from `pool`, valid (and freed) with it: keep the pool at least as
/// long as the set is used.
pub fn allocate(
    gpu: &Gpu,
    pool: vk::DescriptorPool,
    layout: vk::DescriptorSetLayout,
    name: &str,
) -> Result<vk::DescriptorSet> {
    let layouts = [layout];
    let info = vk::DescriptorSetAllocateInfo::default().descriptor_pool(pool).set_layouts(&layouts);
    gpu.creating("descriptor set", name)?;
    // SAFETY: the pool has room (sized by the caller).
    let set = unsafe { gpu.device.allocate_descriptor_sets(&info) }.vk("vkAllocateDescriptorSets")?[0];
    gpu.set_name(set, name);
    Ok(set)
}

/// One resource to write into a set.
pub enum Resource {
    Uniform(vk::Buffer),
    Sampled(vk::ImageView, vk::Sampler, vk::ImageLayout),
    Storage(vk::ImageView),
}

pub fn write(gpu: &Gpu, set: vk::DescriptorSet, resources: &[(u32, Resource)]) {
    let buffer_infos: Vec<_> = resources
        .iter()
        .map(|(_, r)| match r {
            Resource::Uniform(buffer) => {
                [vk::DescriptorBufferInfo { buffer: *buffer, offset: 0, range: vk::WHOLE_SIZE }]
            }
            _ => [vk::DescriptorBufferInfo::default()],
        })
        .collect();
    let image_infos: Vec<_> = resources
        .iter()
        .map(|(_, r)| match r {
            Resource::Sampled(view, sampler, layout) => {
                [vk::DescriptorImageInfo { sampler: *sampler, image_view: *view, image_layout: *layout }]
            }
            Resource::Storage(view) => [vk::DescriptorImageInfo {
                sampler: vk::Sampler::null(),
                image_view: *view,
                image_layout: vk::ImageLayout::GENERAL,
            }],
            Resource::Uniform(_) => [vk::DescriptorImageInfo::default()],
        })
        .collect();
    let writes: Vec<_> = resources
        .iter()
        .enumerate()
        .map(|(i, (binding, r))| {
            let w = vk::WriteDescriptorSet::default().dst_set(set).dst_binding(*binding);
            match r {
                Resource::Uniform(_) => {
                    w.descriptor_type(vk::DescriptorType::UNIFORM_BUFFER).buffer_info(&buffer_infos[i])
                }
                Resource::Sampled(..) => {
                    w.descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER).image_info(&image_infos[i])
                }
                Resource::Storage(_) => {
                    w.descriptor_type(vk::DescriptorType::STORAGE_IMAGE).image_info(&image_infos[i])
                }
            }
        })
        .collect();
    // SAFETY: the sets and resources belong to this device.
    unsafe { gpu.device.update_descriptor_sets(&writes, &[]) };
}
