//! waterline's shader analysis: reading the compiled shaders: [`spirv`] reads a SPIR-V module's block
//! layouts, specialization constants and instruction counts; [`sm2`]
//! checks the water variants against shader model 2's budget. Nothing
//! here touches Vulkan.

pub mod error;
pub mod sm2;
pub mod spirv;

pub use error::{Error, Result};
