//! waterline: water that reflects the objects standing in it.
//!
//! An implementation of "Solving Local Reflections: a Direct Methodology"
//! (Jeremias et al.) on raw Vulkan. This crate is the renderer:
//! [`renderer`] (the frame, in the order of the paper's section 4),
//! [`frame`] (a frame as one value), [`views`] (the camera's projections,
//! the reflection map's wider one), [`method`] (the lookup methods, one row
//! each), [`passes`] (one file per render pass), [`animation`] (frames
//! along the scene's paths) and [`output`] (files written atomically).
//!
//! It stands on three crates, re-exported here: [`gpu`] (the Vulkan layer,
//! one file per object kind), [`scene`] (the scene file format, its model
//! and texture loaders, its checks, the optics in plain Rust and the
//! picture) and [`shaders`] (the SPIR-V that build.rs compiled). The crates
//! that measure it (`waterline-lab`), show it in a window
//! (`waterline-view`) and run it from the command line (`waterline-cli`)
//! stand on it; docs/ARCHITECTURE.md draws the whole.

pub mod animation;
pub mod error;
pub mod frame;
pub mod method;
pub mod output;
pub mod passes;
pub mod renderer;
pub mod views;

pub use waterline_gpu as gpu;
pub use waterline_scene as scene;
pub use waterline_scene::{optics, picture};
pub use waterline_shaders as shaders;

pub use error::{Error, Result};
pub use method::{Method, Refraction};
