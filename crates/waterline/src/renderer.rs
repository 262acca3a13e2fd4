//! The renderer: builds what a scene requires and records each frame in the
//! order of the paper's section 4.

use std::time::Instant;

use ash::vk;

use crate::error::{Error, Result};
use crate::frame::{place_objects, Frame};
use crate::gpu::commands::{label, CommandContext, Label};
use crate::gpu::readback::{read_float_image, read_float_image_level, FloatImage, Readback};
use crate::gpu::timestamps::Timestamps;
use crate::gpu::Gpu;
use crate::method::{Method, Shading};
use crate::passes::frame::{march_fixed_constants, march_origin, FrameInputs, ScenePass};
use crate::passes::fresnel::FresnelTable;
use crate::passes::geometry::SceneGeometry;
use crate::passes::objects::ObjectsPass;
use crate::passes::reflection::ReflectionPass;
use crate::passes::refraction::RefractionPass;
use crate::passes::screen_space::ScreenSpacePass;
use crate::passes::shared::{SharedResources, FRAMES_IN_FLIGHT};
use crate::passes::sky::SkyPass;
use crate::passes::targets::{RenderTarget, RenderTargetDesc};
use crate::passes::water::{WaterDraw, WaterInputs, WaterNeeds, WaterPass, WaterTarget};
use crate::passes::waves::WavesPass;
use crate::scene::Scene;
use crate::views::{MapLayout, MapScales, Views};

mod memory;
mod pass;
use memory::check_memory;
pub use pass::{Pass, PassTimes};

/// The largest diagonal of a frame's bounds, as a fraction of d_sky: the
/// water shader takes any d within 0.1 % of d_sky for the sky, so a frame's
/// distances must stay clear of it.
const SKY_MARGIN: f64 = 0.8;

/// A rendered colour target (linear RGB, in `layout`, sampled through
/// `view`) and the rectangle of it (x, y, width, height) that a window
/// shows in the same place.
#[derive(Clone, Copy, Debug)]
pub struct ColourSource {
    pub image: vk::Image,
    pub view: vk::ImageView,
    pub format: vk::Format,
    pub layout: vk::ImageLayout,
    pub extent: vk::Extent2D,
    pub rect: [u32; 4],
}

/// What a renderer is built with, besides the device and the scene (whose
/// `size` is the output size). Nothing here belongs to one frame.
#[derive(Clone, Debug, Default)]
pub struct RendererOptions {
    /// Also build the analysis output: per water pixel, what its lookup used.
    pub analysis: bool,
    /// Also build the benchmark's floor pipelines (`Shading::Floor`).
    pub floor: bool,
    /// Store d and s as 32-bit floats whatever the scene's size (by default
    /// 16-bit unless d_sky needs more).
    pub f32_distances: bool,
    /// Water pipelines made while the renderer is built; any other method's
    /// is made on its first frame.
    pub methods: Vec<Method>,
    /// The widest vertical field of view (radians) frames will use: the
    /// reflection map is sized for it. The scene's widest (along its
    /// camera path) when None.
    pub max_fov_y: Option<f64>,
    /// How many times each frame draws the water (0 and 1: once). The
    /// benchmark repeats it on fast GPUs, where one draw is too short for
    /// timestamps to resolve; the water pass's time is then per draw.
    pub water_repeats: u32,
    /// The maps' pixel counts as fractions of the output's (checked where
    /// they were made); by default 1 and 1.
    pub scales: MapScales,
}

/// What one frame cost and drew.
#[derive(Clone, Debug)]
pub struct FrameStats {
    /// The frame's number in submission order (from `submit`).
    pub id: u64,
    pub shading: Shading,
    /// Host time from submit until the host saw the frame finished,
    /// milliseconds (with frames in flight, that includes waiting behind
    /// the frames before it).
    pub wall_ms: f64,
    /// GPU time of each pass, milliseconds (analysis is 0 unless asked
    /// for; water is per draw when it is repeated; for the screen-space
    /// methods it includes the copy of the opaque scene, once).
    pub pass_ms: PassTimes,
    /// GPU time from the frame's first timestamp to its last, milliseconds.
    pub gpu_ms: f64,
    /// Triangles drawn into the reflection map, the refraction map and the
    /// main view (objects only; the water grid's, each of its draws and
    /// the sun's glint's among them, are `water_triangles`).
    pub reflection_triangles: u64,
    pub refraction_triangles: u64,
    pub main_triangles: u64,
    pub water_triangles: u64,
}

