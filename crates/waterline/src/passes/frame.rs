//! What every pass of a frame reads: the shared uniforms (the water clip
//! plane among them) and the per-object draws that survived culling.

use glam::{DVec3, Mat3};

use crate::frame::{Frame, Placement};
use crate::scene::{cover, Bounds, Scene, Water, MAX_WAVES};
use crate::views::Views;

/// How many boxes around where the scene places its objects the march's
/// pipeline bakes in (`BOX(0)` to `BOX(23)` in
/// `crates/shaders/shaders-glsl/lib/reflected_bounds.glsl`; `tests/layout.rs` holds the
/// two to each other). The choice is measured in
/// docs/measurements-2026-12-16.md ("The march's bounds are what make it
/// affordable").
pub const MARCH_BOXES: usize = 24;
/// How many boxes around the objects a frame moves it reads from the
/// frame's uniforms (`moved_box` in `crates/shaders/shaders-glsl/lib/frame.glsl`).
pub const MOVED_BOXES: usize = 4;
/// Per box: min x, min z, max x, max z, top.
const BOX_FLOATS: usize = 5;
/// The march's specialization constants, constant_id 0 to this less one.
pub const MARCH_CONSTANTS: usize = MARCH_BOXES * BOX_FLOATS;

/// The per-frame uniform block, `Frame` in `crates/shaders/shaders-glsl/lib/frame.glsl`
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
    /// xy: the normalized-device y of the projected grid's first and last rows, zw: the wave-map coordinate under the eye.
    pub water_grid: [f32; 4],
    /// x: 1 / tile, y: ior, z: 1 / ior, w: how far the projected grid
    /// reaches past the screen's sides (normalized-device x past 1).
    pub wave_params: [f32; 4],
    /// xyz: towards the sun; w: the sun glint's unresolved slope variance
    /// per axis (0 without a glint).
    pub sun_direction: [f32; 4],
    /// rgb: the sun's colour; w: 1 when the frame draws the glint.
    pub sun_colour: [f32; 4],
    pub ambient: [f32; 4],
    pub sky_zenith: [f32; 4],
    pub sky_horizon: [f32; 4],
    /// xyz: the eye relative to the scene origin of the march's fixed
    /// boxes (`march_origin`).
    pub eye_from_origin: [f32; 4],
    /// Per box around an object this frame moved: min x, min z, max x,
    /// max z, eye-relative (`moved_boxes`).
    pub moved_box: [[f32; 4]; MOVED_BOXES],
    /// Their tops.
    pub moved_top: [f32; MOVED_BOXES],
    /// The waves, for the displaced mesh (`wave_constants`).
    pub waves: [[f32; 4]; MAX_WAVES],
    /// x: choppiness, y: the wave count, z: the projected grid's widest
    /// angle per quad (radians), w: the crest, how far the displaced
    /// surface rises above the rest height (0: the water is flat).
    pub displacement: [f32; 4],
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
    /// rgb: albedo; a: the material's flags, 1 when textured plus 2 when
    /// unlit (`scene.frag`; the 128 bytes leave no room for another member).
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
    /// Whether the view shows any water (the projected grid is drawn).
    pub water_visible: bool,
    /// Whether the frame moves an object its reflection map shows (the
    /// march then also reads `moved_box`).
    pub moved: bool,
    /// The frame's refraction lookup (which water pipeline it draws with).
    pub refraction: crate::method::Refraction,
    /// Whether the analysis output writes what the refraction lookup used.
    pub analyse_refraction: bool,
    /// The frame's wave filter (which water pipeline it draws with, and
    /// whether the reflection map's mip chain is made).
    pub waves: crate::method::WaveFilter,
    /// Whether the sun glints: the scene has a glint and the frame asks for it.
    pub glint: bool,
}

fn v4(v: glam::Vec3, w: f32) -> [f32; 4] {
    [v.x, v.y, v.z, w]
}

