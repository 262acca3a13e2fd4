//! The render passes, one file each, in the order of the paper's section 4.

pub mod frame;
pub mod fresnel;
pub mod geometry;
pub mod objects;
pub mod reflection;
pub mod refraction;
pub mod screen_space;
pub mod shared;
pub mod sky;
pub mod targets;
pub mod water;
pub mod waves;

pub use frame::{FrameInputs, FrameUniforms};
