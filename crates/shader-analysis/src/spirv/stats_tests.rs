use super::*;
use crate::spirv::assembler::{compiled, is_unsupported, nested_module, op, Assembler};

/// Opcodes the hand-assembled shaders below use.
mod code {
    use rspirv::spirv::Op;
    pub const EXT_INST: u32 = Op::ExtInst as u32;
    pub const CALL: u32 = Op::FunctionCall as u32;
    pub const VARIABLE: u32 = Op::Variable as u32;
    pub const LOAD: u32 = Op::Load as u32;
    pub const STORE: u32 = Op::Store as u32;
    pub const VECTOR_SHUFFLE: u32 = Op::VectorShuffle as u32;
    pub const COMPOSITE_EXTRACT: u32 = Op::CompositeExtract as u32;
    pub const SAMPLE: u32 = Op::ImageSampleImplicitLod as u32;
    pub const SAMPLE_EXPLICIT_LOD: u32 = Op::ImageSampleExplicitLod as u32;
    pub const FADD: u32 = Op::FAdd as u32;
    pub const FMUL: u32 = Op::FMul as u32;
    pub const FORD_LESS_THAN: u32 = Op::FOrdLessThan as u32;
    pub const GROUP_NON_UNIFORM_ELECT: u32 = Op::GroupNonUniformElect as u32;
    pub const PHI: u32 = Op::Phi as u32;
    pub const LOOP_MERGE: u32 = Op::LoopMerge as u32;
    pub const SELECTION_MERGE: u32 = Op::SelectionMerge as u32;
    pub const LABEL: u32 = Op::Label as u32;
    pub const BRANCH: u32 = Op::Branch as u32;
    pub const BRANCH_CONDITIONAL: u32 = Op::BranchConditional as u32;
    pub const SWITCH: u32 = Op::Switch as u32;
    pub const KILL: u32 = Op::Kill as u32;
    pub const RETURN: u32 = Op::Return as u32;
    pub const RETURN_VALUE: u32 = Op::ReturnValue as u32;
}

/// Ids the hand-assembled shaders share: types (the analysis reads none
/// of them, so they stay undeclared), the texture and coordinate inputs,
/// the `GLSL.std.450` import and `main`; the code's own ids start at 20.
const VOID: u32 = 1;
const FUNCTION_TYPE: u32 = 2;
const VEC4: u32 = 3;
const VEC2: u32 = 4;
const TEXTURE: u32 = 5;
const UV: u32 = 6;
const GLSL: u32 = 7;
const MAIN: u32 = 10;

/// A fragment shader whose `main` is `body` (from its first label to
/// before its `OpFunctionEnd`), with `functions` defined after it.
fn shader(body: impl FnOnce(&mut Assembler), functions: impl FnOnce(&mut Assembler)) -> Vec<u8> {
    let mut module = Assembler::new();
    module
        .name(op::EXT_INST_IMPORT, &[GLSL], "GLSL.std.450")
        .name(op::ENTRY_POINT, &[4, MAIN], "main")
        .name(op::NAME, &[TEXTURE], "colour_map")
        .instruction(op::FUNCTION, &[VOID, MAIN, 0, FUNCTION_TYPE]);
    body(&mut module);
    module.instruction(op::FUNCTION_END, &[]);
    functions(&mut module);
    module.bytes()
}

fn stats_of(bytes: &[u8]) -> ShaderStats {
    shader_stats(bytes).unwrap()
}

/// `%result = texture(colour_map, %uv)` as the optimiser leaves it.
fn sample(module: &mut Assembler, loaded: u32, result: u32, uv: u32) {
    module.instruction(code::LOAD, &[VEC4, loaded, TEXTURE]).instruction(code::SAMPLE, &[VEC4, result, loaded, uv]);
}

#[test]
fn measures_a_read_at_a_read() {
    let bytes = shader(
        |m| {
            m.instruction(code::LABEL, &[20]).instruction(code::LOAD, &[VEC2, 21, UV]);
            sample(m, 22, 23, 21);
            m.instruction(code::VECTOR_SHUFFLE, &[VEC2, 24, 23, 23, 0, 1])
                .instruction(code::FMUL, &[VEC2, 25, 24, 21])
                .instruction(code::EXT_INST, &[VEC2, 26, GLSL, 69, 25]);
            sample(m, 27, 28, 26);
            m.instruction(code::RETURN, &[]);
        },
        |_| {},
    );
    let stats = stats_of(&bytes);
    let expected = ShaderStats { texture_samples: 2, arithmetic: 2, dependent_read_depth: 2, ..Default::default() };
    assert_eq!(stats, expected);
    let reads = texture_reads(&bytes).unwrap();
    let read = |depth, reads_from: &[&str]| TextureRead {
        texture: "colour_map".to_owned(),
        depth,
        reads_from: reads_from.iter().map(|r| r.to_string()).collect(),
    };
    assert_eq!(reads, [read(1, &[]), read(2, &["colour_map"])]);
}

