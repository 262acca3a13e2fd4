//! Compiles the GLSL in `shaders-glsl/` to SPIR-V with shaderc (glslang),
//! warnings as errors, so that a broken shader fails the build rather than a
//! run. Variants are the same source compiled with different macro
//! definitions (the water lookup methods, the pass a scene shader serves).
//! It also compiles the example of `docs/ADOPTING.md` against the portable
//! include alone (`PORTABLE_INCLUDE`), so that the include stays
//! self-contained and the example stays true.
//!
//! The modules compile in parallel, one shaderc compiler per thread. Debug
//! information goes into the SPIR-V only with the `debug-info` feature (for
//! captures). Besides the SPIR-V, the table records each module's
//! specialization constant IDs, read off the words here, so that the
//! renderer never parses SPIR-V at run time.

use std::path::{Path, PathBuf};

/// `(module name, source file, macro definitions as NAME or NAME=VALUE)`,
/// the water lookups apart (`METHOD_TABLE`). The names are what the renderer
/// asks for (the passes).
const MODULES: &[(&str, &str, &[&str])] = &[
    ("scene_main.vert", "scene.vert", &["PASS_MAIN"]),
    ("scene_reflection.vert", "scene.vert", &["PASS_REFLECTION"]),
    ("scene_refraction.vert", "scene.vert", &["PASS_REFRACTION"]),
    ("scene_lit.frag", "scene.frag", &[]),
    ("scene_distance.frag", "scene.frag", &["DISTANCE_IN_ALPHA"]),
    ("scene_floor.frag", "floor.frag", &[]),
    ("sky.vert", "sky.vert", &[]),
    ("sky_reflection.vert", "sky.vert", &["MIRRORED"]),
    ("sky_main.frag", "sky.frag", &[]),
    ("sky_reflection.frag", "sky.frag", &["MIRRORED"]),
    ("water.vert", "water.vert", &[]),
    ("waves_height.comp", "waves_height.comp", &[]),
    ("waves_normal.comp", "waves_normal.comp", &[]),
    ("fresnel.comp", "fresnel.comp", &[]),
    ("present_encode.comp", "present_encode.comp", &[]),
    ("optics_test.comp", "optics_test.comp", &[]),
];

/// The portable lookups (`#include "waterline_lookup.glsl"`, in
/// `shaders-glsl/lib/`) and the standalone shader that includes them
/// (`docs/ADOPTING.md`'s example), compiled with that one file visible.
const PORTABLE_INCLUDE: (&str, &str) = ("waterline_lookup.glsl", "shaders-glsl/lib/waterline_lookup.glsl");
const PORTABLE_EXAMPLE: &str = "../../docs/adopting/example.frag";

// The water lookups: one row each, shared with the host (crates/waterline/src/method.rs),
// which reads the fields the build does not.
#[allow(dead_code)]
mod methods {
    include!("src/method_table.rs");
}
// The water pass's bindings, defined for every shader as WATER_BINDING_*.
#[allow(dead_code)]
mod bindings {
    include!("src/water_bindings.rs");
}
use bindings::WaterBinding;
use methods::{
    glint_module_name, water_module_name, water_refraction_analysis_module_name, METHOD_TABLE, REFRACTION_TABLE,
    WAVE_FILTER_TABLE,
};

/// Every module: `MODULES`, then each water lookup shading, with each
/// refraction lookup and wave filter, then each one's analysis variant and
/// the glint with each wave filter.
///
/// The rule for variants: every module here is compiled, embedded and
/// counted against the bound that the tests in `src/lib.rs` hold (module
/// count and SPIR-V bytes). A new axis of variation is a specialization
/// constant of an existing module (as the moving objects' boxes are), or,
/// where it must be a macro, only the combinations a command uses are
/// compiled (as the analysis variants take the first refraction lookup
/// only). A full new cross product is not added.
fn modules() -> Vec<(String, &'static str, Vec<&'static str>)> {
    let mut all: Vec<_> =
        MODULES.iter().map(|(name, source, defines)| (name.to_string(), *source, defines.to_vec())).collect();
    // Each method with each refraction lookup and each wave filter, the
    // defaults (the first rows) under the method's own name; each method's
    // analysis with each wave filter (it writes the reflection lookup only,
    // and reads no refraction).
    for (w, waves) in WAVE_FILTER_TABLE.iter().enumerate() {
        for (r, refraction) in REFRACTION_TABLE.iter().enumerate() {
            for row in METHOD_TABLE {
                let defines = row.defines.iter().chain(refraction.defines).chain(waves.defines).copied().collect();
                all.push((water_module_name(row.name, r, w, false), "water.frag", defines));
            }
        }
        for row in METHOD_TABLE {
            let analysis = row.defines.iter().chain(waves.defines).copied().chain(["ANALYSIS"]).collect();
            all.push((water_module_name(row.name, 0, w, true), "water.frag", analysis));
        }
        // The sun's glint, read as this filter reads the waves.
        all.push((glint_module_name(w), "glint.frag", waves.defines.to_vec()));
    }
    // Each refraction lookup's analysis, with DBS's reflection.
    let dbs = METHOD_TABLE.iter().find(|row| row.name == "dbs").expect("a dbs row");
    for (r, refraction) in REFRACTION_TABLE.iter().enumerate() {
        let defines =
            dbs.defines.iter().chain(refraction.defines).copied().chain(["ANALYSIS", "ANALYSIS_REFRACTION"]).collect();
        all.push((water_refraction_analysis_module_name(r), "water.frag", defines));
    }
    all
}

