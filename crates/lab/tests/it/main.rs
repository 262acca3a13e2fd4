//! The lab's integration tests, one module per topic, in one binary: what
//! the renderer makes held against the lab's tracer, metrics and reference.

#[path = "../../../../tests/common/mod.rs"]
mod common;

mod displaced_water;
mod filtered_waves;
mod frames;
mod glint;
mod gltf;
mod motion;
mod ssr;
mod traced_reference;
