//! waterline: water that reflects the objects standing in it.
//!
//! An implementation of "Solving Local Reflections: a Direct Methodology"
//! (Jeremias et al.) on raw Vulkan. The crate has four rooms:
//! - the renderer: [`renderer`] (the frame, in the order of the paper's
//!   section 4), [`frame`] (a frame as one value), [`views`] (the camera's
//!   projections, the reflection map's wider one), [`method`] (the lookup
//!   methods, one row each), [`optics`] (the optics in plain Rust),
//!   [`passes`] (one file per render pass) and [`gpu`] (the Vulkan layer,
//!   one file per object kind);
//! - [`scene`]: the scene file format, its model and texture loaders, its
//!   checks, and the paths things move along;
//! - [`lab`]: what measures the renderer: the benchmark, the trade-off
//!   against a ray-traced truth, their statistics and plots;
//! - [`shader_analysis`]: reading the compiled SPIR-V, and the shader
//!   model 2 budget.
//!
//! Around them, what users run: [`animation`] (frames along the paths),
//! [`view`] with [`fly`] (the window), and [`output`] (files written
//! atomically).

pub mod animation;
pub mod error;
pub mod fly;
pub mod frame;
pub mod gpu;
pub mod lab;
pub mod method;
pub mod optics;
pub mod output;
pub mod passes;
pub mod picture;
pub mod renderer;
pub mod scene;
pub mod shader_analysis;
pub mod view;
pub mod views;

pub use error::{Error, Result};
pub use method::{Method, Refraction};
