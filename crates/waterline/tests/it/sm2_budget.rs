//! The water fragment variants the paper ran (typical, DBS, DBP) stay within
//! the pixel shader 2.0 budget, measured from their compiled SPIR-V; and the
//! measurement sees what the GLSL says it should: the reads that
//! crates/shaders/shaders-glsl/water.frag makes, how they depend on one another, and the
//! loop of waves_height.comp.

use waterline::method::{self, Method, Refraction, WaveFilter};
use waterline_shader_analysis::sm2::{self, PS_2_0};
use waterline_shader_analysis::spirv::{self, ShaderStats};
use waterline_shaders as shaders;

fn stats(module: &str) -> ShaderStats {
    let bytes = shaders::spirv(module).unwrap_or_else(|| panic!("build.rs compiles no module named {module}"));
    spirv::shader_stats(bytes).unwrap_or_else(|e| panic!("{module}: {e}"))
}

#[test]
fn the_paper_variants_fit_ps_2_0() {
    for method in Method::paper() {
        let module = &method.fragment_shader(false);
        let stats = stats(module);
        println!("{module}: {stats:?}");
        let violations = PS_2_0.violations(&stats);
        assert!(violations.is_empty(), "{module} needs more than ps_2_0: {violations:?} ({stats:?})");
    }
    println!("{}", sm2::report().unwrap());
}

/// Each row of the method table says whether its shading variant fits
/// ps_2_0; the compiled SPIR-V agrees, either way.
#[test]
fn every_method_fits_ps_2_0_as_its_row_says() {
    for method in Method::every() {
        let module = method.fragment_shader(false);
        let violations = PS_2_0.violations(&stats(&module));
        assert_eq!(violations.is_empty(), method.row().fits_ps_2_0, "{module}: {violations:?}");
    }
}

/// Each row of the refraction table says whether DBS's shader with it fits
/// ps_2_0; the SPIR-V agrees, either way. (With another method the budget
/// is the two's together: `dbs-iter2`, 72 arithmetic instructions with the
/// default, fits with `typical`, whose offset reads no s at P.)
#[test]
fn every_refraction_fits_ps_2_0_as_its_row_says() {
    for refraction in Refraction::every() {
        let module = refraction.fragment_shader(Method::DBS);
        let violations = PS_2_0.violations(&stats(&module));
        assert_eq!(violations.is_empty(), refraction.row().fits_ps_2_0, "{module}: {violations:?}");
    }
}

/// Each row of the wave filter table says whether DBS's shader with it (and
/// the default refraction) fits ps_2_0; the SPIR-V agrees, either way. The
/// mean slope is one trilinear read where the normal was one bilinear read:
/// ps_2_0 still; the lobe's mip level takes derivatives and an explicit
/// level, which need shader model 3.
#[test]
fn every_wave_filter_fits_ps_2_0_as_its_row_says() {
    for waves in WaveFilter::every() {
        let module = method::shading_module(Method::DBS, Refraction::default(), waves);
        let stats = stats(&module);
        println!("{module}: {stats:?}");
        let violations = PS_2_0.violations(&stats);
        assert_eq!(violations.is_empty(), waves.row().fits_ps_2_0, "{module}: {violations:?}");
    }
}

/// water.frag's reads, in its order: the normal map (N'), the reflection
/// distance at the unperturbed coordinate (d), the reflection colour, the
/// refraction path (s), the refraction colour and the Fresnel table. The
/// typical method shifts the coordinate by a constant and never uses d, so
/// the optimiser drops that read: five. DBS and DBP use d: six. The
/// analysis variants write the lookup's coordinate and distances instead of
/// a colour: the normal map, d and the reflection map (whose alpha they
/// write) for DBS and DBP; typical keeps d there too, as it writes it.
#[test]
fn counts_the_reads_water_frag_makes() {
    assert_eq!(stats("water_typical.frag").texture_samples, 5);
    assert_eq!(stats("water_dbs.frag").texture_samples, 6);
    assert_eq!(stats("water_dbp.frag").texture_samples, 6);
    for module in ["water_typical_analysis.frag", "water_dbs_analysis.frag", "water_dbp_analysis.frag"] {
        assert_eq!(stats(module).texture_samples, 3, "{module}");
    }
    for module in ["water_typical.frag", "water_dbs.frag", "water_dbp.frag"] {
        let stats = stats(module);
        assert_eq!(stats.kills, 0, "{module} has no discard");
        assert!(
            stats.arithmetic >= 20,
            "{module}: {stats:?} is too few for normalize, reflect, refract and three projections"
        );
    }
}

