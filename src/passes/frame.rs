//! What every pass of a frame reads: the shared uniforms (the water clip
//! plane among them) and the per-object draws that survived culling.

use glam::{DVec3, Mat3};

use super::geometry::WaterChunk;
use crate::frame::{Frame, Placement};
use crate::scene::{cover, Bounds, Scene, Water};
use crate::views::Views;

/// How many boxes around what the reflection map shows the march reads
/// (`frame.march_box` in `shaders-glsl/lib/frame.glsl`; `tests/layout.rs`
/// holds the two to each other). The choice is measured in the README
/// ("The march's bounds are what make it affordable").
pub const MARCH_BOXES: usize = 24;

/// Per box: min x, min z, max x, max z, top.
const BOX_FLOATS: usize = 5;
/// The boxes as specialization constants, as the optics test feeds them to
/// `optics_test.comp`.
pub const MARCH_CONSTANTS: usize = MARCH_BOXES * BOX_FLOATS;

/// The per-frame uniform block, `Frame` in `shaders-glsl/lib/frame.glsl`
/// (std140; a test checks the layout against the SPIR-V). Everything in it
/// is of one frame.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct FrameUniforms {
    pub view_proj: [[f32; 4]; 4],
    pub reflection_view_proj: [[f32; 4]; 4],
    pub inverse_view_proj: [[f32; 4]; 4],
    pub inverse_reflection_view_proj: [[f32; 4]; 4],
    /// rgb: deep-water colour, a: density.
    pub water_colour: [f32; 4],
    /// xy: water centre relative to the eye (x, z), zw: its wave-map coordinate.
    pub water_grid: [f32; 4],
    /// x: 1 / tile, y: ior, z: 1 / ior.
    pub wave_params: [f32; 4],
    pub sun_direction: [f32; 4],
    pub sun_colour: [f32; 4],
    pub ambient: [f32; 4],
    pub sky_zenith: [f32; 4],
    pub sky_horizon: [f32; 4],
    /// Per box: min x, min z, max x, max z, eye-relative (`march_boxes`).
    pub march_box: [[f32; 4]; MARCH_BOXES],
    /// Box n's top is `march_top[n / 4][n % 4]`.
    pub march_top: [[f32; 4]; MARCH_BOXES / 4],
    /// h - C.y.
    pub water_height: f32,
    /// d_sky.
    pub sky_distance: f32,
    pub time: f32,
    /// The distance of `Method::GLOBAL`, the adaptive method's probe scale.
    pub global_distance: f32,
    /// The typical constant in reflection-map uv per axis.
    pub typical_k: [f32; 2],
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
    /// What the passes read for `frame`, whose camera gave `views` and
    /// whose objects stand at `placements`.
    pub fn new(
        scene: &Scene,
        views: &Views,
        placements: &[Placement],
        water_chunks: &[WaterChunk],
        frame: &Frame,
    ) -> FrameInputs {
        let water = &scene.water;
        // Section 4, step 1: the water clip plane. The passes share it as the
        // plane y = h, eye-relative (water_height); the reflection pass keeps
        // what is above it and mirrors it (M), the refraction pass keeps what
        // is below it.
        let water_height = views.water_height;
        let centre_eye = glam::DVec2::new(water.centre.x - views.eye.x, water.centre.y - views.eye.z);
        // The wave-map coordinate of the water's centre, reduced to one tile
        // in f64 so it stays precise far from the origin.
        let wave_origin = (water.centre / water.tile).fract_gl();
        let (kx, kz) = views.typical_uv_scale();
        let k = frame.lookup.typical_k as f32;
        let boxes = march_boxes(scene, views, placements);
        let mut march_box = [[0.0; 4]; MARCH_BOXES];
        let mut march_top = [[0.0; 4]; MARCH_BOXES / 4];
        for (n, b) in boxes.iter().enumerate() {
            march_box[n] = [b[0], b[1], b[2], b[3]];
            march_top[n / 4][n % 4] = b[4];
        }
        let uniforms = FrameUniforms {
            view_proj: views.view_proj.to_cols_array_2d(),
            reflection_view_proj: views.reflection_view_proj.to_cols_array_2d(),
            inverse_view_proj: views.view_proj.inverse().to_cols_array_2d(),
            inverse_reflection_view_proj: views.reflection_view_proj.inverse().to_cols_array_2d(),
            water_colour: v4(water.colour, water.density as f32),
            water_grid: [centre_eye.x as f32, centre_eye.y as f32, wave_origin.x as f32, wave_origin.y as f32],
            wave_params: [(1.0 / water.tile) as f32, water.ior as f32, (1.0 / water.ior) as f32, 0.0],
            sun_direction: v4(scene.sun.direction, 0.0),
            sun_colour: v4(scene.sun.colour, 0.0),
            ambient: v4(scene.sun.ambient, 0.0),
            sky_zenith: v4(scene.sky.zenith, 0.0),
            sky_horizon: v4(scene.sky.horizon, 0.0),
            march_box,
            march_top,
            water_height,
            sky_distance: views.sky_distance,
            time: frame.time,
            global_distance: frame.lookup.global_distance,
            typical_k: [k * kx, k * kz],
        };

        let pushes = scene
            .objects
            .iter()
            .zip(placements)
            .map(|(o, placement)| {
                let model = views.eye_relative(&placement.transform);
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
        let reflection_draws = reflection_draws(scene, views, placements);
        let mut refraction_draws = Vec::new();
        let mut main_draws = Vec::new();
        for (i, placement) in placements.iter().enumerate() {
            let seen = views.may_see(&views.view_proj, &placement.bounds);
            if placement.bounds.min.y < h && seen {
                refraction_draws.push(i);
            }
            if seen && !hidden_under_water(&placement.bounds, water) {
                main_draws.push(i);
            }
        }
        let water_chunks =
            (0..water_chunks.len()).filter(|&c| views.may_see(&views.view_proj, &water_chunks[c].bounds)).collect();
        FrameInputs { uniforms, time: frame.time, pushes, reflection_draws, refraction_draws, main_draws, water_chunks }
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
pub fn reflection_draws(scene: &Scene, views: &Views, placements: &[Placement]) -> Vec<usize> {
    let h = scene.water.height;
    (0..placements.len())
        .filter(|&i| {
            views
                .mirrored_above_water(&placements[i].bounds, h)
                .is_some_and(|mirrored| views.may_see(&views.reflection_view_proj, &mirrored))
        })
        .collect()
}

/// Boxes around the part above the water of every object drawn in the
/// reflection map, at most `count` (`scene::cover`), in world space: R'
/// meets whatever the map shows inside them.
pub fn reflected_boxes(scene: &Scene, views: &Views, placements: &[Placement], count: usize) -> Vec<Bounds> {
    let h = scene.water.height;
    let above: Vec<Bounds> = reflection_draws(scene, views, placements)
        .iter()
        .map(|&i| placements[i].bounds)
        .map(|b| Bounds { min: DVec3::new(b.min.x, b.min.y.max(h), b.min.z), max: b.max })
        .collect();
    cover(&above, count)
}

/// The march's boxes for one frame: `MARCH_BOXES` boxes around the part
/// above the water of everything its reflection map shows
/// (`reflected_boxes`), eye-relative, each as min x, min z, max x, max z
/// and top (every box stands on the water). Each is widened by a millionth
/// of its distance and size, more than rounding to f32 can take away.
/// Spare slots repeat the first box (a ray's span over the boxes is the
/// same); with nothing above the water, one box below it, which no rising
/// ray enters.
///
/// They are made anew every frame, so they follow the camera and the
/// objects (README: what reading them from the uniforms costs).
pub fn march_boxes(scene: &Scene, views: &Views, placements: &[Placement]) -> [[f32; BOX_FLOATS]; MARCH_BOXES] {
    let boxes = reflected_boxes(scene, views, placements, MARCH_BOXES);
    let mut out: Vec<[f32; BOX_FLOATS]> = boxes
        .iter()
        .map(|b| {
            let (lo, hi) = (b.min - views.eye, b.max - views.eye);
            let pad = 1e-6 * (lo.abs().max(hi.abs()).max_element() + (hi - lo).length());
            let (lo, hi) = ((lo - pad).as_vec3(), (hi + pad).as_vec3());
            [lo.x, lo.z, hi.x, hi.z, hi.y]
        })
        .collect();
    let spare = out.first().copied().unwrap_or([0.0, 0.0, 0.0, 0.0, views.water_height - 1.0]);
    out.resize(MARCH_BOXES, spare);
    out.try_into().expect("at most MARCH_BOXES boxes, then spares")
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

/// The boxes flattened, box after box, as `optics_test.comp` declares its
/// specialization constants.
pub fn march_box_constants(boxes: &[[f32; BOX_FLOATS]; MARCH_BOXES]) -> [f32; MARCH_CONSTANTS] {
    let flat: Vec<f32> = boxes.iter().flatten().copied().collect();
    flat.try_into().expect("MARCH_BOXES boxes of BOX_FLOATS")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::place_objects;
    use crate::views::Views;

    fn harbor() -> Scene {
        Scene::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/harbor.toml"))
            .expect("the harbor scene")
    }

    /// Box `i` of the constants, back in f64: (min, max).
    fn slot(constants: &[f32], i: usize, h: f64) -> (DVec3, DVec3) {
        let c = &constants[BOX_FLOATS * i..BOX_FLOATS * (i + 1)];
        (DVec3::new(c[0] as f64, h, c[1] as f64), DVec3::new(c[2] as f64, c[4] as f64, c[3] as f64))
    }

    /// The harbor's march boxes from its own camera, flattened.
    fn constants_of(scene: &Scene, views: &Views) -> [f32; MARCH_CONSTANTS] {
        let placements = place_objects(scene, &[]).expect("the scene's own placement");
        march_box_constants(&march_boxes(scene, views, &placements))
    }

    #[test]
    fn march_boxes_hold_everything_the_reflection_map_shows() {
        let scene = harbor();
        let views = Views::new(&scene).expect("views");
        let constants = constants_of(&scene, &views);
        assert_eq!(constants.len(), MARCH_BOXES * BOX_FLOATS);
        assert!(constants.iter().all(|c| c.is_finite()));
        let h = views.water_height as f64;
        let draws = reflection_draws(&scene, &views, &place_objects(&scene, &[]).expect("placed"));
        assert!(draws.len() > MARCH_BOXES, "harbor has more objects ({}) than boxes: some share", draws.len());
        for i in draws {
            let b = scene.objects[i].bounds;
            let above = Bounds { min: DVec3::new(b.min.x, b.min.y.max(scene.water.height), b.min.z), max: b.max };
            let (lo, hi) = (above.min - views.eye, above.max - views.eye);
            let held = (0..MARCH_BOXES).any(|k| {
                let (min, max) = slot(&constants, k, h);
                min.x <= lo.x && min.z <= lo.z && max.x >= hi.x && max.z >= hi.z && max.y >= hi.y
            });
            assert!(held, "{} ({lo} .. {hi}, eye-relative) is in no box", scene.objects[i].name);
        }
    }

    #[test]
    fn march_boxes_with_nothing_above_the_water_stay_under_it() {
        let mut scene = harbor();
        scene.objects.retain(|o| o.bounds.max.y <= scene.water.height);
        assert!(!scene.objects.is_empty(), "the sea floor stays");
        let views = Views::new(&scene).expect("views");
        let constants = constants_of(&scene, &views);
        let h = views.water_height;
        for box_constants in constants.chunks(BOX_FLOATS) {
            assert_eq!(box_constants, [0.0, 0.0, 0.0, 0.0, h - 1.0]);
        }
        // So no ray from the water enters one.
        let inverse = crate::optics::safe_inverse_direction(glam::Vec3::new(0.3, 0.5, -0.8));
        let origin = glam::Vec3::new(0.0, h, 0.0);
        let (enter, exit) =
            crate::optics::standing_box_interval(origin, inverse, glam::Vec2::ZERO, glam::Vec2::ZERO, h - 1.0);
        assert!(enter > exit);
    }

    #[test]
    fn spare_march_boxes_repeat_the_first() {
        let mut scene = harbor();
        let keep = ["boat", "rock-1", "tower-left"];
        scene.objects.retain(|o| keep.contains(&o.name.as_str()));
        let views = Views::new(&scene).expect("views");
        let constants = constants_of(&scene, &views);
        let first = &constants[..BOX_FLOATS];
        assert_eq!(constants.chunks(BOX_FLOATS).filter(|c| *c != first).count(), 2, "three boxes, then copies");
        assert!(constants.chunks(BOX_FLOATS).skip(3).all(|c| c == first));
    }
}
