//! The scene's geometry on the GPU: every mesh in one vertex and one index
//! buffer, the water grid, and each object's material (its texture, or a
//! white texel) as a descriptor set.

use std::collections::HashMap;
use std::sync::Arc;

use ash::vk;

use crate::error::Result;
use crate::gpu::descriptors::{self, Resource};
use crate::gpu::{image, Buffer, Gpu, Image, Owned};
use crate::scene::Scene;

/// Where one mesh sits in the shared buffers.
#[derive(Clone, Copy, Debug)]
pub struct MeshRange {
    pub first_index: u32,
    pub index_count: u32,
    pub vertex_offset: i32,
}

/// GPU fields are declared in the order they are destroyed: the material
/// sets' pool before what the sets refer to. Fields named `_x` are held only
/// to be freed with the geometry.
pub struct SceneGeometry {
    pub mesh_ranges: Vec<MeshRange>,
    /// Per object: which mesh, and its material set.
    pub object_meshes: Vec<usize>,
    pub material_sets: Vec<vk::DescriptorSet>,
    _pool: Owned<vk::DescriptorPool>,
    pub material_layout: Owned<vk::DescriptorSetLayout>,
    _textures: Vec<Image>,
    _sampler: Owned<vk::Sampler>,
    pub vertices: Buffer,
    pub indices: Buffer,
    pub water_vertices: Buffer,
    pub water_indices: Buffer,
    water_index_count: u32,
}

impl SceneGeometry {
    pub fn new(gpu: &Gpu, scene: &Scene) -> Result<SceneGeometry> {
        let mut vertices = Vec::new();
        let mut indices = Vec::new();
        let mut mesh_ranges = Vec::new();
        for mesh in &scene.meshes {
            mesh_ranges.push(MeshRange {
                first_index: indices.len() as u32,
                index_count: mesh.indices.len() as u32,
                vertex_offset: vertices.len() as i32,
            });
            vertices.extend_from_slice(&mesh.vertices);
            indices.extend_from_slice(&mesh.indices);
        }
        if vertices.is_empty() {
            // A scene of water alone still binds valid buffers.
            vertices.push(crate::scene::MeshVertex {
                position: [0.0; 3],
                normal: [0.0, 1.0, 0.0],
                texcoord: [0.0; 2],
                colour: [1.0; 3],
            });
            indices.extend_from_slice(&[0, 0, 0]);
        }
        let vertex_buffer = Buffer::with_data(
            gpu,
            "scene vertices",
            vk::BufferUsageFlags::VERTEX_BUFFER,
            bytemuck::cast_slice(&vertices),
        )?;
        let index_buffer = Buffer::with_data(
            gpu,
            "scene indices",
            vk::BufferUsageFlags::INDEX_BUFFER,
            bytemuck::cast_slice(&indices),
        )?;

        let (grid_vertices, grid_indices) = projected_grid(scene.water.grid);
        let water_vertices = Buffer::with_data(
            gpu,
            "water grid vertices",
            vk::BufferUsageFlags::VERTEX_BUFFER,
            bytemuck::cast_slice(&grid_vertices),
        )?;
        let water_indices = Buffer::with_data(
            gpu,
            "water grid indices",
            vk::BufferUsageFlags::INDEX_BUFFER,
            bytemuck::cast_slice(&grid_indices),
        )?;

        let sampler =
            image::create_sampler(gpu, "material sampler", vk::Filter::LINEAR, vk::SamplerAddressMode::REPEAT)?;
        let material_layout = descriptors::set_layout(
            gpu,
            "material set layout",
            &[(0, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, vk::ShaderStageFlags::FRAGMENT)],
        )?;
        let mut textures = vec![image::upload_rgba8(gpu, "white texel", 1, 1, &[255, 255, 255, 255])?];
        let pool = descriptors::pool(
            gpu,
            "material descriptor pool",
            scene.objects.len() as u32 + 1,
            &[(0, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, vk::ShaderStageFlags::FRAGMENT)],
        )?;
        let mut material_sets = Vec::new();
        // A texture several objects share (a model's parts, or one file named
        // twice) is uploaded once.
        let mut uploaded: HashMap<*const ::image::RgbaImage, vk::ImageView> = HashMap::new();
        for object in &scene.objects {
            let view = match &object.texture {
                Some(t) => match uploaded.get(&Arc::as_ptr(t)) {
                    Some(&view) => view,
                    None => {
                        textures.push(image::upload_rgba8(
                            gpu,
                            &format!("{} texture", object.name),
                            t.width(),
                            t.height(),
                            t.as_raw(),
                        )?);
                        let view = textures[textures.len() - 1].view;
                        uploaded.insert(Arc::as_ptr(t), view);
                        view
                    }
                },
                None => textures[0].view,
            };
            let set = descriptors::allocate(gpu, *pool, *material_layout, &format!("{} material", object.name))?;
            descriptors::write(
                gpu,
                set,
                &[(0, Resource::Sampled(view, *sampler, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL))],
            );
            material_sets.push(set);
        }
        Ok(SceneGeometry {
            mesh_ranges,
            object_meshes: scene.objects.iter().map(|o| o.mesh).collect(),
            material_sets,
            _pool: pool,
            material_layout,
            _textures: textures,
            _sampler: sampler,
            vertices: vertex_buffer,
            indices: index_buffer,
            water_vertices,
            water_indices,
            water_index_count: grid_indices.len() as u32,
        })
    }