#[test]
fn literals_are_not_ids() {
    // The shuffle's components and the extract's index are 23, the id
    // of the first read, and the explicit-LOD read's mask is 2 (Lod),
    // with 21, the interpolated uv, as its level.
    let bytes = shader(
        |m| {
            m.instruction(code::LABEL, &[20]).instruction(code::LOAD, &[VEC2, 21, UV]);
            sample(m, 22, 23, 21);
            m.instruction(code::VECTOR_SHUFFLE, &[VEC2, 24, 21, 21, 23, 23])
                .instruction(code::COMPOSITE_EXTRACT, &[VEC2, 25, 21, 23])
                .instruction(code::FADD, &[VEC2, 26, 24, 25])
                .instruction(code::LOAD, &[VEC4, 27, TEXTURE])
                .instruction(code::SAMPLE_EXPLICIT_LOD, &[VEC4, 28, 27, 26, 2, 21])
                .instruction(code::RETURN, &[]);
        },
        |_| {},
    );
    assert_eq!(stats_of(&bytes).dependent_read_depth, 1);
    // The same read with the first read's result as its level is
    // dependent.
    let bytes = shader(
        |m| {
            m.instruction(code::LABEL, &[20]).instruction(code::LOAD, &[VEC2, 21, UV]);
            sample(m, 22, 23, 21);
            m.instruction(code::LOAD, &[VEC4, 27, TEXTURE])
                .instruction(code::SAMPLE_EXPLICIT_LOD, &[VEC4, 28, 27, 21, 2, 23])
                .instruction(code::RETURN, &[]);
        },
        |_| {},
    );
    assert_eq!(stats_of(&bytes).dependent_read_depth, 2);
}

#[test]
fn follows_a_read_through_a_function_variable() {
    // The variable is loaded before the store that makes it dependent
    // only in code order; the store then the load in data order.
    let bytes = shader(
        |m| {
            m.instruction(code::LABEL, &[20])
                .instruction(code::VARIABLE, &[VEC2, 30, 7])
                .instruction(code::LOAD, &[VEC2, 21, UV]);
            sample(m, 22, 23, 21);
            m.instruction(code::VECTOR_SHUFFLE, &[VEC2, 24, 23, 23, 0, 1])
                .instruction(code::STORE, &[30, 24])
                .instruction(code::LOAD, &[VEC2, 25, 30]);
            sample(m, 26, 27, 25);
            m.instruction(code::RETURN, &[]);
        },
        |_| {},
    );
    assert_eq!(stats_of(&bytes).dependent_read_depth, 2);
}

#[test]
fn counts_a_function_once_per_call() {
    // main: a = f(uv); b = f(a.xy). f(x): return texture(colour_map, x * x).
    let (f, f_type, x) = (40, 41, 42);
    let bytes = shader(
        |m| {
            m.instruction(code::LABEL, &[20])
                .instruction(code::LOAD, &[VEC2, 21, UV])
                .instruction(code::CALL, &[VEC4, 22, f, 21])
                .instruction(code::VECTOR_SHUFFLE, &[VEC2, 23, 22, 22, 0, 1])
                .instruction(code::CALL, &[VEC4, 24, f, 23])
                .instruction(code::RETURN, &[]);
        },
        |m| {
            m.instruction(op::FUNCTION, &[VEC4, f, 0, f_type])
                .instruction(op::FUNCTION_PARAMETER, &[VEC2, x])
                .instruction(code::LABEL, &[43])
                .instruction(code::FMUL, &[VEC2, 44, x, x]);
            sample(m, 45, 46, 44);
            m.instruction(code::RETURN_VALUE, &[46]).instruction(op::FUNCTION_END, &[]);
        },
    );
    let expected = ShaderStats { texture_samples: 2, arithmetic: 2, dependent_read_depth: 2, ..Default::default() };
    assert_eq!(stats_of(&bytes), expected);
    // The reads are in f, not in main's own body.
    assert_eq!(texture_reads(&bytes).unwrap(), []);
}