fn stage_of(source: &str) -> shaderc::ShaderKind {
    match Path::new(source).extension().and_then(|e| e.to_str()) {
        Some("vert") => shaderc::ShaderKind::Vertex,
        Some("frag") => shaderc::ShaderKind::Fragment,
        Some("comp") => shaderc::ShaderKind::Compute,
        other => panic!("shaders-glsl/{source}: unknown shader stage {other:?}"),
    }
}

/// The options every module is compiled with, its macro definitions added.
fn compile_options<'a>(defines: &[&str]) -> shaderc::CompileOptions<'a> {
    let mut options = shaderc::CompileOptions::new().expect("shaderc options");
    options.set_target_env(shaderc::TargetEnv::Vulkan, shaderc::EnvVersion::Vulkan1_0 as u32);
    options.set_source_language(shaderc::SourceLanguage::GLSL);
    options.set_optimization_level(shaderc::OptimizationLevel::Performance);
    options.set_warnings_as_errors();
    // Always with debug information, so that the optimiser keeps the names
    // (`OpName`, `OpMemberName`: the layout tests and the binding test read
    // blocks and samplers by name) and the code is what was measured; what
    // only a capture needs is stripped afterwards (`strip_source`).
    options.set_generate_debug_info();
    for define in defines {
        let (name, value) = define.split_once('=').unwrap_or((define, "1"));
        options.add_macro_definition(name, Some(value));
    }
    for binding in WaterBinding::ALL {
        options.add_macro_definition(binding.macro_name(), Some(&binding.binding().to_string()));
    }
    options
}

/// Compiles `path` (a `stage` shader) with `options`; warnings are errors.
fn compile(
    compiler: &shaderc::Compiler,
    path: &Path,
    stage: shaderc::ShaderKind,
    options: &shaderc::CompileOptions,
) -> Result<shaderc::CompilationArtifact, String> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let artifact = compiler
        .compile_into_spirv(&text, stage, &path.display().to_string(), "main", Some(options))
        .map_err(|e| e.to_string())?;
    if artifact.get_num_warnings() > 0 {
        return Err(artifact.get_warning_messages());
    }
    Ok(artifact)
}

/// The standalone example against the portable include, with an include
/// resolver that sees that one file and nothing else of the project.
fn check_portable_include(compiler: &shaderc::Compiler, root: &Path) -> Result<(), String> {
    let (name, file) = PORTABLE_INCLUDE;
    let include = root.join(file);
    let mut options = compile_options(&[]);
    options.set_include_callback(move |requested, _kind, _from, _depth| {
        if requested != name {
            return Err(format!("{requested}: the portable include may include nothing, and only {name} is visible"));
        }
        std::fs::read_to_string(&include)
            .map(|content| shaderc::ResolvedInclude { resolved_name: include.display().to_string(), content })
            .map_err(|e| format!("{}: {e}", include.display()))
    });
    compile(compiler, &root.join(PORTABLE_EXAMPLE), shaderc::ShaderKind::Fragment, &options).map(|_| ())
}