impl FrameInputs {
    /// What the passes read for `frame`, whose camera gave `views` and
    /// whose objects stand at `placements`.
    pub fn new(scene: &Scene, views: &Views, placements: &[Placement], frame: &Frame) -> FrameInputs {
        let water = &scene.water;
        // Section 4, step 1: the water clip plane. The passes share it as the
        // plane y = h, eye-relative (water_height); the reflection pass keeps
        // what is above it and mirrors it (M), the refraction pass keeps what
        // is below it.
        let water_height = views.water_height;
        // The water's rows on screen, for the projected grid.
        let water_rows = views.water_rows();
        // Displaced water: the grid reaches beyond the screen's edges as far
        // as a wave can lift a vertex onto it.
        let (grid_rows, grid_widen) =
            views.grid_margins(water_rows.unwrap_or([1.0, 1.0]), water.crest(), water.choppiness());
        let [first_row, last_row] = grid_rows;
        // The wave-map coordinate under the eye, reduced to one tile in f64
        // so it stays precise far from the origin.
        let wave_origin = (glam::DVec2::new(views.eye.x, views.eye.z) / water.tile).fract_gl();
        let (kx, kz) = views.typical_uv_scale();
        let k = frame.lookup.typical_k as f32;
        let variance = water.unresolved_slope_variance().filter(|_| frame.lookup.glint);
        let mut moved_box = [[0.0; 4]; MOVED_BOXES];
        let mut moved_top = [0.0; MOVED_BOXES];
        let (moved, moved_count) = moved_boxes(scene, views, placements);
        for (n, b) in moved.iter().enumerate() {
            moved_box[n] = [b[0], b[1], b[2], b[3]];
            moved_top[n] = b[4];
        }
        let uniforms = FrameUniforms {
            view_proj: views.view_proj.to_cols_array_2d(),
            reflection_view_proj: views.reflection_view_proj.to_cols_array_2d(),
            inverse_view_proj: views.view_proj.inverse().to_cols_array_2d(),
            inverse_reflection_view_proj: views.reflection_view_proj.inverse().to_cols_array_2d(),
            water_colour: v4(water.colour, water.density as f32),
            water_grid: [first_row, last_row, wave_origin.x as f32, wave_origin.y as f32],
            wave_params: [(1.0 / water.tile) as f32, water.ior as f32, (1.0 / water.ior) as f32, grid_widen],
            // w: the glint's unresolved slope variance per axis, and whether
            // the frame draws the glint (the reflected sky then has no disc).
            sun_direction: v4(scene.sun.direction, variance.unwrap_or(0.0) as f32),
            sun_colour: v4(scene.sun.colour, variance.is_some() as u32 as f32),
            ambient: v4(scene.sun.ambient, 0.0),
            sky_zenith: v4(scene.sky.zenith, 0.0),
            sky_horizon: v4(scene.sky.horizon, 0.0),
            eye_from_origin: v4((views.eye - march_origin(scene)).as_vec3(), 0.0),
            moved_box,
            moved_top,
            waves: super::waves::wave_constants(water),
            displacement: [
                water.choppiness() as f32,
                water.waves.len() as f32,
                views.grid_quad_angle(water.grid, grid_rows, grid_widen) as f32,
                water.crest() as f32,
            ],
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
                    colour: v4(o.colour, o.texture.is_some() as u32 as f32 + 2.0 * o.unlit as u32 as f32),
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
        FrameInputs {
            uniforms,
            time: frame.time,
            pushes,
            reflection_draws,
            refraction_draws,
            main_draws,
            water_visible: water_rows.is_some(),
            moved: moved_count > 0,
            refraction: frame.lookup.refraction,
            analyse_refraction: frame.lookup.analyse_refraction,
            waves: frame.lookup.waves,
            glint: variance.is_some(),
        }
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

/// The scene origin O the march's fixed boxes are given relative to: the
/// centre of the scene's bounds, so that they and `C - O` keep f32's
/// precision wherever the scene lies.
pub fn march_origin(scene: &Scene) -> DVec3 {
    scene.bounds().centre()
}

/// The march's specialization constants: `MARCH_BOXES` boxes around the
/// part above the water of every object where the scene places it
/// (`scene::cover`), relative to `origin` (`march_origin`, or the eye for a
/// test), each as min x, min z, max x, max z and top (every box stands on
/// the water). Each is widened by a millionth of the scene's reach from
/// `origin` and of its own size: more than rounding a point of the scene,
/// or a box, to f32 can take away. (A camera far outside the scene adds
/// the rounding of `C - O` to the ray's origin, a few ten-millionths of
/// that distance: a ray grazing a box's edge may then be taken to miss it.) Spare slots repeat the first box (a
/// ray's span over the boxes is the same); with nothing above the water,
/// one box below it, which no rising ray enters.
///
/// They do not depend on the camera: one pipeline serves every frame.
/// Objects a frame moves elsewhere are covered by `moved_boxes` as well.
pub fn march_fixed_constants(scene: &Scene, origin: DVec3) -> [f32; MARCH_CONSTANTS] {
    let h = scene.water.height;
    let above: Vec<Bounds> = scene
        .objects
        .iter()
        .filter(|o| o.bounds.max.y > h)
        .map(|o| Bounds { min: DVec3::new(o.bounds.min.x, o.bounds.min.y.max(h), o.bounds.min.z), max: o.bounds.max })
        .collect();
    let bounds = scene.bounds();
    let reach = (bounds.min - origin).abs().max((bounds.max - origin).abs()).max_element();
    let under = [0.0, 0.0, 0.0, 0.0, (h - origin.y) as f32 - 1.0];
    let boxes = padded(&cover(&above, MARCH_BOXES), origin, reach, MARCH_BOXES, under);
    let flat: Vec<f32> = boxes.iter().flatten().copied().collect();
    flat.try_into().expect("MARCH_BOXES boxes of BOX_FLOATS")
}

/// Boxes around the part above the water of each object this frame places
/// elsewhere than the scene does and draws in its reflection map, at most
/// `MOVED_BOXES`, eye-relative, padded as `march_fixed_constants` pads.
/// Unused slots stand under the water. Also how many slots are used.
pub fn moved_boxes(
    scene: &Scene,
    views: &Views,
    placements: &[Placement],
) -> ([[f32; BOX_FLOATS]; MOVED_BOXES], usize) {
    let h = scene.water.height;
    let moved: Vec<Bounds> = reflection_draws(scene, views, placements)
        .into_iter()
        .filter(|&i| placements[i].transform != scene.objects[i].transform)
        .map(|i| placements[i].bounds)
        .map(|b| Bounds { min: DVec3::new(b.min.x, b.min.y.max(h), b.min.z), max: b.max })
        .collect();
    let under = [0.0, 0.0, 0.0, 0.0, views.water_height - 1.0];
    let boxes = cover(&moved, MOVED_BOXES);
    let reach = boxes
        .iter()
        .map(|b| (b.min - views.eye).abs().max((b.max - views.eye).abs()).max_element())
        .fold(0.0, f64::max);
    let mut out = padded(&boxes, views.eye, reach, MOVED_BOXES, under);
    // Unused slots stand under the water rather than repeating a box, so
    // that a frame that moves nothing reads no box here.
    for slot in out.iter_mut().skip(boxes.len()) {
        *slot = under;
    }
    (out.try_into().expect("MOVED_BOXES boxes"), boxes.len())
}

/// `boxes` relative to `origin` in f32, each widened by a millionth of
/// `reach` and of its size, then `count` of them: spares repeat the first,
/// or are `empty` when there is none.
fn padded(
    boxes: &[Bounds],
    origin: DVec3,
    reach: f64,
    count: usize,
    empty: [f32; BOX_FLOATS],
) -> Vec<[f32; BOX_FLOATS]> {
    let mut out: Vec<[f32; BOX_FLOATS]> = boxes
        .iter()
        .map(|b| {
            let (lo, hi) = (b.min - origin, b.max - origin);
            let pad = 1e-6 * (reach.max(lo.abs().max(hi.abs()).max_element()) + (hi - lo).length());
            let (lo, hi) = ((lo - pad).as_vec3(), (hi + pad).as_vec3());
            [lo.x, lo.z, hi.x, hi.z, hi.y]
        })
        .collect();
    let spare = out.first().copied().unwrap_or(empty);
    out.resize(count, spare);
    out
}

/// Whether `bounds` lies wholly under the water's surface (its lowest
/// trough, when displaced), which reaches the horizon: the opaque surface
/// hides it from the main view.
fn hidden_under_water(bounds: &Bounds, water: &Water) -> bool {
    bounds.max.y < water.height - water.crest()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::place_objects;
    use glam::DMat4;

    fn harbor() -> Scene {
        Scene::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/harbor.toml"))
            .expect("the harbor scene")
    }

    /// Box `i` of flat constants, back in f64 and in world space: (min, max).
    fn slot(constants: &[f32], i: usize, origin: DVec3, h: f64) -> (DVec3, DVec3) {
        let c = &constants[BOX_FLOATS * i..BOX_FLOATS * (i + 1)];
        let min = DVec3::new(c[0] as f64, h - origin.y, c[1] as f64) + origin;
        (min, DVec3::new(c[2] as f64, c[4] as f64, c[3] as f64) + origin)
    }

    fn above_water(b: &Bounds, h: f64) -> Bounds {
        Bounds { min: DVec3::new(b.min.x, b.min.y.max(h), b.min.z), max: b.max }
    }

    fn holds(min: DVec3, max: DVec3, b: &Bounds) -> bool {
        min.x <= b.min.x && min.z <= b.min.z && max.x >= b.max.x && max.z >= b.max.z && max.y >= b.max.y
    }

    #[test]
    fn fixed_march_boxes_hold_everything_above_the_water() {
        let scene = harbor();
        let origin = march_origin(&scene);
        let constants = march_fixed_constants(&scene, origin);
        assert!(constants.iter().all(|c| c.is_finite()));
        let h = scene.water.height;
        let above: Vec<_> = scene.objects.iter().filter(|o| o.bounds.max.y > h).collect();
        assert!(above.len() > MARCH_BOXES, "harbor has more objects ({}) than boxes: some share", above.len());
        for o in above {
            let b = above_water(&o.bounds, h);
            let held = (0..MARCH_BOXES).any(|k| {
                let (min, max) = slot(&constants, k, origin, h);
                holds(min, max, &b)
            });
            assert!(held, "{} ({} .. {}) is in no box", o.name, b.min, b.max);
        }
    }

    #[test]
    fn march_boxes_with_nothing_above_the_water_stay_under_it() {
        let mut scene = harbor();
        scene.objects.retain(|o| o.bounds.max.y <= scene.water.height);
        assert!(!scene.objects.is_empty(), "the sea floor stays");
        let views = Views::new(&scene).expect("views");
        let constants = march_fixed_constants(&scene, views.eye);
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
        let constants = march_fixed_constants(&scene, march_origin(&scene));
        let first = &constants[..BOX_FLOATS];
        assert_eq!(constants.chunks(BOX_FLOATS).filter(|c| *c != first).count(), 2, "three boxes, then copies");
        assert!(constants.chunks(BOX_FLOATS).skip(3).all(|c| c == first));
    }

    /// A frame that moves nothing reads no moved box; one that moves a post
    /// gets a box around it where it now stands.
    #[test]
    fn moved_objects_get_boxes_of_their_own() {
        let scene = harbor();
        let views = Views::new(&scene).expect("views");
        let still = place_objects(&scene, &[]).expect("placed");
        let under = [0.0, 0.0, 0.0, 0.0, views.water_height - 1.0];
        let (boxes, count) = moved_boxes(&scene, &views, &still);
        assert_eq!(count, 0);
        assert!(boxes.iter().all(|b| *b == under));

        let post = scene.objects.iter().position(|o| o.name.starts_with("post")).expect("harbor has posts");
        let mut transforms: Vec<DMat4> = scene.objects.iter().map(|o| o.transform).collect();
        transforms[post] = DMat4::from_translation(DVec3::new(1.5, 0.0, -2.0)) * transforms[post];
        let moved = place_objects(&scene, &transforms).expect("placed");
        let (boxes, count) = moved_boxes(&scene, &views, &moved);
        assert_eq!(count, 1, "one object moved: one box");
        assert!(boxes[1..].iter().all(|b| *b == under), "the others stand under the water");
        let b = above_water(&moved[post].bounds, scene.water.height);
        let (lo, hi) = (b.min - views.eye, b.max - views.eye);
        let c = boxes[0];
        assert!(c[0] as f64 <= lo.x && c[1] as f64 <= lo.z && c[2] as f64 >= hi.x && c[3] as f64 >= hi.z);
        assert!(c[4] as f64 >= hi.y, "the box reaches the post's top");
    }

    /// The fixed boxes given relative to the scene's centre, with the ray's
    /// origin moved by `C - O` as water.frag moves it, give the spans the
    /// same boxes give eye-relative.
    #[test]
    fn scene_relative_boxes_give_the_eye_relative_spans() {
        let scene = harbor();
        let views = Views::new(&scene).expect("views");
        let origin = march_origin(&scene);
        let relative = march_fixed_constants(&scene, origin);
        let eye = march_fixed_constants(&scene, views.eye);
        let offset = (views.eye - origin).as_vec3();
        let mut met = 0;
        for i in 0..400 {
            let (x, z) = (-30.0 + (i % 20) as f32 * 3.0, -60.0 + (i / 20) as f32 * 4.0);
            let p = glam::Vec3::new(x, views.water_height, z);
            let dir = glam::Vec3::new(0.3 * (i as f32).sin(), 0.2 + 0.1 * (i % 7) as f32, -1.0).normalize();
            let (a0, a1) = crate::optics::reflected_span(p + offset, dir, &relative, views.sky_distance);
            let (b0, b1) = crate::optics::reflected_span(p, dir, &eye, views.sky_distance);
            assert_eq!(a0 <= a1, b0 <= b1, "ray {i}: one space meets a box, the other not");
            if a0 <= a1 {
                met += 1;
                for (a, b) in [(a0, b0), (a1, b1)] {
                    assert!((a - b).abs() <= 1e-3 * b.abs().max(1.0), "ray {i}: {a} against {b}");
                }
            }
        }
        assert!(met > 20, "only {met} rays meet a box");
    }
}