/// One frame in flight: its commands, fence and timestamps (its uniforms
/// are `SharedResources`'), and what is known of the frame submitted from
/// it until it is read back. Fields are declared in the order they are
/// destroyed.
struct FrameSlot {
    commands: CommandContext,
    timestamps: Timestamps,
    pending: Option<Pending>,
}

/// A submitted frame, until its fence is waited for.
struct Pending {
    id: u64,
    shading: Shading,
    submitted: Instant,
    triangles: [u64; 4],
}

/// GPU fields are declared in the order they are destroyed: each before
/// what it was made from or refers to. `Drop` first waits for the device.
pub struct Renderer {
    /// Kept for `read_colour`, made on its first call.
    colour_readback: std::cell::RefCell<Option<Readback>>,
    layout: MapLayout,
    /// Whether the benchmark's floor pipelines were built.
    floor: bool,
    /// The views of the last frame submitted.
    views: Views,
    scene: Scene,
    water_repeats: u32,
    next_id: u64,
    slots: Vec<FrameSlot>,
    sky: SkyPass,
    objects: ObjectsPass,
    water: WaterPass,
    /// Its copy of the opaque scene is sampled by `water`.
    screen_space: ScreenSpacePass,
    /// Drawn over `main_view`'s depth.
    analysis_view: Option<RenderTarget>,
    main_view: RenderTarget,
    fresnel: FresnelTable,
    waves: WavesPass,
    refraction: RefractionPass,
    reflection: ReflectionPass,
    shared: SharedResources,
    geometry: SceneGeometry,
    gpu: Gpu,
}

impl Renderer {
    /// A renderer for `scene`'s assets at its output size. Which camera,
    /// time, placement and lookup each frame shows is the frame's
    /// (`render`, `submit`).
    pub fn new(gpu: &Gpu, scene: &Scene, options: RendererOptions) -> Result<Renderer> {
        let scales = options.scales;
        let mut layout = match options.max_fov_y {
            Some(max_fov_y) => {
                if !(1.0..=170.0).contains(&max_fov_y.to_degrees()) {
                    return Err(Error::input(
                        &scene.path,
                        format!(
                            "the renderer's widest field of view ({:.1} deg) is outside 1..170",
                            max_fov_y.to_degrees()
                        ),
                    ));
                }
                MapLayout::new(scene, scene.size, max_fov_y, scales)?
            }
            None => MapLayout::for_scene(scene, scene.size, scales)?,
        };
        if options.f32_distances {
            layout.distance_format = vk::Format::R32G32B32A32_SFLOAT;
        }
        check_memory(gpu, scene, &layout, &options)?;
        // Until the first frame, the views are the scene camera's.
        let views = Views::for_camera(&layout, scene, &scene.camera)?;
        // If a part fails, those made before it drop and free themselves.
        let geometry = SceneGeometry::new(gpu, scene)?;
        let shared = SharedResources::new(gpu, *geometry.material_layout)?;
        let reflection = ReflectionPass::new(gpu, &layout, &shared, options.floor)?;
        // `layout.refraction_size`: one texel when nothing is below the water.
        let refraction = RefractionPass::new(gpu, &layout, &shared, options.floor)?;
        let waves = WavesPass::new(gpu, &scene.water)?;
        let fresnel = FresnelTable::new(gpu, scene.water.ior as f32)?;
        let main_view = RenderTarget::new(
            gpu,
            &RenderTargetDesc {
                name: "main view",
                extent: layout.output_size,
                colour_format: vk::Format::R16G16B16A16_SFLOAT,
                colour_layout: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                copied_depth: true,
            },
        )?;
        let analysis_view = if options.analysis { Some(analysis_target(gpu, &layout, &main_view)?) } else { None };
        let screen_space = ScreenSpacePass::new(gpu, &main_view)?;
        let mut water = WaterPass::new(
            gpu,
            &shared,
            &WaterInputs {
                reflection_map: &reflection.target.colour,
                refraction_map: &refraction.target.colour,
                normal_map: &waves.normal_map,
                slope_moments: &waves.slope_moments,
                reflection_mips: &reflection.mips,
                fresnel_table: &fresnel.image,
                opaque_colour: &screen_space.opaque_colour,
                opaque_depth: &screen_space.opaque_depth,
            },
            *main_view.render_pass,
            analysis_view.as_ref().map(|a| *a.render_pass),
            options.floor,
            march_fixed_constants(scene, march_origin(scene)),
            scene.water.wind_speed.is_some(),
        )?;
        for &method in &options.methods {
            water.prepare(gpu, WaterNeeds::of(method))?;
        }
        let objects = ObjectsPass::new(gpu, &shared, *main_view.render_pass, options.floor)?;
        let sky = SkyPass::new(gpu, &shared, *main_view.render_pass, options.floor)?;
        let mut slots = Vec::with_capacity(FRAMES_IN_FLIGHT);
        for slot in 0..FRAMES_IN_FLIGHT {
            slots.push(FrameSlot {
                commands: CommandContext::new(gpu, &format!("frame {slot} commands"))?,
                timestamps: Timestamps::new(gpu, &format!("frame {slot} timestamps"), Pass::RECORDED.len() as u32 + 1)?,
                pending: None,
            });
        }
        Ok(Renderer {
            colour_readback: std::cell::RefCell::new(None),
            layout,
            floor: options.floor,
            views,
            scene: scene.clone(),
            water_repeats: options.water_repeats.max(1),
            next_id: 0,
            slots,
            sky,
            objects,
            water,
            screen_space,
            analysis_view,
            main_view,
            fresnel,
            waves,
            refraction,
            reflection,
            shared,
            geometry,
            gpu: gpu.clone(),
        })
    }

