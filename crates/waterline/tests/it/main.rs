//! The renderer's integration tests, one module per topic, in one binary:
//! it renders, reads back and checks what the renderer alone makes (the
//! lab's and the command line's tests are those crates').

#[path = "../../../../tests/common/mod.rs"]
mod common;

mod assets;
mod camera_heights;
mod captures;
mod contact_line;
mod extremes;
mod fresnel;
mod fuzz;
mod layout;
mod map_scale;
mod optics_gpu;
mod optics_properties;
mod reference_images;
mod reflection_map;
mod render;
mod sm2_budget;