/// The textures whose reads `module`'s read of `texture` is computed from,
/// and its depth.
fn read_of(module: &str, texture: &str) -> (u32, Vec<String>) {
    let bytes = shaders::spirv(module).unwrap();
    let reads = spirv::texture_reads(bytes).unwrap_or_else(|e| panic!("{module}: {e}"));
    let read = reads.iter().find(|r| r.texture == texture).unwrap_or_else(|| panic!("{module} reads no {texture}"));
    (read.depth, read.reads_from.clone())
}

fn names(textures: &[&str]) -> Vec<String> {
    textures.iter().map(|t| t.to_string()).collect()
}

/// DBS reads the reflection colour at AP = P + d R': a coordinate computed
/// from the normal map (R') and from the distance read (d), both read at
/// interpolated coordinates, so two levels. Typical's shift k N'.xz depends
/// on the normal map alone: two as well. DBP follows DBS. In every variant
/// the refraction colour (from s and N') and the Fresnel read (from N') are
/// second-level too, and nothing is deeper.
#[test]
fn reads_that_depend_on_reads_are_two_levels_deep() {
    assert_eq!(read_of("water_dbs.frag", "reflection_map"), (2, names(&["normal_map", "reflection_distance"])));
    assert_eq!(read_of("water_dbp.frag", "reflection_map"), (2, names(&["normal_map", "reflection_distance"])));
    assert_eq!(read_of("water_typical.frag", "reflection_map"), (2, names(&["normal_map"])));
    for module in ["water_typical.frag", "water_dbs.frag", "water_dbp.frag"] {
        assert_eq!(read_of(module, "normal_map"), (1, Vec::new()), "{module}");
        assert_eq!(read_of(module, "refraction_path"), (1, Vec::new()), "{module}");
        assert_eq!(read_of(module, "refraction_map"), (2, names(&["normal_map", "refraction_path"])), "{module}");
        assert_eq!(read_of(module, "fresnel_table"), (2, names(&["normal_map"])), "{module}");
        assert_eq!(stats(module).dependent_read_depth, 2, "{module}");
    }
    assert_eq!(stats("water_dbs_analysis.frag").dependent_read_depth, 2);
}

#[test]
fn the_paper_variants_have_no_flow_control() {
    for module in ["water_typical.frag", "water_dbs.frag", "water_dbp.frag"] {
        let stats = stats(module);
        assert_eq!((stats.branches, stats.loops), (0, 0), "{module}: {stats:?}");
    }
}

/// The height map's `for` over the waves is a loop and its test a branch;
/// the early return outside the map is two more, one for `||`'s short
/// circuit and one for the `if`; `wl_gerstner`'s guard of a still wave
/// (no wave vector) is the fourth. (The optimiser also wraps the body in a
/// switch with only a default, for the early return: no branch.) It writes
/// the map and reads no texture.
#[test]
fn sees_the_loop_of_waves_height() {
    let stats = stats("waves_height.comp");
    println!("waves_height.comp: {stats:?}");
    assert_eq!(stats.loops, 1, "{stats:?}");
    assert_eq!(stats.branches, 4, "{stats:?}");
    assert_eq!(stats.texture_samples, 0, "{stats:?}");
    assert_eq!(stats.dependent_read_depth, 0, "{stats:?}");
    assert!(!PS_2_0.violations(&stats).is_empty());
}

#[test]
fn every_compiled_module_can_be_measured() {
    for &shaders::Module { name: module, spirv: bytes, .. } in shaders::SHADERS {
        spirv::shader_stats(bytes).unwrap_or_else(|e| panic!("{module}: {e}"));
    }
}

/// The sun's glint is a draw of its own so that the paper's water shaders
/// keep their budget. Its shaders' counts are printed (the measurements report
/// them); each has no flow control and stays within ps_2_0's texture reads.
#[test]
fn the_glint_shaders_have_no_flow_control() {
    for waves in WaveFilter::every() {
        let module = method::glint_module(waves);
        let stats = stats(&module);
        let violations = PS_2_0.violations(&stats);
        println!("{module}: {stats:?}: {violations:?}");
        assert_eq!((stats.branches, stats.loops), (0, 0), "{module} branches or loops");
        assert!(
            stats.texture_samples <= PS_2_0.texture_instructions,
            "{module}: {} texture reads",
            stats.texture_samples
        );
    }
}
