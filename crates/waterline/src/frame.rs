//! A frame as one value: what it shows (the camera, the time, where the
//! objects are) and how its water looks the reflection up. The renderer
//! turns it into that frame's views, culling and uniforms; nothing of one
//! frame is kept for the next.

use glam::{DMat4, DVec3};

use crate::error::{Error, Result};
use crate::method::{Method, Refraction, Shading, WaveFilter};
use crate::scene::{Bounds, Camera, Scene, MAX_COORDINATE};

/// `Method::GLOBAL`'s distance unless set: engines that use one distance
/// choose it by eye; `waterline tradeoff` sets it to the scene's median d.
pub const DEFAULT_GLOBAL_DISTANCE: f32 = 10.0;

/// The lookup and its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lookup {
    /// The lookup method, or the benchmark's floor.
    pub shading: Shading,
    /// The typical method's constant, in main-view uv per unit of N'.xz.
    pub typical_k: f64,
    /// The one distance of `Method::GLOBAL` (and the adaptive method's
    /// probe scale), metres.
    pub global_distance: f32,
    /// Where the refraction map is read, and over which path the
    /// refracted light is attenuated.
    pub refraction: Refraction,
    /// Whether the analysis output (where the renderer has one) writes
    /// what the refraction lookup used rather than the reflection lookup.
    pub analyse_refraction: bool,
    /// How the wave normals are filtered over each pixel's footprint.
    pub waves: WaveFilter,
    /// Whether the sun glints on the water where the scene has a glint
    /// (`water.wind_speed`); false draws the paper's water, the sun only a
    /// disc in the reflected sky, as the trade-off does to time the glint
    /// (the reference traces the scene's glint regardless).
    pub glint: bool,
}

impl Lookup {
    /// `method` with the scene's typical constant and the default global distance.
    pub fn new(scene: &Scene, method: Method) -> Lookup {
        Lookup::shaded(scene, Shading::Lookup(method))
    }

    pub fn shaded(scene: &Scene, shading: Shading) -> Lookup {
        Lookup {
            shading,
            typical_k: scene.water.typical_k,
            global_distance: DEFAULT_GLOBAL_DISTANCE,
            refraction: Refraction::default(),
            analyse_refraction: false,
            waves: WaveFilter::default(),
            glint: true,
        }
    }
}

/// One frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub camera: Camera,
    /// Seconds: the waves' phase.
    pub time: f32,
    /// Each scene object's object-to-world transform, in the scene's
    /// order; empty for where the scene file places them.
    pub transforms: Vec<DMat4>,
    pub lookup: Lookup,
}

impl Frame {
    /// The scene at `time`, with `method`: its camera and objects where
    /// their paths have them then (the still camera and placement where
    /// the scene has no paths).
    pub fn at(scene: &Scene, method: Method, time: f32) -> Frame {
        Frame {
            camera: scene.camera_at(time as f64),
            time,
            transforms: scene.transforms_at(time as f64),
            lookup: Lookup::new(scene, method),
        }
    }

    pub fn with_shading(mut self, shading: Shading) -> Frame {
        self.lookup.shading = shading;
        self
    }

    pub fn with_refraction(mut self, refraction: Refraction) -> Frame {
        self.lookup.refraction = refraction;
        self
    }

    pub fn with_waves(mut self, waves: WaveFilter) -> Frame {
        self.lookup.waves = waves;
        self
    }

    pub fn with_glint(mut self, glint: bool) -> Frame {
        self.lookup.glint = glint;
        self
    }

    pub fn with_camera(mut self, camera: Camera) -> Frame {
        self.camera = camera;
        self
    }
}

/// Where one object is in a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    /// Object to world.
    pub transform: DMat4,
    /// World-space bounds of the placed mesh.
    pub bounds: Bounds,
}

/// Each object's placement in a frame: the scene's own where the frame
/// gives no transforms, otherwise each given transform with the bounds of
/// its mesh's vertices moved by it (exact, as the scene loader's: the
/// culling and the march's boxes are as tight for a moved object as for a
/// still one).
pub fn place_objects(scene: &Scene, transforms: &[DMat4]) -> Result<Vec<Placement>> {
    if transforms.is_empty() {
        return Ok(scene.objects.iter().map(|o| Placement { transform: o.transform, bounds: o.bounds }).collect());
    }
    if transforms.len() != scene.objects.len() {
        return Err(Error::input(
            &scene.path,
            format!(
                "a frame gives {} object transforms; the scene has {} objects",
                transforms.len(),
                scene.objects.len()
            ),
        ));
    }
    scene
        .objects
        .iter()
        .zip(transforms)
        .map(|(object, &transform)| {
            let determinant = glam::DMat3::from_mat4(transform).determinant();
            if !transform.is_finite() || determinant.is_nan() || determinant.abs() <= 1e-18 {
                return Err(Error::input(
                    &scene.path,
                    format!(
                        "a frame gives object '{}' a transform that is not finite or not invertible (determinant {determinant:e})",
                        object.name
                    ),
                ));
            }
            if transform == object.transform {
                return Ok(Placement { transform, bounds: object.bounds });
            }
            let mut bounds = Bounds::empty();
            for v in &scene.meshes[object.mesh].vertices {
                bounds.include(transform.transform_point3(DVec3::from(v.position.map(f64::from))));
            }
            let reach = bounds.min.abs().max(bounds.max.abs()).max_element();
            if reach.is_nan() || reach > MAX_COORDINATE {
                return Err(Error::input(
                    &scene.path,
                    format!(
                        "a frame moves object '{}' {reach:.3e} m from the origin, beyond the {MAX_COORDINATE:.0e} m \
                         waterline renders",
                        object.name
                    ),
                ));
            }
            Ok(Placement { transform, bounds })
        })
        .collect()
}
