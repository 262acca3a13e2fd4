//! The scene's geometry on the GPU: every mesh in one vertex and one index
//! buffer, the water grid, and each object's material (its texture, or a
//! white texel) as a descriptor set.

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
    /// Pieces of the water grid, culled against the view each frame.
    pub water_chunks: Vec<WaterChunk>,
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
            vertices.push(crate::scene::MeshVertex { position: [0.0; 3], normal: [0.0, 1.0, 0.0], texcoord: [0.0; 2] });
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

        let (grid_vertices, grid_indices, water_chunks) = water_grid(scene);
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
        for object in &scene.objects {
            let view = match &object.texture {
                Some(t) => {
                    textures.push(image::upload_rgba8(
                        gpu,
                        &format!("{} texture", object.name),
                        t.width(),
                        t.height(),
                        t.as_raw(),
                    )?);
                    textures[textures.len() - 1].view
                }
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
            water_chunks,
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

    /// Records the draws of the water chunks `chunks` (ascending), merging
    /// neighbouring ranges into one draw.
    pub fn draw_water(&self, gpu: &Gpu, cmd: vk::CommandBuffer, chunks: &[usize]) {
        // SAFETY: recording inside a render pass with a water pipeline bound.
        unsafe {
            gpu.device.cmd_bind_vertex_buffers(cmd, 0, &[self.water_vertices.buffer], &[0]);
            gpu.device.cmd_bind_index_buffer(cmd, self.water_indices.buffer, 0, vk::IndexType::UINT32);
            let mut pending: Option<(u32, u32)> = None;
            for &c in chunks {
                let chunk = &self.water_chunks[c];
                pending = match pending {
                    Some((first, count)) if first + count == chunk.first_index => {
                        Some((first, count + chunk.index_count))
                    }
                    Some((first, count)) => {
                        gpu.device.cmd_draw_indexed(cmd, count, 1, first, 0, 0);
                        Some((chunk.first_index, chunk.index_count))
                    }
                    None => Some((chunk.first_index, chunk.index_count)),
                };
            }
            if let Some((first, count)) = pending {
                gpu.device.cmd_draw_indexed(cmd, count, 1, first, 0, 0);
            }
        }
    }

    /// Triangles that the water chunks `chunks` draw.
    pub fn water_triangles(&self, chunks: &[usize]) -> u64 {
        chunks.iter().map(|&c| self.water_chunks[c].index_count as u64 / 3).sum()
    }
}

/// Quads per side of a water chunk, the unit of the water's view culling.
const WATER_CHUNK_QUADS: u32 = 16;

/// A piece of the water grid: its index range and world-space bounds.
#[derive(Clone, Copy, Debug)]
pub struct WaterChunk {
    pub first_index: u32,
    pub index_count: u32,
    pub bounds: crate::scene::Bounds,
}

/// The water grid: (grid+1)^2 vertices at x, z relative to the water's
/// centre, two counter-clockwise triangles (seen from above) per quad, the
/// indices ordered chunk by chunk so that each chunk is one draw range.
fn water_grid(scene: &Scene) -> (Vec<[f32; 2]>, Vec<u32>, Vec<WaterChunk>) {
    let water = &scene.water;
    let [nx, nz] = water.grid;
    let extent = water.extent;
    let position = |i: u32, j: u32| {
        glam::DVec2::new((i as f64 / nx as f64 - 0.5) * extent.x, (j as f64 / nz as f64 - 0.5) * extent.y)
    };
    let mut vertices = Vec::with_capacity(((nx + 1) * (nz + 1)) as usize);
    for j in 0..=nz {
        for i in 0..=nx {
            let p = position(i, j);
            vertices.push([p.x as f32, p.y as f32]);
        }
    }
    let mut indices = Vec::with_capacity((nx * nz * 6) as usize);
    let mut chunks = Vec::new();
    let row = nx + 1;
    for j0 in (0..nz).step_by(WATER_CHUNK_QUADS as usize) {
        for i0 in (0..nx).step_by(WATER_CHUNK_QUADS as usize) {
            let (i1, j1) = ((i0 + WATER_CHUNK_QUADS).min(nx), (j0 + WATER_CHUNK_QUADS).min(nz));
            let first_index = indices.len() as u32;
            for j in j0..j1 {
                for i in i0..i1 {
                    let a = j * row + i;
                    let (b, c, d) = (a + 1, a + row, a + row + 1);
                    // Seen from above (+y) with x right and z towards the
                    // viewer, a -> c -> b is counter-clockwise.
                    indices.extend_from_slice(&[a, c, b, b, c, d]);
                }
            }
            let (lo, hi) = (water.centre + position(i0, j0), water.centre + position(i1, j1));
            let bounds = crate::scene::Bounds {
                min: glam::DVec3::new(lo.x, water.height, lo.y),
                max: glam::DVec3::new(hi.x, water.height, hi.y),
            };
            chunks.push(WaterChunk { first_index, index_count: indices.len() as u32 - first_index, bounds });
        }
    }
    (vertices, indices, chunks)
}