    /// Renders `frame` and waits for it (and for any frame before it): its
    /// images can be read back when this returns.
    pub fn render(&mut self, gpu: &Gpu, frame: &Frame) -> Result<FrameStats> {
        let (id, _) = self.submit(gpu, frame)?;
        let finished = self.finish(gpu)?;
        finished.into_iter().find(|s| s.id == id).ok_or_else(|| Error::Unsupported("a frame went missing".into()))
    }

    /// Submits `frame` without waiting for it, and returns its id. With
    /// every slot in flight, it first waits for the oldest frame, whose
    /// stats it returns too. The frame is checked first: a camera, a
    /// placement or a method this renderer cannot show is an error, and
    /// nothing is submitted.
    pub fn submit(&mut self, gpu: &Gpu, frame: &Frame) -> Result<(u64, Option<FrameStats>)> {
        self.check(frame)?;
        let views = Views::for_camera(&self.layout, &self.scene, &frame.camera)?;
        let placements = place_objects(&self.scene, &frame.transforms)?;
        // d_sky was sized for the scene's bounds (twice their diagonal): a
        // frame may move objects as far as keeps every d and s, at most the
        // diagonal of the bounds of what it shows, well short of d_sky.
        let mut bounds = self.scene.bounds();
        for p in &placements {
            bounds.union(&p.bounds);
        }
        bounds.include(glam::DVec3::new(frame.camera.position.x, self.scene.water.height, frame.camera.position.z));
        let diagonal = (bounds.max - bounds.min).length();
        if diagonal > SKY_MARGIN * self.layout.sky_distance as f64 {
            return Err(Error::input(
                &self.scene.path,
                format!(
                    "a frame puts its camera and objects so far apart ({diagonal:.1} m across) that reflections could \
                     reach the sky distance the renderer was built with ({:.1} m, twice the scene's diagonal)",
                    self.layout.sky_distance
                ),
            ));
        }
        let inputs = FrameInputs::new(&self.scene, &views, &placements, frame);
        if let Shading::Lookup(method) = frame.lookup.shading {
            self.water.prepare(
                gpu,
                WaterNeeds {
                    method,
                    refraction: inputs.refraction,
                    waves: inputs.waves,
                    analyse_refraction: inputs.analyse_refraction,
                    moved: inputs.moved,
                },
            )?;
        }
        let slot = (self.next_id % FRAMES_IN_FLIGHT as u64) as usize;
        let retired = self.retire(gpu, slot)?;

        self.shared.select(slot);
        self.shared.write_uniforms(&inputs.uniforms)?;
        let cmd = self.slots[slot].commands.begin(gpu)?;
        self.record_frame(gpu, cmd, &self.slots[slot].timestamps, &inputs, frame.lookup.shading);
        let id = self.next_id;
        let pending = Pending {
            id,
            shading: frame.lookup.shading,
            submitted: Instant::now(),
            triangles: [
                self.geometry.triangles(inputs.draws(ScenePass::Reflection)),
                self.geometry.triangles(inputs.draws(ScenePass::Refraction)),
                self.geometry.triangles(inputs.draws(ScenePass::Main)),
                self.water_triangles(&inputs, frame.lookup.shading),
            ],
        };
        self.slots[slot].commands.submit(gpu)?;
        self.slots[slot].pending = Some(pending);
        self.next_id += 1;
        self.views = views;
        Ok((id, retired))
    }

