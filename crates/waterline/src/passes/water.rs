//! Section 4, step 5: the water surface. One pipeline per lookup method
//! (and one per method for the analysis output), all reading the reflection
//! map, the refraction map, the normal map and the Fresnel table. A
//! pipeline is made when a method is first used (or when the renderer is
//! built, for the methods a command names), never for methods not used.

use std::collections::HashMap;

use ash::vk;

use super::geometry::SceneGeometry;
use super::shared::{self, SharedResources};
use crate::error::{Error, Result};
use crate::gpu::descriptors::{self, Resource};
use crate::gpu::pipeline::{self, GraphicsPipelineDesc, VertexLayout};
use crate::gpu::{image, Gpu, Image, Owned};
use crate::method::{self, Method, Refraction, Shading, WaveFilter};
use crate::passes::frame::{FrameInputs, MARCH_CONSTANTS};
use crate::shaders::water_bindings::WaterBinding;

/// The images the water shader samples.
pub struct WaterInputs<'a> {
    pub reflection_map: &'a Image,
    pub refraction_map: &'a Image,
    pub normal_map: &'a Image,
    /// The slope moments' and the reflection map's mip chains, for the
    /// filtered waves.
    pub slope_moments: &'a Image,
    pub reflection_mips: &'a Image,
    pub fresnel_table: &'a Image,
    /// Copies of the main view's objects and sky, and of its depth, for the
    /// screen-space methods.
    pub opaque_colour: &'a Image,
    pub opaque_depth: &'a Image,
}

/// The anisotropy `lean-aniso` reads the reflection with, where the device
/// offers it (`lean` reads at an explicit level, isotropic).
pub const REFLECTION_ANISOTROPY: f32 = 16.0;

/// What a water draw writes: the shaded water, or into the analysis image
/// what the reflection lookup used, or what the refraction lookup used.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum WaterOutput {
    Shade,
    ReflectionAnalysis,
    RefractionAnalysis,
}

/// A pipeline that draws the water grid with `fragment`: depth-tested
/// (greater or equal, reverse Z) and written, both faces, replacing the
/// colour; the glint and the screen-space methods change what differs.
fn grid_pipeline<'a>(
    name: &'a str,
    fragment: &str,
    layout: vk::PipelineLayout,
    render_pass: vk::RenderPass,
) -> Result<GraphicsPipelineDesc<'a>> {
    Ok(GraphicsPipelineDesc {
        name,
        vertex_shader: super::shared::shader("water.vert")?,
        fragment_shader: super::shared::shader(fragment)?,
        vertex_layout: VertexLayout::WaterGrid,
        layout,
        render_pass,
        cull_mode: vk::CullModeFlags::NONE,
        front_face: vk::FrontFace::COUNTER_CLOCKWISE,
        depth_write: true,
        depth_compare: vk::CompareOp::GREATER_OR_EQUAL,
        fragment_constants: &[],
        additive: false,
    })
}

/// The water pipelines a frame needs (`WaterPass::prepare`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WaterNeeds {
    pub method: Method,
    pub refraction: Refraction,
    pub waves: WaveFilter,
    /// The analysis output reports the refraction lookup rather than the
    /// reflection's.
    pub analyse_refraction: bool,
    /// Objects stand elsewhere than the scene places them: the methods that
    /// read the boxes around them need the variant that does.
    pub moved: bool,
}

impl WaterNeeds {
    /// `method` with the default refraction lookup and wave filter, the
    /// reflection's analysis, nothing moved: what a renderer makes up front.
    pub fn of(method: Method) -> WaterNeeds {
        WaterNeeds {
            method,
            refraction: Refraction::default(),
            waves: WaveFilter::default(),
            analyse_refraction: false,
            moved: false,
        }
    }
}

/// Where `WaterPass::record` draws the water.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WaterTarget {
    /// Shaded, into the main view, with the sun's glint over it.
    MainView,
    /// Into the analysis output: what each pixel's lookup used.
    Analysis,
}

