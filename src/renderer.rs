//! The renderer: builds what a scene requires and records each frame in the
//! order of the paper's section 4.

use ash::vk;

use crate::error::Result;
use crate::gpu::commands::CommandContext;
use crate::gpu::readback::{read_float_image, FloatImage};
use crate::gpu::timestamps::Timestamps;
use crate::gpu::Gpu;
use crate::method::{Method, Shading};
use crate::passes::frame::{FrameInputs, ScenePass};
use crate::passes::fresnel::FresnelTable;
use crate::passes::geometry::SceneGeometry;
use crate::passes::objects::ObjectsPass;
use crate::passes::reflection::ReflectionPass;
use crate::passes::refraction::RefractionPass;
use crate::passes::shared::SharedResources;
use crate::passes::sky::SkyPass;
use crate::passes::targets::{RenderTarget, RenderTargetDesc};
use crate::passes::water::{march_constants, WaterInputs, WaterPass};
use crate::passes::waves::WavesPass;
use crate::scene::Scene;
use crate::views::Views;

/// The GPU passes a frame times, in order.
pub const PASS_NAMES: [&str; 7] = ["reflection", "refraction", "waves", "water", "objects", "sky", "analysis"];

/// `Method::Global`'s distance unless set: engines that use one distance
/// choose it by eye; `waterline tradeoff` sets it to the scene's median d.
pub const DEFAULT_GLOBAL_DISTANCE: f32 = 10.0;

#[derive(Clone, Copy, Debug, Default)]
pub struct RendererOptions {
    /// Also build the analysis output: per water pixel, what its lookup used.
    pub analysis: bool,
    /// Also build the benchmark's floor pipelines (`Shading::Floor`).
    pub floor: bool,
    /// Store d and s as 32-bit floats whatever the scene's size (by default
    /// 16-bit unless d_sky needs more).
    pub f32_distances: bool,
}

/// What one frame cost and drew.
#[derive(Clone, Debug)]
pub struct FrameStats {
    /// Host time from submit to fence, milliseconds.
    pub wall_ms: f64,
    /// GPU time of each pass of `PASS_NAMES`, milliseconds (analysis is 0
    /// unless asked for). Their sum is `gpu_ms`.
    pub pass_ms: [f64; 7],
    /// GPU time from the frame's first timestamp to its last, milliseconds.
    pub gpu_ms: f64,
    /// Triangles drawn into the reflection map, the refraction map and the
    /// main view (objects only; the water grid is `water_triangles`).
    pub reflection_triangles: u64,
    pub refraction_triangles: u64,
    pub main_triangles: u64,
    pub water_triangles: u64,
}

