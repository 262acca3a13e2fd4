//! What every pass of a frame reads: the shared uniforms (the water clip
//! plane among them) and the per-object draws that survived culling.

use glam::{DVec3, Mat3};

use super::geometry::WaterChunk;
use crate::scene::{cover, Bounds, Scene, Water};
use crate::views::Views;

/// The per-frame uniform block, `Frame` in `shaders-glsl/lib/frame.glsl`
/// (std140; a test checks the layout against the SPIR-V).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct FrameUniforms {
    pub view_proj: [[f32; 4]; 4],
    pub reflection_view_proj: [[f32; 4]; 4],
    pub inverse_view_proj: [[f32; 4]; 4],
    pub inverse_reflection_view_proj: [[f32; 4]; 4],
    /// x: water height relative to the eye, y: d_sky, z: time, w: the global
    /// distance of `Method::Global`.
    pub water: [f32; 4],
    /// rgb: deep-water colour, a: density.
    pub water_colour: [f32; 4],
    /// xy: water centre relative to the eye (x, z), zw: its wave-map coordinate.
    pub water_grid: [f32; 4],
    /// x: 1 / tile, y: ior, z: 1 / ior.
    pub wave_params: [f32; 4],
    /// xy: the typical constant in reflection-map uv per axis.
    pub typical: [f32; 4],
    pub sun_direction: [f32; 4],
    pub sun_colour: [f32; 4],
    pub ambient: [f32; 4],
    pub sky_zenith: [f32; 4],
    pub sky_horizon: [f32; 4],
}

/// Push constants of one scene draw, `Draw` in `scene.vert` (std430, 128 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct DrawPush {
    pub model: [[f32; 4]; 4],
    /// mat3 in std430: three columns padded to vec4.
    pub normal_matrix: [[f32; 4]; 3],
    /// rgb: albedo, a: 1 when textured.
    pub colour: [f32; 4],
}

/// The passes that draw scene objects, each with its own culling.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScenePass {
    Reflection,
    Refraction,
    Main,
}

/// Everything a frame's passes read, computed on the host once per frame.
pub struct FrameInputs {
    pub uniforms: FrameUniforms,
    pub time: f32,
    /// One push-constant block per scene object.
    pub pushes: Vec<DrawPush>,
    /// Objects to draw in the reflection map: something above the water,
    /// and its mirror image inside the reflection frustum.
    pub reflection_draws: Vec<usize>,
    /// Objects to draw in the refraction map: something below the water,
    /// inside the main frustum.
    pub refraction_draws: Vec<usize>,
    /// Objects to draw in the main view: inside its frustum, and not wholly
    /// under the water's surface (which hides them there; they show through
    /// the refraction map).
    pub main_draws: Vec<usize>,
    /// Water chunks inside the main frustum.
    pub water_chunks: Vec<usize>,
}

fn v4(v: glam::Vec3, w: f32) -> [f32; 4] {
    [v.x, v.y, v.z, w]
}