fn main() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let shader_dir = root.join("shaders-glsl");
    let out_dir = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    println!("cargo:rerun-if-changed=shaders-glsl");
    println!("cargo:rerun-if-changed=src/method_table.rs");
    println!("cargo:rerun-if-changed=src/water_bindings.rs");
    println!("cargo:rerun-if-changed={PORTABLE_EXAMPLE}");
    for entry in walk(&shader_dir) {
        println!("cargo:rerun-if-changed={}", entry.display());
    }

    let modules = modules();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get()).min(modules.len());
    // Each thread takes the next module until none is left; results land
    // in their module's slot, so the table keeps the declared order.
    type Compiled = Option<Result<Vec<u8>, String>>;
    let mut results: Vec<Compiled> = (0..modules.len()).map(|_| None).collect();
    let slots: Vec<std::sync::Mutex<&mut Compiled>> = results.iter_mut().map(std::sync::Mutex::new).collect();
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                let compiler = shaderc::Compiler::new().expect("shaderc compiler");
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some((_, source, defines)) = modules.get(i) else { break };
                    let path = shader_dir.join(source);
                    let mut options = compile_options(defines);
                    let lib = shader_dir.clone();
                    options.set_include_callback(move |requested, _kind, _from, _depth| {
                        let path = lib.join(requested);
                        std::fs::read_to_string(&path)
                            .map(|content| shaderc::ResolvedInclude {
                                resolved_name: path.display().to_string(),
                                content,
                            })
                            .map_err(|e| format!("{}: {e}", path.display()))
                    });
                    let result = compile(&compiler, &path, stage_of(source), &options).map(|artifact| {
                        if std::env::var_os("CARGO_FEATURE_DEBUG_INFO").is_some() {
                            artifact.as_binary_u8().to_vec()
                        } else {
                            strip_source(artifact.as_binary())
                        }
                    });
                    **slots[i].lock().expect("a slot") = Some(result);
                }
            });
        }
    });
    drop(slots);

    let mut table = String::from(
        "/// Generated by build.rs: every module, in the order build.rs declares them.\npub const SHADERS: &[Module] = &[\n",
    );
    let mut failures = Vec::new();
    for ((name, source, defines), result) in modules.iter().zip(results) {
        match result.expect("every module compiled") {
            Ok(bytes) => {
                let file = out_dir.join(format!("{name}.spv"));
                std::fs::write(&file, &bytes).expect("write SPIR-V");
                table.push_str(&format!(
                    "    Module {{ name: {name:?}, spirv: include_bytes!({:?}), specialization_ids: &{:?} }},\n",
                    file.display().to_string(),
                    specialization_ids(&bytes),
                ));
            }
            Err(e) => failures.push(format!("{name} (from {source} with {defines:?}):\n{e}")),
        }
    }
    let compiler = shaderc::Compiler::new().expect("shaderc compiler");
    if let Err(e) = check_portable_include(&compiler, &root) {
        failures.push(format!("{PORTABLE_EXAMPLE} (with {} alone):\n{e}", PORTABLE_INCLUDE.1));
    }
    if !failures.is_empty() {
        panic!("shader compilation failed:\n{}", failures.join("\n"));
    }
    table.push_str("];\n");
    std::fs::write(out_dir.join("shaders.rs"), table).expect("write shaders.rs");
}

/// The module without what only a debugger or a capture reads: the source
/// text (`OpSource`, `OpSourceContinued`, `OpSourceExtension`), the file
/// names (`OpString`) and the line table (`OpLine`, `OpNoLine`,
/// `OpModuleProcessed`). The names stay. The source text was 24 of the 29 MB
/// of SPIR-V the library embedded; the code itself is the same with and
/// without `-g` (the same instruction counts, opcode by opcode).
fn strip_source(words: &[u32]) -> Vec<u8> {
    const STRIPPED: [u32; 7] = [2, 3, 4, 7, 8, 317, 330];
    let mut kept: Vec<u32> = words[..5].to_vec();
    let mut at = 5;
    while at < words.len() {
        let count = (words[at] >> 16) as usize;
        assert!(count > 0 && at + count <= words.len(), "shaderc wrote malformed SPIR-V");
        if !STRIPPED.contains(&(words[at] & 0xffff)) {
            kept.extend_from_slice(&words[at..at + count]);
        }
        at += count;
    }
    kept.iter().flat_map(|w| w.to_le_bytes()).collect()
}

/// The IDs of the module's specialization constants: the literal of every
/// `OpDecorate %x SpecId N` (opcode 71, decoration 1), in the order they
/// appear. The shader analysis's test reads them again with its own
/// SPIR-V reader and requires the same.
fn specialization_ids(bytes: &[u8]) -> Vec<u32> {
    const OP_DECORATE: u32 = 71;
    const SPEC_ID: u32 = 1;
    let words: Vec<u32> = bytes.chunks_exact(4).map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]])).collect();
    let mut ids = Vec::new();
    let mut at = 5; // the header: magic, version, generator, bound, schema
    while at < words.len() {
        let count = (words[at] >> 16) as usize;
        let opcode = words[at] & 0xffff;
        assert!(count > 0 && at + count <= words.len(), "shaderc wrote malformed SPIR-V");
        if opcode == OP_DECORATE && count >= 4 && words[at + 2] == SPEC_ID {
            ids.push(words[at + 3]);
        }
        at += count;
    }
    ids
}

fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    if let Ok(entries) = std::fs::read_dir(dir) {
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                files.extend(walk(&path));
            } else {
                files.push(path);
            }
        }
    }
    files
}
