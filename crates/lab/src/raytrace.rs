//! The ground truth: the scene's exact triangles in one bounding volume
//! hierarchy (`bvh`), traced on the CPU in f64, eye-relative, with each
//! vertex's shading attributes so that a hit can be shaded as the scene
//! shader shades it (`SceneTracer::shade`).

use glam::{DMat3, DVec2, DVec3, Vec2, Vec3};
use waterline::error::Result;
use waterline::scene::Scene;

use crate::bvh::Bvh;

pub struct SceneTracer {
    bvh: Bvh,
    /// For each triangle, the object it belongs to.
    triangle_object: Vec<u32>,
    /// For each triangle, its front face's normal (world space): the side
    /// the rasterizer draws, the others being culled.
    normals: Vec<DVec3>,
    /// For each triangle, its three vertices' indices into `vertices`,
    /// counter-clockwise seen from its front.
    triangles: Vec<[u32; 3]>,
    vertices: Vec<ShadingVertex>,
}

/// What the scene shader interpolates, per placed vertex.
#[derive(Clone, Copy, Debug)]
struct ShadingVertex {
    position: DVec3,
    /// The normal matrix times the model's normal, unnormalized, as the
    /// vertex shader hands it on.
    normal: DVec3,
    texcoord: Vec2,
    colour: Vec3,
}

/// A ray's first hit.
#[derive(Clone, Copy, Debug)]
pub struct Hit {
    pub distance: f64,
    pub point: DVec3,
    /// The face normal of the front face hit.
    pub normal: DVec3,
    pub object: usize,
    pub triangle: usize,
}

impl SceneTracer {
    /// The scene's triangles with its objects at `placements` (one per
    /// object, `frame::place_objects`), eye-relative to `eye`.
    pub fn new(scene: &Scene, placements: &[waterline::frame::Placement], eye: DVec3) -> Result<SceneTracer> {
        let mut vertices = Vec::new();
        let mut indices = Vec::new();
        let mut triangle_object = Vec::new();
        let mut normals = Vec::new();
        for (object_index, (object, placement)) in scene.objects.iter().zip(placements).enumerate() {
            let mesh = &scene.meshes[object.mesh];
            let base = vertices.len() as u32;
            let linear = DMat3::from_mat4(placement.transform);
            let normal_matrix = linear.inverse().transpose();
            // A mirroring placement is drawn with its winding flipped
            // (`scene::objects`): so are its triangles here, so that the
            // winding gives the front face as the rasterizer takes it.
            let mirrored = linear.determinant() < 0.0;
            for vertex in &mesh.vertices {
                let position = placement.transform.transform_point3(DVec3::from(vertex.position.map(f64::from))) - eye;
                vertices.push(ShadingVertex {
                    position,
                    normal: normal_matrix * DVec3::from(vertex.normal.map(f64::from)),
                    texcoord: Vec2::from(vertex.texcoord),
                    colour: Vec3::from(vertex.colour),
                });
            }
            for t in mesh.indices.chunks_exact(3) {
                let t = if mirrored { [t[0], t[2], t[1]] } else { [t[0], t[1], t[2]] };
                let corner = |i: u32| vertices[(base + i) as usize].position;
                let (a, b, c) = (corner(t[0]), corner(t[1]), corner(t[2]));
                let n = (b - a).cross(c - a);
                if n.length_squared() == 0.0 {
                    continue;
                }
                indices.push(t.map(|i| base + i));
                triangle_object.push(object_index as u32);
                normals.push(n.normalize());
            }
        }
        let corners = indices.iter().map(|t| t.map(|i| vertices[i as usize].position)).collect();
        Ok(SceneTracer { bvh: Bvh::new(corners), triangle_object, normals, triangles: indices, vertices })
    }

    /// The first front face along `origin + t dir` (eye-relative, `dir`
    /// unit), or None for the sky. Back faces are passed through, as the
    /// rasterizer culls them.
    pub fn trace(&self, origin: DVec3, dir: DVec3, max_distance: f64) -> Option<Hit> {
        let (distance, triangle) = self.bvh.cast(origin, dir, max_distance)?;
        Some(Hit {
            distance,
            point: origin + dir * distance,
            normal: self.normals[triangle],
            object: self.triangle_object[triangle] as usize,
            triangle,
        })
    }

    /// The hit's barycentric weights of its triangle's second and third
    /// vertices.
    fn barycentric(&self, hit: &Hit) -> DVec2 {
        let [a, b, c] = self.triangles[hit.triangle].map(|i| self.vertices[i as usize].position);
        let (e1, e2, p) = (b - a, c - a, hit.point - a);
        let (d11, d12, d22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
        let (p1, p2) = (p.dot(e1), p.dot(e2));
        let det = d11 * d22 - d12 * d12;
        if det == 0.0 {
            return DVec2::ZERO;
        }
        DVec2::new((d22 * p1 - d12 * p2) / det, (d11 * p2 - d12 * p1) / det)
    }

    /// The scene shader's colour at `hit` (crates/shaders/shaders-glsl/scene.frag): the
    /// object's colour times the interpolated vertex colour, times its
    /// texture (bilinear, repeating, decoded from sRGB before filtering, as
    /// the GPU's sRGB texture is), lit by the sun and the ambient term with
    /// the interpolated normal, or unlit. Linear, unclamped.
    pub fn shade(&self, scene: &Scene, hit: &Hit) -> Vec3 {
        let object = &scene.objects[hit.object];
        let w = self.barycentric(hit);
        let [a, b, c] = self.triangles[hit.triangle].map(|i| self.vertices[i as usize]);
        let (wb, wc) = (w.x, w.y);
        let wa = 1.0 - wb - wc;
        let mix3 = |f: &dyn Fn(&ShadingVertex) -> Vec3| f(&a) * wa as f32 + f(&b) * wb as f32 + f(&c) * wc as f32;
        let mut albedo = object.colour * mix3(&|v| v.colour);
        if let Some(texture) = &object.texture {
            let uv = a.texcoord * wa as f32 + b.texcoord * wb as f32 + c.texcoord * wc as f32;
            albedo *= texture_bilinear(texture, uv);
        }
        if object.unlit {
            return albedo;
        }
        let n = (a.normal * wa + b.normal * wb + c.normal * wc).normalize_or_zero().as_vec3();
        let sun = n.dot(scene.sun.direction).max(0.0);
        albedo * (scene.sun.ambient + scene.sun.colour * sun)
    }
}

/// sRGB-encoded byte to linear, as the GPU's sRGB formats decode it.
fn srgb_to_linear(byte: u8) -> f32 {
    let c = byte as f32 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Bilinear, repeating read of an sRGB texture at uv (texel centres at
/// (i + 0.5) / size), in linear RGB.
fn texture_bilinear(texture: &image::RgbaImage, uv: Vec2) -> Vec3 {
    let (w, h) = (texture.width() as i64, texture.height() as i64);
    let x = uv.x as f64 * w as f64 - 0.5;
    let y = uv.y as f64 * h as f64 - 0.5;
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = ((x - x0) as f32, (y - y0) as f32);
    let texel = |i: i64, j: i64| {
        let p = texture.get_pixel(i.rem_euclid(w) as u32, j.rem_euclid(h) as u32).0;
        Vec3::new(srgb_to_linear(p[0]), srgb_to_linear(p[1]), srgb_to_linear(p[2]))
    };
    let (i, j) = (x0 as i64, y0 as i64);
    let top = texel(i, j).lerp(texel(i + 1, j), fx);
    let bottom = texel(i, j + 1).lerp(texel(i + 1, j + 1), fx);
    top.lerp(bottom, fy)
}
