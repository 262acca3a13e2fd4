//! waterline's shaders: the GLSL in `shaders-glsl/`, compiled to SPIR-V by
//! `build.rs` with shaderc, and the table of lookup methods
//! ([`method_table`]) and of the water pass's bindings ([`water_bindings`])
//! that both the build and the renderer read.
//!
//! A crate that depends on this one needs the shader compiler's system
//! libraries at build time (Debian: `libshaderc-dev`, `glslang-dev`,
//! `spirv-tools`; see `docs/ADOPTING.md`); nothing is compiled at run time.

pub mod method_table;
pub mod water_bindings;

/// One compiled module: its name (what the renderer asks for), its SPIR-V,
/// and what build.rs read off it.
#[derive(Clone, Copy, Debug)]
pub struct Module {
    pub name: &'static str,
    pub spirv: &'static [u8],
    /// The IDs of the specialization constants it declares (`SpecId`), in
    /// the order the SPIR-V decorates them; empty when it declares none.
    pub specialization_ids: &'static [u32],
}

include!(concat!(env!("OUT_DIR"), "/shaders.rs"));

/// The module named `name` (for example `water_dbs.frag`).
pub fn module(name: &str) -> Option<&'static Module> {
    SHADERS.iter().find(|m| m.name == name)
}

/// The SPIR-V bytes of the module `name`.
pub fn spirv(name: &str) -> Option<&'static [u8]> {
    module(name).map(|m| m.spirv)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bound on what is compiled and embedded (the rule for variants is
    /// in build.rs, where they are declared). Raise it only with the reason
    /// a new variant cannot be a specialization constant. 440: typical-eye
    /// made 409. A method is a row of the method axis, each row its own
    /// modules so that its ps_2_0 budget is counted from its own SPIR-V; a
    /// row costs 24 (4 wave filters x 5 refractions, and 4 analyses).
    const MAX_MODULES: usize = 440;
    const MAX_SPIRV_BYTES: usize = 12 << 20;

    #[test]
    fn the_variants_stay_within_their_bound() {
        let bytes: usize = SHADERS.iter().map(|m| m.spirv.len()).sum();
        assert!(SHADERS.len() <= MAX_MODULES, "{} modules, over the bound of {MAX_MODULES}", SHADERS.len());
        // With `debug-info` the source text rides along (about 25 MB more):
        // the bound holds what a default build embeds.
        if !cfg!(feature = "debug-info") {
            assert!(bytes <= MAX_SPIRV_BYTES, "{bytes} bytes of SPIR-V, over the bound of {MAX_SPIRV_BYTES}");
        }
    }

    #[test]
    fn every_module_is_spirv_and_named_once() {
        let mut names = std::collections::HashSet::new();
        for m in SHADERS {
            assert_eq!(m.spirv.get(..4), Some(&0x0723_0203u32.to_le_bytes()[..]), "{} is not SPIR-V", m.name);
            assert!(names.insert(m.name), "{} compiled twice", m.name);
        }
    }
}