    /// The frame's own numbers, and whether this renderer can shade it.
    fn check(&self, frame: &Frame) -> Result<()> {
        let lookup = &frame.lookup;
        let numbers = [
            ("time", frame.time as f64),
            ("typical constant", lookup.typical_k),
            ("global distance", lookup.global_distance as f64),
        ];
        for (what, value) in numbers {
            if !value.is_finite() {
                return Err(Error::input(&self.scene.path, format!("a frame's {what} is {value}: it must be finite")));
            }
        }
        if lookup.global_distance <= 0.0 {
            return Err(Error::input(
                &self.scene.path,
                format!("a frame's global distance is {} m: it must be positive", lookup.global_distance),
            ));
        }
        if lookup.shading == Shading::Floor && !self.floor {
            return Err(Error::InvalidParameter(
                "a frame asks for the benchmark's floor, which this renderer was built without (RendererOptions::floor)"
                    .into(),
            ));
        }
        Ok(())
    }

    /// Waits for every frame in flight; their stats, oldest first.
    pub fn finish(&mut self, gpu: &Gpu) -> Result<Vec<FrameStats>> {
        let mut order: Vec<usize> = (0..self.slots.len()).filter(|&i| self.slots[i].pending.is_some()).collect();
        order.sort_by_key(|&i| self.slots[i].pending.as_ref().map(|p| p.id));
        let mut stats = Vec::new();
        for slot in order {
            stats.extend(self.retire(gpu, slot)?);
        }
        Ok(stats)
    }

    /// Waits for the frame in flight in `slot`, if any, and reads its timestamps.
    fn retire(&mut self, gpu: &Gpu, slot: usize) -> Result<Option<FrameStats>> {
        if self.slots[slot].pending.is_none() {
            return Ok(None);
        }
        // The frame stays pending until its fence is seen, so that a failed
        // wait does not let the slot be reused under it.
        self.slots[slot].commands.wait(gpu)?;
        let Some(pending) = self.slots[slot].pending.take() else { return Ok(None) };
        let wall_ms = pending.submitted.elapsed().as_secs_f64() * 1e3;
        let stamps = self.slots[slot].timestamps.read_ms(gpu)?;
        let mut pass_ms = PassTimes::default();
        for pass in Pass::RECORDED {
            let at = pass.timestamp() as usize;
            pass_ms[pass] = stamps[at] - stamps[at - 1];
        }
        pass_ms[Pass::Water] /= self.water_repeats as f64;
        let [reflection_triangles, refraction_triangles, main_triangles, water_triangles] = pending.triangles;
        Ok(Some(FrameStats {
            id: pending.id,
            shading: pending.shading,
            wall_ms,
            pass_ms,
            gpu_ms: stamps[Pass::RECORDED.len()] - stamps[0],
            reflection_triangles,
            refraction_triangles,
            main_triangles,
            water_triangles,
        }))
    }

    /// The views of the last frame submitted (the scene camera's before any).
    pub fn views(&self) -> &Views {
        &self.views
    }

    /// What the renderer was built with: target sizes, d_sky, the distance format.
    pub fn layout(&self) -> &MapLayout {
        &self.layout
    }

    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The methods whose water pipelines have been made so far.
    pub fn prepared_methods(&self) -> Vec<Method> {
        self.water.prepared()
    }

    /// The water grid's triangles the main view draws for `inputs`: the
    /// water pass's repeats, and the sun's glint's draw where there is one.
    fn water_triangles(&self, inputs: &FrameInputs, shading: Shading) -> u64 {
        self.geometry.water_triangles() * self.water.main_view_draws(inputs, shading, self.water_repeats) as u64
    }

