//! waterline's lab: what measures the renderer. [`mod@bench`] times the methods side
//! by side; [`tradeoff`] measures each one's error against [`raytrace`],
//! a CPU ray tracer of the scene's triangles (over [`bvh`]), and against [`mod@reference`],
//! the whole picture traced by it; [`ssr`] reads where the screen-space
//! methods had no answer; [`hdr_flip`] compares pictures of radiance over
//! the exposures a viewer might choose; [`stats`] holds the
//! statistics both report with, and [`plot`] draws their figures from
//! plain data (it knows neither report).

pub mod bench;
pub mod bvh;
pub mod hdr_flip;
pub mod json;
pub mod plot;
pub mod raytrace;
pub mod reference;
pub mod ssr;
pub mod stats;
pub mod surface;
pub mod tradeoff;