/// One `WaterPass::record`: the shading, the target and how many times the
/// grid is drawn (the benchmark's repeats; the glint once).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WaterDraw {
    pub shading: Shading,
    pub target: WaterTarget,
    pub repeats: u32,
}

/// Fields are declared in the order they are destroyed: dependents first.
/// Fields named `_x` are held only to be freed with the pass.
pub struct WaterPass {
    /// Each pipeline made so far, by what it was made of.
    pipelines: HashMap<Variant, Owned<vk::Pipeline>>,
    /// The benchmark's floor: the water drawn with a constant colour.
    floor: Option<Owned<vk::Pipeline>>,
    /// Whether the scene has a sun glint, and its pipeline per wave filter
    /// made so far (`glint.frag`, drawn over the shaded water).
    glint: bool,
    glint_pipelines: HashMap<WaveFilter, Owned<vk::Pipeline>>,
    layout: Owned<vk::PipelineLayout>,
    /// The march's fixed boxes (`frame::march_fixed_constants`), for the
    /// modules that declare specialization constants.
    fixed_boxes: [f32; MARCH_CONSTANTS],
    /// The render passes the pipelines are made for (owned by their targets).
    main_pass: vk::RenderPass,
    analysis_pass: Option<vk::RenderPass>,
    set: vk::DescriptorSet,
    _pool: Owned<vk::DescriptorPool>,
    _set_layout: Owned<vk::DescriptorSetLayout>,
    _clamp_sampler: Owned<vk::Sampler>,
    _repeat_sampler: Owned<vk::Sampler>,
    _nearest_sampler: Owned<vk::Sampler>,
    _repeat_mip_sampler: Owned<vk::Sampler>,
    _clamp_mip_sampler: Owned<vk::Sampler>,
    _anisotropic_sampler: Owned<vk::Sampler>,
}

/// What a water pipeline is made of: the reflection analysis reads no
/// refraction (its key has the default), and the refraction analysis is
/// DBS's shader with no wave filter whatever the frame's.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct Variant {
    method: Method,
    refraction: Refraction,
    waves: WaveFilter,
    output: WaterOutput,
    /// Whether it reads the boxes around what a frame moved.
    moved: bool,
}

impl Variant {
    fn new(method: Method, refraction: Refraction, waves: WaveFilter, output: WaterOutput, moved: bool) -> Variant {
        let (method, refraction, waves) = match output {
            WaterOutput::Shade => (method, refraction, waves),
            WaterOutput::ReflectionAnalysis => (method, Refraction::default(), waves),
            WaterOutput::RefractionAnalysis => (Method::DBS, refraction, WaveFilter::default()),
        };
        Variant { method, refraction, waves, output, moved }
    }

    fn module(&self) -> String {
        match self.output {
            WaterOutput::Shade => method::shading_module(self.method, self.refraction, self.waves),
            WaterOutput::ReflectionAnalysis => method::analysis_module(self.method, self.waves),
            WaterOutput::RefractionAnalysis => self.refraction.analysis_shader(),
        }
    }

    /// The pipeline's debug name.
    fn name(&self) -> String {
        let mut name = format!("water {}", self.method);
        if self.refraction != Refraction::default() {
            name.push_str(&format!(" ({} refraction)", self.refraction));
        }
        if self.waves != WaveFilter::default() {
            name.push_str(&format!(" ({} waves)", self.waves));
        }
        name.push_str(match self.output {
            WaterOutput::Shade => "",
            WaterOutput::ReflectionAnalysis => " analysis",
            WaterOutput::RefractionAnalysis => " refraction analysis",
        });
        if self.moved {
            name.push_str(" (moved objects)");
        }
        name + " pipeline"
    }
}

