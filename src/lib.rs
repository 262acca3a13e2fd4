//! waterline: water that reflects the objects standing in it.
//!
//! An implementation of "Solving Local Reflections: a Direct Methodology"
//! (Jeremias et al.) on raw Vulkan. Read top down:
//! - [`scene`]: what a scene file holds, checked;
//! - [`optics`]: the optics the README describes ("What is computed, and where"), in plain Rust;
//! - [`views`]: the camera's projections, the reflection map's wider one;
//! - [`renderer`]: the frame, in the order of the paper's section 4;
//! - [`passes`]: one file per render pass;
//! - [`gpu`]: the Vulkan layer, one file per object kind.

pub mod animation;
pub mod bench;
pub mod error;
pub mod fly;
pub mod frame;
pub mod gpu;
pub mod method;
pub mod optics;
pub mod output;
pub mod passes;
pub mod path;
pub mod plot;
pub mod raytrace;
pub mod renderer;
pub mod scene;
pub mod sm2;
pub mod tradeoff;
pub mod view;
pub mod views;

pub use error::{Error, Result};
pub use method::Method;