/// `for (uv = in_uv; uv.x < 1; ) uv = texture(colour_map, uv).xy;`
fn feedback_loop() -> Vec<u8> {
    let (entry, header, body, merge) = (20, 30, 31, 32);
    shader(
        |m| {
            m.instruction(code::LABEL, &[entry])
                .instruction(code::LOAD, &[VEC2, 21, UV])
                .instruction(code::BRANCH, &[header])
                .instruction(code::LABEL, &[header])
                .instruction(code::PHI, &[VEC2, 33, 21, entry, 36, body])
                .instruction(code::COMPOSITE_EXTRACT, &[VEC2, 37, 33, 0])
                .instruction(code::FORD_LESS_THAN, &[VEC2, 38, 37, 39])
                .instruction(code::LOOP_MERGE, &[merge, body, 0])
                .instruction(code::BRANCH_CONDITIONAL, &[38, body, merge])
                .instruction(code::LABEL, &[body]);
            sample(m, 34, 35, 33);
            m.instruction(code::VECTOR_SHUFFLE, &[VEC2, 36, 35, 35, 0, 1])
                .instruction(code::BRANCH, &[header])
                .instruction(code::LABEL, &[merge])
                .instruction(code::RETURN, &[]);
        },
        |_| {},
    )
}

#[test]
fn sees_a_read_that_feeds_itself_round_a_loop() {
    let stats = stats_of(&feedback_loop());
    let expected = ShaderStats {
        texture_samples: 1,
        arithmetic: 1,
        dependent_read_depth: 1,
        dependent_read_loop: true,
        branches: 1,
        loops: 1,
        ..Default::default()
    };
    assert_eq!(stats, expected);
}

#[test]
fn counts_only_branches_that_decide() {
    let bytes = shader(
        |m| {
            m.instruction(code::LABEL, &[20])
                .instruction(code::SELECTION_MERGE, &[23, 0])
                // A switch with only its default, round an early return.
                .instruction(code::SWITCH, &[21, 22])
                .instruction(code::LABEL, &[22])
                .instruction(code::SELECTION_MERGE, &[24, 0])
                // Both ways to the same block.
                .instruction(code::BRANCH_CONDITIONAL, &[21, 24, 24])
                .instruction(code::LABEL, &[24])
                .instruction(code::SELECTION_MERGE, &[26, 0])
                .instruction(code::BRANCH_CONDITIONAL, &[21, 25, 26])
                .instruction(code::LABEL, &[25])
                .instruction(code::KILL, &[])
                .instruction(code::LABEL, &[26])
                .instruction(code::SELECTION_MERGE, &[23, 0])
                .instruction(code::SWITCH, &[21, 23, 7, 23])
                .instruction(code::LABEL, &[23])
                .instruction(code::RETURN, &[]);
        },
        |_| {},
    );
    let stats = stats_of(&bytes);
    assert_eq!((stats.branches, stats.loops, stats.kills), (2, 0, 1), "{stats:?}");
    assert_eq!(stats.texture_instructions(), 1);
}

#[test]
fn measures_the_water_shaders() {
    let typical = shader_stats(compiled("water_typical.frag")).unwrap();
    let dbs = shader_stats(compiled("water_dbs.frag")).unwrap();
    assert_eq!((typical.texture_samples, typical.dependent_read_depth), (5, 2));
    assert_eq!((dbs.texture_samples, dbs.dependent_read_depth), (6, 2));
    for stats in [typical, dbs] {
        assert_eq!((stats.kills, stats.branches, stats.loops, stats.dependent_read_loop), (0, 0, 0, false));
    }
    // DBS's perturbed lookup: the reflection colour at AP = P + d R',
    // from the distance d read at uv0 and R' from the normal map; the
    // refraction colour from s and N'; the Fresnel table at E.N'.
    let dbs = texture_reads(compiled("water_dbs.frag")).unwrap();
    let expected = [
        ("normal_map", 1, &[][..]),
        ("reflection_distance", 1, &[]),
        ("reflection_map", 2, &["normal_map", "reflection_distance"]),
        ("refraction_path", 1, &[]),
        ("refraction_map", 2, &["normal_map", "refraction_path"]),
        ("fresnel_table", 2, &["normal_map"]),
    ];
    let found: Vec<(&str, u32, Vec<&str>)> =
        dbs.iter().map(|r| (r.texture.as_str(), r.depth, r.reads_from.iter().map(String::as_str).collect())).collect();
    let expected: Vec<(&str, u32, Vec<&str>)> = expected.iter().map(|(t, d, f)| (*t, *d, f.to_vec())).collect();
    assert_eq!(found, expected);
    // Typical shifts uv0 by k N'.xz: the reflection read depends on the
    // normal map alone, and the distance read, unused, is gone.
    let typical = texture_reads(compiled("water_typical.frag")).unwrap();
    assert!(typical.iter().all(|r| r.texture != "reflection_distance"), "{typical:?}");
    let reflection = typical.iter().find(|r| r.texture == "reflection_map").unwrap();
    assert_eq!((reflection.depth, reflection.reads_from.as_slice()), (2, &["normal_map".to_owned()][..]));
}