impl FrameInputs {
    pub fn new(
        scene: &Scene,
        views: &Views,
        water_chunks: &[WaterChunk],
        time: f32,
        global_distance: f32,
    ) -> FrameInputs {
        let water = &scene.water;
        // Section 4, step 1: the water clip plane. The passes share it as the
        // plane y = h, eye-relative: water.x below; the reflection pass keeps
        // what is above it and mirrors it (M), the refraction pass keeps what
        // is below it.
        let water_height = views.water_height;
        let centre_eye = glam::DVec2::new(water.centre.x - views.eye.x, water.centre.y - views.eye.z);
        // The wave-map coordinate of the water's centre, reduced to one tile
        // in f64 so it stays precise far from the origin.
        let wave_origin = (water.centre / water.tile).fract_gl();
        let (kx, kz) = views.typical_uv_scale();
        let uniforms = FrameUniforms {
            view_proj: views.view_proj.to_cols_array_2d(),
            reflection_view_proj: views.reflection_view_proj.to_cols_array_2d(),
            inverse_view_proj: views.view_proj.inverse().to_cols_array_2d(),
            inverse_reflection_view_proj: views.reflection_view_proj.inverse().to_cols_array_2d(),
            water: [water_height, views.sky_distance, time, global_distance],
            water_colour: v4(water.colour, water.density as f32),
            water_grid: [centre_eye.x as f32, centre_eye.y as f32, wave_origin.x as f32, wave_origin.y as f32],
            wave_params: [(1.0 / water.tile) as f32, water.ior as f32, (1.0 / water.ior) as f32, 0.0],
            typical: [water.typical_k as f32 * kx, water.typical_k as f32 * kz, 0.0, 0.0],
            sun_direction: v4(scene.sun.direction, 0.0),
            sun_colour: v4(scene.sun.colour, 0.0),
            ambient: v4(scene.sun.ambient, 0.0),
            sky_zenith: v4(scene.sky.zenith, 0.0),
            sky_horizon: v4(scene.sky.horizon, 0.0),
        };

        let pushes = scene
            .objects
            .iter()
            .map(|o| {
                let model = views.eye_relative(&o.transform);
                let normal = Mat3::from_mat4(model).inverse().transpose();
                DrawPush {
                    model: model.to_cols_array_2d(),
                    normal_matrix: [
                        normal.x_axis.extend(0.0).into(),
                        normal.y_axis.extend(0.0).into(),
                        normal.z_axis.extend(0.0).into(),
                    ],
                    colour: v4(o.colour, if o.texture.is_some() { 1.0 } else { 0.0 }),
                }
            })
            .collect();

        // Only what the scene requires: each pass draws the objects that can
        // contribute to it.
        let h = water.height;
        let reflection_draws = reflection_draws(scene, views);
        let mut refraction_draws = Vec::new();
        let mut main_draws = Vec::new();
        for (i, o) in scene.objects.iter().enumerate() {
            let seen = views.may_see(&views.view_proj, &o.bounds);
            if o.bounds.min.y < h && seen {
                refraction_draws.push(i);
            }
            if seen && !hidden_under_water(&o.bounds, water) {
                main_draws.push(i);
            }
        }
        let water_chunks =
            (0..water_chunks.len()).filter(|&c| views.may_see(&views.view_proj, &water_chunks[c].bounds)).collect();
        FrameInputs { uniforms, time, pushes, reflection_draws, refraction_draws, main_draws, water_chunks }
    }

    pub fn draws(&self, pass: ScenePass) -> &[usize] {
        match pass {
            ScenePass::Reflection => &self.reflection_draws,
            ScenePass::Refraction => &self.refraction_draws,
            ScenePass::Main => &self.main_draws,
        }
    }
}

/// The objects to draw in the reflection map: something above the water,
/// and its mirror image inside the reflection frustum.
pub fn reflection_draws(scene: &Scene, views: &Views) -> Vec<usize> {
    let h = scene.water.height;
    (0..scene.objects.len())
        .filter(|&i| {
            views
                .mirrored_above_water(&scene.objects[i].bounds, h)
                .is_some_and(|mirrored| views.may_see(&views.reflection_view_proj, &mirrored))
        })
        .collect()
}

/// Boxes around the part above the water of every object drawn in the
/// reflection map, at most `count` (`scene::cover`), in world space: R'
/// meets whatever the map shows inside them.
pub fn reflected_boxes(scene: &Scene, views: &Views, count: usize) -> Vec<Bounds> {
    let h = scene.water.height;
    let above: Vec<Bounds> = reflection_draws(scene, views)
        .iter()
        .map(|&i| scene.objects[i].bounds)
        .map(|b| Bounds { min: DVec3::new(b.min.x, b.min.y.max(h), b.min.z), max: b.max })
        .collect();
    cover(&above, count)
}

/// Whether `bounds` lies wholly under the water's surface, within its
/// rectangle: the opaque surface hides it from the main view.
fn hidden_under_water(bounds: &Bounds, water: &Water) -> bool {
    let lo = water.min_corner();
    let hi = lo + water.extent;
    bounds.max.y < water.height
        && bounds.min.x >= lo.x
        && bounds.max.x <= hi.x
        && bounds.min.z >= lo.y
        && bounds.max.z <= hi.y
}