impl WaterPass {
    /// `main_pass` is the render pass of the shaded image, `analysis_pass`
    /// that of the analysis image, when one is wanted; `glint`: whether the
    /// scene has a sun glint to draw over the shaded water.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        gpu: &Gpu,
        shared: &SharedResources,
        inputs: &WaterInputs,
        main_pass: vk::RenderPass,
        analysis_pass: Option<vk::RenderPass>,
        with_floor: bool,
        fixed_boxes: [f32; MARCH_CONSTANTS],
        glint: bool,
    ) -> Result<WaterPass> {
        let fragment = vk::ShaderStageFlags::FRAGMENT;
        let sampled = vk::DescriptorType::COMBINED_IMAGE_SAMPLER;
        let bindings = WaterBinding::ALL.map(|b| (b.binding(), sampled, fragment));
        let set_layout = descriptors::set_layout(gpu, "water set layout", &bindings)?;
        let layout =
            pipeline::pipeline_layout(gpu, "water pipeline layout", &[*shared.frame_layout, *set_layout], 0, fragment)?;
        let pool = descriptors::pool(gpu, "water descriptor pool", 1, &bindings)?;
        let set = descriptors::allocate(gpu, *pool, *set_layout, "water set")?;
        let clamp_sampler = image::create_sampler(
            gpu,
            "clamped linear sampler",
            vk::Filter::LINEAR,
            vk::SamplerAddressMode::CLAMP_TO_EDGE,
        )?;
        let repeat_sampler =
            image::create_sampler(gpu, "repeating linear sampler", vk::Filter::LINEAR, vk::SamplerAddressMode::REPEAT)?;
        let nearest_sampler = image::create_sampler(
            gpu,
            "clamped nearest sampler",
            vk::Filter::NEAREST,
            vk::SamplerAddressMode::CLAMP_TO_EDGE,
        )?;
        // The slope moments are read trilinearly, as LEAN mapping reads them;
        // the reflection's mip chain at an explicit level (`lean`) or
        // anisotropically along the slope lobe (`lean-aniso`), where the
        // device can.
        // An anisotropic sampler is not used for the explicit level: lavapipe
        // still stretches such a read along the implicit derivatives, which
        // jump where the lookup does (harbor's near water was blurred flat).
        let repeat_mip_sampler =
            image::create_mip_sampler(gpu, "repeating trilinear sampler", vk::SamplerAddressMode::REPEAT, 1.0)?;
        let clamp_mip_sampler =
            image::create_mip_sampler(gpu, "clamped trilinear sampler", vk::SamplerAddressMode::CLAMP_TO_EDGE, 1.0)?;
        let anisotropic_sampler = image::create_mip_sampler(
            gpu,
            "clamped anisotropic sampler",
            vk::SamplerAddressMode::CLAMP_TO_EDGE,
            REFLECTION_ANISOTROPY,
        )?;
        let read = vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL;
        use WaterBinding::*;
        descriptors::write(
            gpu,
            set,
            &[
                (ReflectionMap, Resource::Sampled(inputs.reflection_map.view, *clamp_sampler, read)),
                (RefractionMap, Resource::Sampled(inputs.refraction_map.view, *clamp_sampler, read)),
                (NormalMap, Resource::Sampled(inputs.normal_map.view, *repeat_sampler, read)),
                (FresnelTable, Resource::Sampled(inputs.fresnel_table.view, *clamp_sampler, read)),
                (ReflectionDistance, Resource::Sampled(inputs.reflection_map.view, *nearest_sampler, read)),
                (RefractionPath, Resource::Sampled(inputs.refraction_map.view, *nearest_sampler, read)),
                // Read by the screen-space methods only (`passes/screen_space.rs`).
                (OpaqueColour, Resource::Sampled(inputs.opaque_colour.view, *nearest_sampler, read)),
                (OpaqueDepth, Resource::Sampled(inputs.opaque_depth.view, *nearest_sampler, read)),
                // Read by the filtered waves only (`WaveFilter`).
                (SlopeMoments, Resource::Sampled(inputs.slope_moments.view, *repeat_mip_sampler, read)),
                (ReflectionMips, Resource::Sampled(inputs.reflection_mips.view, *clamp_mip_sampler, read)),
                (ReflectionMipsAnisotropic, Resource::Sampled(inputs.reflection_mips.view, *anisotropic_sampler, read)),
            ]
            .map(|(binding, resource)| (binding.binding(), resource)),
        );
        let floor = if with_floor {
            Some(pipeline::graphics_pipeline(
                gpu,
                &grid_pipeline("water pipeline (floor)", shared::FLOOR_FRAGMENT_SHADER, *layout, main_pass)?,
            )?)
        } else {
            None
        };
        Ok(WaterPass {
            pipelines: HashMap::new(),
            floor,
            glint,
            glint_pipelines: HashMap::new(),
            layout,
            fixed_boxes,
            main_pass,
            analysis_pass,
            set,
            _pool: pool,
            _set_layout: set_layout,
            _clamp_sampler: clamp_sampler,
            _repeat_sampler: repeat_sampler,
            _nearest_sampler: nearest_sampler,
            _repeat_mip_sampler: repeat_mip_sampler,
            _clamp_mip_sampler: clamp_mip_sampler,
            _anisotropic_sampler: anisotropic_sampler,
        })
    }

    /// Makes the pipeline of `method` with `refraction` and `waves` (and
    /// its analysis variant when the renderer has the analysis output)
    /// unless it was made before (the analysis variant of the refraction
    /// lookup with `analyse_refraction`, of the reflection lookup
    /// otherwise); with `moved`, the variant that also reads the boxes
    /// around objects a frame moved (the same as the other for a method
    /// without boxes).
    pub fn prepare(&mut self, gpu: &Gpu, needs: WaterNeeds) -> Result<()> {
        let WaterNeeds { method, refraction, waves, analyse_refraction, moved } = needs;
        // The main view keeps the nearest surface (reverse Z), and its depth
        // test passes at equal depth so that a repeated draw (`bench
        // --water-repeats`) shades again rather than failing it; the water
        // grid never covers a pixel twice in one draw. The objects are drawn
        // before the water, so that no water fragment passes where an
        // object stands in front of it. The analysis image is drawn over
        // the main pass's depth: the water shows where its own depth is at
        // least what the main pass kept (for the screen-space methods,
        // whose water writes no depth, the opaque scene's: the same pixels).
        if self.glint && !self.glint_pipelines.contains_key(&waves) {
            // The glint adds to the shaded water where the water's own depth
            // is (the same vertex shader, its depth biased to pass at a tie
            // whatever the rounding), writing none.
            let module = method::glint_module(waves);
            let pipeline = pipeline::graphics_pipeline(
                gpu,
                &GraphicsPipelineDesc {
                    depth_write: false,
                    additive: true,
                    ..grid_pipeline(
                        &format!("sun glint ({waves} waves) pipeline"),
                        &module,
                        *self.layout,
                        self.main_pass,
                    )?
                },
            )?;
            self.glint_pipelines.insert(waves, pipeline);
        }
        let mut variants = vec![(WaterOutput::Shade, self.main_pass)];
        if let Some(analysis) = self.analysis_pass {
            let output =
                if analyse_refraction { WaterOutput::RefractionAnalysis } else { WaterOutput::ReflectionAnalysis };
            variants.push((output, analysis));
        }
        for (output, render_pass) in variants {
            // Only the modules that declare the boxes are given them, and
            // only they have a variant for frames that move objects (what
            // each declares, build.rs read off its SPIR-V).
            let plain = Variant::new(method, refraction, waves, output, false);
            let declares_boxes = !crate::shaders::module(&plain.module())
                .ok_or_else(|| Error::Unsupported(format!("no compiled shader module named {}", plain.module())))?
                .specialization_ids
                .is_empty();
            let key = Variant { moved: moved && declares_boxes, ..plain };
            if self.pipelines.contains_key(&key) {
                continue;
            }
            let module = plain.module();
            let analysis = output != WaterOutput::Shade;
            let mut constants = self.fixed_boxes.to_vec();
            constants.push(if key.moved { 1.0 } else { 0.0 });
            let pipeline = pipeline::graphics_pipeline(
                gpu,
                &GraphicsPipelineDesc {
                    // The screen-space methods' water writes no depth: the
                    // main view's stays the opaque scene's, which they sample.
                    depth_write: !analysis && !key.method.row().screen_space,
                    fragment_constants: if declares_boxes { &constants } else { &[] },
                    ..grid_pipeline(&key.name(), &module, *self.layout, render_pass)?
                },
            )?;
            self.pipelines.insert(key, pipeline);
        }
        Ok(())
    }

    /// The methods whose pipelines have been made.
    pub fn prepared(&self) -> Vec<Method> {
        let mut methods: Vec<Method> = self.pipelines.keys().map(|v| v.method).collect();
        methods.sort();
        methods.dedup();
        methods
    }

    /// Draws the water of `frame` as `draw` says, with its shading's
    /// pipeline (made beforehand by `prepare`; nothing is drawn without it).
    pub fn record(
        &self,
        gpu: &Gpu,
        cmd: vk::CommandBuffer,
        shared: &SharedResources,
        geometry: &SceneGeometry,
        frame: &FrameInputs,
        draw: WaterDraw,
    ) {
        let WaterDraw { shading, target, repeats } = draw;
        let analysis = target == WaterTarget::Analysis;
        let output = match (analysis, frame.analyse_refraction) {
            (false, _) => WaterOutput::Shade,
            (true, false) => WaterOutput::ReflectionAnalysis,
            (true, true) => WaterOutput::RefractionAnalysis,
        };
        let pipeline = match shading {
            Shading::Lookup(method) => {
                let plain = Variant::new(method, frame.refraction, frame.waves, output, false);
                let moving = Variant { moved: frame.moved, ..plain };
                self.pipelines.get(&moving).or_else(|| self.pipelines.get(&plain)).map(|p| p.raw())
            }
            Shading::Floor => self.floor.as_ref().map(|p| p.raw()),
        };
        let Some(pipeline) = pipeline.filter(|_| frame.water_visible) else { return };
        shared::bind(gpu, cmd, pipeline);
        shared.bind_frame(gpu, cmd, *self.layout);
        // SAFETY: the water layout has the water set at set 1.
        unsafe {
            gpu.device.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::GRAPHICS, *self.layout, 1, &[self.set], &[])
        };
        for _ in 0..repeats {
            geometry.draw_water(gpu, cmd);
        }
        // The sun's glint over the shaded water (not the floor's, nor the
        // analysis image), once: added again with each of the benchmark's
        // repeats, it would brighten the picture (a repeated water draw
        // replaces its colour).
        if let Some(glint) = self.glint_pipeline(frame, shading, analysis) {
            shared::bind(gpu, cmd, glint);
            geometry.draw_water(gpu, cmd);
        }
    }

    /// The pipeline of the sun's glint that `record` draws `frame` with
    /// (made beforehand by `prepare`), if it draws one.
    fn glint_pipeline(&self, frame: &FrameInputs, shading: Shading, analysis: bool) -> Option<vk::Pipeline> {
        let shaded = matches!(shading, Shading::Lookup(_)) && !analysis;
        let pipeline = self.glint_pipelines.get(&frame.waves).filter(|_| shaded && frame.glint && frame.water_visible);
        pipeline.map(|p| p.raw())
    }

    /// How many times `record` draws the water grid into the main view for
    /// `frame`: `repeats` times where it shows water, and once more for the
    /// sun's glint where the frame has one.
    pub fn main_view_draws(&self, frame: &FrameInputs, shading: Shading, repeats: u32) -> u32 {
        if !frame.water_visible {
            return 0;
        }
        repeats + self.glint_pipeline(frame, shading, false).is_some() as u32
    }
}