#[test]
fn sees_the_loop_of_the_height_map() {
    let stats = shader_stats(compiled("waves_height.comp")).unwrap();
    // The `for` over the waves, its test, the early return's two
    // conditions and wl_gerstner's guard of a still wave (no wave vector);
    // the merge-return pass's one-way switch is no branch.
    assert_eq!((stats.loops, stats.branches), (1, 4), "{stats:?}");
    assert_eq!(stats.texture_samples, 0);
}

#[test]
fn every_compiled_module_is_measured() {
    for &waterline_shaders::Module { name, spirv: bytes, .. } in waterline_shaders::SHADERS {
        shader_stats(bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
        texture_reads(bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

#[test]
fn rejects_code_it_cannot_measure() {
    let no_entry = nested_module().bytes();
    assert!(is_unsupported(shader_stats(&no_entry)));
    let mut unknown = Assembler::new();
    unknown
        .name(op::ENTRY_POINT, &[4, MAIN], "main")
        .instruction(op::FUNCTION, &[VOID, MAIN, 0, FUNCTION_TYPE])
        .instruction(code::LABEL, &[20])
        .instruction(code::GROUP_NON_UNIFORM_ELECT, &[VEC4, 21, 3])
        .instruction(code::RETURN, &[])
        .instruction(op::FUNCTION_END, &[]);
    assert!(is_unsupported(shader_stats(&unknown.bytes())));
    // Two entry points.
    let mut two = Assembler::new();
    two.name(op::ENTRY_POINT, &[4, MAIN], "main").name(op::ENTRY_POINT, &[4, MAIN], "other");
    two.instruction(op::FUNCTION, &[VOID, MAIN, 0, FUNCTION_TYPE]).instruction(op::FUNCTION_END, &[]);
    assert!(is_unsupported(shader_stats(&two.bytes())));
    // A call of what is not defined, and one of itself.
    for callee in [99, MAIN] {
        let bytes = shader(
            |m| {
                m.instruction(code::LABEL, &[20])
                    .instruction(code::CALL, &[VOID, 21, callee])
                    .instruction(code::RETURN, &[]);
            },
            |_| {},
        );
        assert!(is_unsupported(shader_stats(&bytes)), "call of %{callee}");
    }
    // An extended set that is not GLSL.std.450, and a function that
    // does not end.
    let mut other_set = Assembler::new();
    other_set
        .name(op::EXT_INST_IMPORT, &[GLSL], "OpenCL.std")
        .name(op::ENTRY_POINT, &[4, MAIN], "main")
        .instruction(op::FUNCTION, &[VOID, MAIN, 0, FUNCTION_TYPE])
        .instruction(code::EXT_INST, &[VEC2, 21, GLSL, 1, 20])
        .instruction(op::FUNCTION_END, &[]);
    assert!(is_unsupported(shader_stats(&other_set.bytes())));
    let unended = feedback_loop();
    assert!(is_unsupported(shader_stats(&unended[..unended.len() - 4])));
}

#[test]
fn cut_or_corrupted_modules_are_errors_not_panics() {
    let good = compiled("water_dbs.frag");
    for end in (0..good.len()).step_by(4) {
        let _ = shader_stats(&good[..end]);
        let _ = crate::spirv::specialization_ids(&good[..end]);
    }
    // Words changed at random (a fixed linear congruential sequence).
    let mut state = 0x2545_f491_u32;
    for _ in 0..2000 {
        let mut bad = good.to_vec();
        for _ in 0..3 {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            let at = (state as usize % (bad.len() / 4)) * 4;
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            bad[at..at + 4].copy_from_slice(&(state >> (state % 24)).to_le_bytes());
        }
        let _ = shader_stats(&bad);
        let _ = texture_reads(&bad);
        let _ = crate::spirv::block_names(&bad);
        let _ = crate::spirv::block_layout(&bad, "Frame");
        let _ = crate::spirv::specialization_ids(&bad);
    }
}
