//! The SPIR-V modules compiled by build.rs from `shaders-glsl/`, by name.

include!(concat!(env!("OUT_DIR"), "/shaders.rs"));

/// The SPIR-V bytes of the module `name` (for example `water_dbs.frag`).
pub fn spirv(name: &str) -> Option<&'static [u8]> {
    SHADERS.iter().find(|(n, _)| *n == name).map(|(_, bytes)| *bytes)
}