    /// Records the draws of `objects` (indices into the scene's objects).
    pub fn draw_objects(
        &self,
        gpu: &Gpu,
        cmd: vk::CommandBuffer,
        layout: vk::PipelineLayout,
        frame: &super::FrameInputs,
        objects: &[usize],
    ) {
        // SAFETY: recording into a command buffer inside a render pass whose
        // pipeline uses `layout`.
        unsafe {
            gpu.device.cmd_bind_vertex_buffers(cmd, 0, &[self.vertices.buffer], &[0]);
            gpu.device.cmd_bind_index_buffer(cmd, self.indices.buffer, 0, vk::IndexType::UINT32);
            for &i in objects {
                let range = self.mesh_ranges[self.object_meshes[i]];
                gpu.device.cmd_bind_descriptor_sets(
                    cmd,
                    vk::PipelineBindPoint::GRAPHICS,
                    layout,
                    1,
                    &[self.material_sets[i]],
                    &[],
                );
                gpu.device.cmd_push_constants(
                    cmd,
                    layout,
                    vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
                    0,
                    bytemuck::bytes_of(&frame.pushes[i]),
                );
                gpu.device.cmd_draw_indexed(cmd, range.index_count, 1, range.first_index, range.vertex_offset, 0);
            }
        }
    }

    /// Triangles that `objects` draw.
    pub fn triangles(&self, objects: &[usize]) -> u64 {
        objects.iter().map(|&i| self.mesh_ranges[self.object_meshes[i]].index_count as u64 / 3).sum()
    }

    /// Records the draw of the water's projected grid.
    pub fn draw_water(&self, gpu: &Gpu, cmd: vk::CommandBuffer) {
        // SAFETY: recording inside a render pass with a water pipeline bound.
        unsafe {
            gpu.device.cmd_bind_vertex_buffers(cmd, 0, &[self.water_vertices.buffer], &[0]);
            gpu.device.cmd_bind_index_buffer(cmd, self.water_indices.buffer, 0, vk::IndexType::UINT32);
            gpu.device.cmd_draw_indexed(cmd, self.water_index_count, 1, 0, 0, 0);
        }
    }

    /// Triangles one draw of the water makes.
    pub fn water_triangles(&self) -> u64 {
        self.water_index_count as u64 / 3
    }
}

/// The water's projected grid (Johanson 2004): (grid+1)^2 vertices at
/// (u, v) in [0, 1]^2, two triangles per quad. The vertex shader spreads u
/// across the view and v from the bottom of the water in the view up to
/// the horizon, and puts each vertex where its eye ray meets the water:
/// the grid covers exactly the water the view shows, to the horizon, from
/// any camera, with triangles of about one size on screen.
pub fn projected_grid(grid: [u32; 2]) -> (Vec<[f32; 2]>, Vec<u32>) {
    let [nx, nv] = grid;
    let mut vertices = Vec::with_capacity(((nx + 1) * (nv + 1)) as usize);
    for j in 0..=nv {
        for i in 0..=nx {
            vertices.push([i as f32 / nx as f32, j as f32 / nv as f32]);
        }
    }
    let mut indices = Vec::with_capacity((nx * nv * 6) as usize);
    let row = nx + 1;
    for j in 0..nv {
        for i in 0..nx {
            let a = j * row + i;
            let (b, c, d) = (a + 1, a + row, a + row + 1);
            indices.extend_from_slice(&[a, c, b, b, c, d]);
        }
    }
    (vertices, indices)
}
