//! waterline's integration tests, one module per topic, in one binary (one
//! link instead of thirty). The tests that measure the whole process (the
//! soak's allocator and resident memory, the live object counts) keep
//! binaries of their own: `tests/soak.rs`, `tests/lifetime.rs`.

#[path = "../common/mod.rs"]
mod common;

mod assets;
mod bad_input;
mod bench;
mod camera_heights;
mod captures;
mod contact_line;
mod displaced_water;
mod extremes;
mod filtered_waves;
mod frames;
mod fresnel;
mod fuzz;
mod glint;
mod gltf;
mod layout;
mod map_scale;
mod motion;
mod optics_gpu;
mod optics_properties;
mod reference_images;
mod reflection_map;
mod render;
mod scenes;
mod sm2_budget;
mod ssr;
mod traced_reference;
mod tradeoff;
mod window;
