//! The ground truth: the scene's exact triangles in one parry3d triangle
//! mesh (with its BVH), traced on the CPU in f64, eye-relative.

use glam::DVec3;
use parry3d_f64::math::Vector;
use parry3d_f64::query::{Ray, RayCast};
use parry3d_f64::shape::{FeatureId, TriMesh};

use crate::error::{Error, Result};
use crate::scene::Scene;

pub struct SceneTracer {
    mesh: Option<TriMesh>,
    /// For each triangle, the object it belongs to.
    triangle_object: Vec<u32>,
    /// Face normals (world space) per triangle.
    normals: Vec<DVec3>,
}

/// A ray's first hit.
#[derive(Clone, Copy, Debug)]
pub struct Hit {
    pub distance: f64,
    pub point: DVec3,
    pub normal: DVec3,
    pub object: usize,
}

fn v(p: DVec3) -> Vector {
    Vector::new(p.x, p.y, p.z)
}

impl SceneTracer {
    /// The scene's triangles with its objects at `placements` (one per
    /// object, `frame::place_objects`), eye-relative to `eye`.
    pub fn new(scene: &Scene, placements: &[crate::frame::Placement], eye: DVec3) -> Result<SceneTracer> {
        let mut vertices = Vec::new();
        let mut indices = Vec::new();
        let mut triangle_object = Vec::new();
        let mut normals = Vec::new();
        for (object_index, (object, placement)) in scene.objects.iter().zip(placements).enumerate() {
            let mesh = &scene.meshes[object.mesh];
            let base = vertices.len() as u32;
            let points: Vec<DVec3> = mesh
                .vertices
                .iter()
                .map(|vertex| placement.transform.transform_point3(DVec3::from(vertex.position.map(f64::from))) - eye)
                .collect();
            vertices.extend(points.iter().map(|&p| v(p)));
            for t in mesh.indices.chunks_exact(3) {
                let (a, b, c) = (points[t[0] as usize], points[t[1] as usize], points[t[2] as usize]);
                let n = (b - a).cross(c - a);
                if n.length_squared() == 0.0 {
                    continue;
                }
                indices.push([base + t[0], base + t[1], base + t[2]]);
                triangle_object.push(object_index as u32);
                normals.push(n.normalize());
            }
        }
        let mesh = if indices.is_empty() {
            None
        } else {
            Some(
                TriMesh::new(vertices, indices)
                    .map_err(|e| Error::InvalidParameter(format!("the scene's triangles do not form a mesh: {e:?}")))?,
            )
        };
        Ok(SceneTracer { mesh, triangle_object, normals })
    }

    /// The first hit along `origin + t dir` (eye-relative, `dir` unit), or
    /// None for the sky.
    pub fn trace(&self, origin: DVec3, dir: DVec3, max_distance: f64) -> Option<Hit> {
        let mesh = self.mesh.as_ref()?;
        let ray = Ray::new(v(origin), v(dir));
        let hit = mesh.cast_local_ray_and_get_normal(&ray, max_distance, false)?;
        let triangle = match hit.feature {
            FeatureId::Face(id) => id as usize % self.normals.len(),
            _ => return None,
        };
        let point = origin + dir * hit.time_of_impact;
        Some(Hit {
            distance: hit.time_of_impact,
            point,
            normal: self.normals[triangle],
            object: self.triangle_object[triangle] as usize,
        })
    }
}