    /// One frame, as section 4 of the paper lists it. Each step is recorded
    /// inside a debug label of its name, which a capture shows (`frame
    /// (dbs)` > `reflection map`, ..., `main view` > `water surface (dbs)`).
    fn record_frame(
        &self,
        gpu: &Gpu,
        cmd: vk::CommandBuffer,
        timestamps: &Timestamps,
        frame: &FrameInputs,
        shading: Shading,
    ) {
        let (shared, geometry) = (&self.shared, &self.geometry);
        let floor = shading == Shading::Floor;
        let _frame = Label::begin(gpu, cmd, format_args!("frame ({shading})"));
        timestamps.reset(gpu, cmd);
        timestamps.write(gpu, cmd, 0);

        // 1. The water clip plane is in `frame.uniforms` (FrameInputs::new),
        //    shared by the passes below.
        // 2. The reflection map: mirrored scene above the water, wider field
        //    of view, the distance d in alpha.
        label(gpu, cmd, "reflection map", || self.reflection.record(gpu, cmd, frame, shared, geometry, floor));
        //    For filtered waves that blur it by the slopes (`lean`,
        //    `lean-aniso`), its colour's mip chain (the screen-space methods
        //    read their own reflection, unblurred).
        if frame.waves.blurs_reflection() && !floor && !is_screen_space(shading) {
            label(gpu, cmd, "reflection mips", || self.reflection.record_mips(gpu, cmd));
        }
        timestamps.write(gpu, cmd, Pass::Reflection.timestamp());
        // 3. The refraction map: the scene below the water, s in alpha.
        label(gpu, cmd, "refraction map", || self.refraction.record(gpu, cmd, frame, shared, geometry, floor));
        timestamps.write(gpu, cmd, Pass::Refraction.timestamp());
        // 4. The normal map, from the height map animated at this time
        //    (labelled `waves: height map` and `waves: normal map`), and for
        //    filtered waves the slope moments' mip chain.
        self.waves.record(gpu, cmd, frame.time, frame.waves.filters() && !floor);
        timestamps.write(gpu, cmd, Pass::Waves.timestamp());

        // 5. The rest of the scene, 6. the water surface with the chosen
        //    lookup, 7. the sky where nothing was drawn, in the main view
        //    (the paper draws the water first). The objects go first so that
        //    the water is depth-tested against them: no water fragment is
        //    shaded where an object hides it. The picture is the one the
        //    paper's order draws: the water's test (greater or equal) passes
        //    at a tie with an object, where the objects' (greater) failed
        //    against the water drawn first. The objects and the sky are one
        //    render pass and the water a second (`passes/screen_space.rs`):
        //    the screen-space methods sample a copy of the first's colour and
        //    depth, and every method's water pass is timed on its own.
        //    Lavapipe bins a render pass's draws and rasterizes them at its
        //    end, so a timestamp between two draws of one pass does not
        //    divide their costs: with the water in the objects' pass, the
        //    objects' interval took the water's time too (docs/method.md).
        let sky = frame.uniforms.sky_horizon;
        let screen_space = is_screen_space(shading);
        let main_view = Label::begin(gpu, cmd, "main view");
        self.main_view.begin(gpu, cmd, [sky[0], sky[1], sky[2], 1.0]);
        label(gpu, cmd, "main view: objects", || self.objects.record(gpu, cmd, frame, shared, geometry, floor));
        timestamps.write(gpu, cmd, Pass::Objects.timestamp());
        let draw_water = || {
            let _water = match self.water_repeats {
                1 => Label::begin(gpu, cmd, format_args!("water surface ({shading})")),
                n => Label::begin(gpu, cmd, format_args!("water surface ({shading}) x{n}")),
            };
            let draw = WaterDraw { shading, target: WaterTarget::MainView, repeats: self.water_repeats };
            self.water.record(gpu, cmd, shared, geometry, frame, draw);
        };
        label(gpu, cmd, "main view: sky", || self.sky.record(gpu, cmd, shared, floor));
        self.main_view.end(gpu, cmd);
        drop(main_view);
        timestamps.write(gpu, cmd, Pass::Sky.timestamp());
        if screen_space {
            label(gpu, cmd, "opaque scene copy", || self.screen_space.record_copy(gpu, cmd, &self.main_view));
        } else {
            self.screen_space.record_handoff(gpu, cmd, &self.main_view);
        }
        let _water_view = Label::begin(gpu, cmd, "main view: water over the opaque scene");
        self.screen_space.begin_water(gpu, cmd, &self.main_view);
        draw_water();
        self.main_view.end(gpu, cmd);
        timestamps.write(gpu, cmd, Pass::Water.timestamp());

        // Analysis: what each water pixel's lookup used, over the main depth.
        if let Some(analysis) = &self.analysis_view {
            let _analysis = Label::begin(gpu, cmd, format_args!("analysis output ({shading})"));
            analysis.begin(gpu, cmd, [0.0; 4]);
            let draw = WaterDraw { shading, target: WaterTarget::Analysis, repeats: 1 };
            self.water.record(gpu, cmd, shared, geometry, frame, draw);
            analysis.end(gpu, cmd);
        }
        timestamps.write(gpu, cmd, Pass::Analysis.timestamp());
    }