/// GPU fields are declared in the order they are destroyed: each before
/// what it was made from or refers to. `Drop` first waits for the device.
pub struct Renderer {
    pub views: Views,
    /// The one distance `Method::Global` assumes for every reflection.
    pub global_distance: f32,
    scene: Scene,
    commands: CommandContext,
    timestamps: Timestamps,
    sky: SkyPass,
    objects: ObjectsPass,
    water: WaterPass,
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
    pub fn new(gpu: &Gpu, scene: &Scene, options: RendererOptions) -> Result<Renderer> {
        let mut views = Views::new(scene)?;
        if options.f32_distances {
            views.distance_format = vk::Format::R32G32B32A32_SFLOAT;
        }
        // If a part fails, those made before it drop and free themselves.
        let geometry = SceneGeometry::new(gpu, scene)?;
        let shared = SharedResources::new(gpu, *geometry.material_layout)?;
        let reflection = ReflectionPass::new(gpu, &views, &shared, options.floor)?;
        let anything_below = scene.objects.iter().any(|o| o.bounds.min.y < scene.water.height);
        let refraction = RefractionPass::new(gpu, &views, &shared, anything_below, options.floor)?;
        let waves = WavesPass::new(gpu, &scene.water)?;
        let fresnel = FresnelTable::new(gpu, scene.water.ior as f32)?;
        let main_view = RenderTarget::new(
            gpu,
            &RenderTargetDesc {
                name: "main view",
                extent: views.output_size,
                colour_format: vk::Format::R16G16B16A16_SFLOAT,
                colour_layout: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            },
        )?;
        let analysis_view = if options.analysis { Some(analysis_target(gpu, &views, &main_view)?) } else { None };
        let water = WaterPass::new(
            gpu,
            &shared,
            &WaterInputs {
                reflection_map: &reflection.target.colour,
                refraction_map: &refraction.target.colour,
                normal_map: &waves.normal_map,
                fresnel_table: &fresnel.image,
            },
            *main_view.render_pass,
            analysis_view.as_ref().map(|a| *a.render_pass),
            options.floor,
            &march_constants(scene, &views),
        )?;
        let objects = ObjectsPass::new(gpu, &shared, *main_view.render_pass, options.floor)?;
        let sky = SkyPass::new(gpu, &shared, *main_view.render_pass, options.floor)?;
        let commands = CommandContext::new(gpu, "frame commands")?;
        let timestamps = Timestamps::new(gpu, "frame timestamps", PASS_NAMES.len() as u32 + 1)?;
        Ok(Renderer {
            views,
            global_distance: DEFAULT_GLOBAL_DISTANCE,
            scene: scene.clone(),
            commands,
            timestamps,
            sky,
            objects,
            water,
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

    /// Renders one frame with `method` at `time` seconds and waits for it.
    pub fn render(&mut self, gpu: &Gpu, method: Method, time: f32) -> Result<FrameStats> {
        self.render_shaded(gpu, Shading::Lookup(method), time)
    }

    /// Renders one frame with `shading` (a lookup method, or the benchmark's
    /// floor when the renderer was built with it) and waits for it.
    pub fn render_shaded(&mut self, gpu: &Gpu, shading: Shading, time: f32) -> Result<FrameStats> {
        let frame = FrameInputs::new(&self.scene, &self.views, &self.geometry.water_chunks, time, self.global_distance);
        self.shared.write_uniforms(&frame.uniforms)?;
        let cmd = self.commands.begin(gpu)?;
        self.record_frame(gpu, cmd, &frame, shading);
        let wall_seconds = self.commands.submit_and_wait(gpu)?;
        let stamps = self.timestamps.read_ms(gpu)?;
        let mut pass_ms = [0.0; PASS_NAMES.len()];
        for (i, ms) in pass_ms.iter_mut().enumerate() {
            *ms = stamps[i + 1] - stamps[i];
        }
        Ok(FrameStats {
            wall_ms: wall_seconds * 1e3,
            pass_ms,
            gpu_ms: stamps[PASS_NAMES.len()] - stamps[0],
            reflection_triangles: self.geometry.triangles(frame.draws(ScenePass::Reflection)),
            refraction_triangles: self.geometry.triangles(frame.draws(ScenePass::Refraction)),
            main_triangles: self.geometry.triangles(frame.draws(ScenePass::Main)),
            water_triangles: self.geometry.water_triangles(&frame.water_chunks),
        })
    }

    /// One frame, as section 4 of the paper lists it.
    fn record_frame(&self, gpu: &Gpu, cmd: vk::CommandBuffer, frame: &FrameInputs, shading: Shading) {
        let (shared, geometry) = (&self.shared, &self.geometry);
        let floor = shading == Shading::Floor;
        self.timestamps.reset(gpu, cmd);
        self.timestamps.write(gpu, cmd, 0);

        // 1. The water clip plane is in `frame.uniforms` (FrameInputs::new),
        //    shared by the passes below.
        // 2. The reflection map: mirrored scene above the water, wider field
        //    of view, the distance d in alpha.
        self.reflection.record(gpu, cmd, frame, shared, geometry, floor);
        self.timestamps.write(gpu, cmd, 1);
        // 3. The refraction map: the scene below the water, s in alpha.
        self.refraction.record(gpu, cmd, frame, shared, geometry, floor);
        self.timestamps.write(gpu, cmd, 2);
        // 4. The normal map, from the height map animated at this time.
        self.waves.record(gpu, cmd, frame.time);
        self.timestamps.write(gpu, cmd, 3);

        // 5. The water surface with the chosen lookup, then 6. the rest of the
        //    scene and the sky around it, in the main view.
        let sky = frame.uniforms.sky_horizon;
        self.main_view.begin(gpu, cmd, [sky[0], sky[1], sky[2], 1.0]);
        self.water.record(gpu, cmd, shared, geometry, &frame.water_chunks, shading, false);
        self.timestamps.write(gpu, cmd, 4);
        self.objects.record(gpu, cmd, frame, shared, geometry, floor);
        self.timestamps.write(gpu, cmd, 5);
        self.sky.record(gpu, cmd, shared, floor);
        self.main_view.end(gpu, cmd);
        self.timestamps.write(gpu, cmd, 6);

        // Analysis: what each water pixel's lookup used, over the main depth.
        if let Some(analysis) = &self.analysis_view {
            analysis.begin(gpu, cmd, [0.0; 4]);
            self.water.record(gpu, cmd, shared, geometry, &frame.water_chunks, shading, true);
            analysis.end(gpu, cmd);
        }
        self.timestamps.write(gpu, cmd, 7);
    }

    /// The last frame's image (linear RGB in rgb).
    pub fn read_colour(&self, gpu: &Gpu) -> Result<FloatImage> {
        read_float_image(gpu, &self.main_view.colour, self.main_view.colour_layout)
    }

    /// The last frame's analysis image: per water pixel (uv.x, uv.y, d at
    /// uv, d at the unperturbed uv0); zero where no water shows.
    pub fn read_analysis(&self, gpu: &Gpu) -> Result<Option<FloatImage>> {
        self.analysis_view.as_ref().map(|a| read_float_image(gpu, &a.colour, a.colour_layout)).transpose()
    }

    pub fn read_reflection_map(&self, gpu: &Gpu) -> Result<FloatImage> {
        read_float_image(gpu, &self.reflection.target.colour, self.reflection.target.colour_layout)
    }

    pub fn read_refraction_map(&self, gpu: &Gpu) -> Result<FloatImage> {
        read_float_image(gpu, &self.refraction.target.colour, self.refraction.target.colour_layout)
    }

    pub fn read_normal_map(&self, gpu: &Gpu) -> Result<FloatImage> {
        read_float_image(gpu, &self.waves.normal_map, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL)
    }

    pub fn read_height_map(&self, gpu: &Gpu) -> Result<FloatImage> {
        read_float_image(gpu, &self.waves.height_map, vk::ImageLayout::GENERAL)
    }

    pub fn read_fresnel_table(&self, gpu: &Gpu) -> Result<FloatImage> {
        read_float_image(gpu, &self.fresnel.image, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL)
    }

    /// Sets the typical method's constant for the frames that follow.
    pub fn set_typical_k(&mut self, k: f64) {
        self.scene.water.typical_k = k;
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
fn analysis_target(gpu: &Gpu, views: &Views, main_view: &RenderTarget) -> Result<RenderTarget> {
    RenderTarget::with_shared_depth(
        gpu,
        &RenderTargetDesc {
            name: "analysis view",
            extent: views.output_size,
            colour_format: vk::Format::R32G32B32A32_SFLOAT,
            colour_layout: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
        },
        main_view,
    )
}