    /// The last frame's image (linear RGB in rgb).
    /// The last frame's colour target, for a window to show once the frame
    /// has finished (`render` or `finish`): linear RGB, left in the layout
    /// given; `rect` (x, y, width, height) is the part to show.
    pub fn colour_source(&self, rect: [u32; 4]) -> ColourSource {
        let colour = &self.main_view.colour;
        ColourSource {
            image: colour.image,
            view: colour.view,
            format: colour.format,
            layout: self.main_view.colour_layout,
            extent: colour.extent,
            rect,
        }
    }

    pub fn read_colour(&self, gpu: &Gpu) -> Result<FloatImage> {
        let colour = &self.main_view.colour;
        let mut readback = self.colour_readback.borrow_mut();
        if readback.is_none() {
            *readback = Some(Readback::new(gpu, colour)?);
        }
        let bytes = readback.as_ref().expect("made above").read(gpu, colour, self.main_view.colour_layout)?;
        Ok(FloatImage::from_bytes(&colour.name, colour.extent.width, colour.extent.height, colour.format, &bytes)?)
    }

    /// The last frame's analysis image: per water pixel (uv.x, uv.y, d at
    /// uv, d at the unperturbed uv0), for the screen-space methods what
    /// their rows in `method_table.rs` say; zero where no water shows.
    pub fn read_analysis(&self, gpu: &Gpu) -> Result<Option<FloatImage>> {
        Ok(self.analysis_view.as_ref().map(|a| read_float_image(gpu, &a.colour, a.colour_layout)).transpose()?)
    }

    pub fn read_reflection_map(&self, gpu: &Gpu) -> Result<FloatImage> {
        Ok(read_float_image(gpu, &self.reflection.target.colour, self.reflection.target.colour_layout)?)
    }

    pub fn read_refraction_map(&self, gpu: &Gpu) -> Result<FloatImage> {
        Ok(read_float_image(gpu, &self.refraction.target.colour, self.refraction.target.colour_layout)?)
    }

    pub fn read_normal_map(&self, gpu: &Gpu) -> Result<FloatImage> {
        Ok(read_float_image(gpu, &self.waves.normal_map, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL)?)
    }

    /// Mip level `level` of the slope moments (`WavesPass::slope_moments`).
    pub fn read_slope_moments(&self, gpu: &Gpu, level: u32) -> Result<FloatImage> {
        let image = &self.waves.slope_moments;
        Ok(read_float_image_level(gpu, image, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL, level)?)
    }

    /// The slope moments' mip levels.
    pub fn slope_moment_levels(&self) -> u32 {
        self.waves.slope_moments.mip_levels
    }

    /// The height map: per rest position on the tile, (dx, height, dz),
    /// the water point's displacement (dx = dz = 0 unless the water is
    /// displaced with choppiness).
    pub fn read_height_map(&self, gpu: &Gpu) -> Result<FloatImage> {
        Ok(read_float_image(gpu, &self.waves.height_map, vk::ImageLayout::GENERAL)?)
    }

    pub fn read_fresnel_table(&self, gpu: &Gpu) -> Result<FloatImage> {
        Ok(read_float_image(gpu, &self.fresnel.image, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL)?)
    }
}

impl Drop for Renderer {
    fn drop(&mut self) {
        // The last frame may still be in flight if its submission failed
        // half way; the fields free themselves once the device is idle.
        let _ = self.gpu.wait_idle();
    }
}

/// The analysis image: RGBA32F, drawn over the main view's depth.
fn analysis_target(gpu: &Gpu, layout: &MapLayout, main_view: &RenderTarget) -> Result<RenderTarget> {
    RenderTarget::with_shared_depth(
        gpu,
        &RenderTargetDesc {
            name: "analysis view",
            extent: layout.output_size,
            colour_format: vk::Format::R32G32B32A32_SFLOAT,
            colour_layout: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            copied_depth: false,
        },
        main_view,
    )
}

/// Whether `shading` draws the main view the screen-space methods' way.
fn is_screen_space(shading: Shading) -> bool {
    matches!(shading, Shading::Lookup(method) if method.row().screen_space)
}
