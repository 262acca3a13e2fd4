//! Host structs shared with shaders have the layout the compiled SPIR-V gives
//! their blocks: in every module that declares the block, each member sits at
//! the offset of the host field in the same place and spans that field's
//! size, the names agree, and the block's size is the struct's size.

use waterline::passes::frame::{DrawPush, FrameUniforms};
use waterline::scene::MAX_WAVES;
use waterline_shader_analysis::spirv::{self, BlockLayout};
use waterline_shaders::SHADERS;

/// One field of a host struct, from `offset_of!` and `size_of`.
struct HostField {
    name: &'static str,
    offset: usize,
    size: usize,
}

/// The size of the field that `field` projects to.
fn field_size<S, F>(_field: fn(&S) -> &F) -> usize {
    std::mem::size_of::<F>()
}

/// The fields of a host struct, listed in the order of the GLSL block.
macro_rules! host_fields {
    ($host:ty { $($field:ident),+ $(,)? }) => {
        vec![$(HostField {
            name: stringify!($field),
            offset: std::mem::offset_of!($host, $field),
            size: field_size(|s: &$host| &s.$field),
        }),+]
    };
}

/// Every module of `SHADERS` that declares `block`, with its layout there.
fn declarations(block: &str) -> Vec<(&'static str, BlockLayout)> {
    SHADERS
        .iter()
        .filter(|&&waterline_shaders::Module { name: module, spirv: bytes, .. }| {
            spirv::block_names(bytes).unwrap_or_else(|e| panic!("{module}: {e}")).iter().any(|name| name == block)
        })
        .map(|&waterline_shaders::Module { name: module, spirv: bytes, .. }| {
            let layout = spirv::block_layout(bytes, block).unwrap_or_else(|e| panic!("{module}, block {block}: {e}"));
            (module, layout)
        })
        .collect()
}

/// Checks `block` against the host struct `host` in every module that
/// declares it, `expected` among them, and reports all differences at once.
fn check(host: &str, host_size: usize, fields: &[HostField], block: &str, expected: &[&str]) {
    let found = declarations(block);
    let mut problems = Vec::new();
    for module in expected {
        if !found.iter().any(|(name, _)| name == module) {
            problems.push(format!("{module} does not declare block {block}"));
        }
    }
    for (module, layout) in &found {
        let at = format!("{module}, block {block} vs {host}");
        if layout.members.len() != fields.len() {
            problems.push(format!(
                "{at}: {} members in the SPIR-V, {} fields on the host",
                layout.members.len(),
                fields.len()
            ));
        }
        for (index, (member, field)) in layout.members.iter().zip(fields).enumerate() {
            if member.name != field.name {
                problems.push(format!(
                    "{at}: member {index} is '{}' in the SPIR-V, '{}' on the host",
                    member.name, field.name
                ));
            }
            if member.offset as usize != field.offset {
                problems.push(format!(
                    "{at}: '{}' is at byte {} in the SPIR-V, {} on the host",
                    field.name, member.offset, field.offset
                ));
            }
            if member.size as usize != field.size {
                problems.push(format!(
                    "{at}: '{}' spans {} bytes in the SPIR-V, {} on the host",
                    field.name, member.size, field.size
                ));
            }
        }
        if layout.size as usize != host_size {
            problems.push(format!(
                "{at}: the block is {} bytes in the SPIR-V, the struct {host_size} on the host",
                layout.size
            ));
        }
    }
    assert!(problems.is_empty(), "layout mismatches:\n{}", problems.join("\n"));
}

#[test]
fn frame_uniforms_match_the_frame_block() {
    let fields = host_fields!(FrameUniforms {
        view_proj,
        reflection_view_proj,
        inverse_view_proj,
        inverse_reflection_view_proj,
        water_colour,
        water_grid,
        wave_params,
        sun_direction,
        sun_colour,
        ambient,
        sky_zenith,
        sky_horizon,
        eye_from_origin,
        moved_box,
        moved_top,
        waves,
        displacement,
        water_height,
        sky_distance,
        time,
        global_distance,
        typical_k,
    });
    let expected = [
        "water_typical.frag",
        "water_dbs.frag",
        "water_dbp.frag",
        "water_typical_analysis.frag",
        "water_dbs_analysis.frag",
        "water_dbp_analysis.frag",
        "scene_main.vert",
        "sky_main.frag",
        // The displaced mesh reads the waves.
        "water.vert",
    ];
    let size = std::mem::size_of::<FrameUniforms>();
    check("FrameUniforms", size, &fields, "Frame", &expected);
}

#[test]
fn draw_push_matches_the_draw_block() {
    let fields = host_fields!(DrawPush { model, normal_matrix, colour });
    let expected = ["scene_main.vert", "scene_reflection.vert", "scene_lit.frag"];
    check("DrawPush", std::mem::size_of::<DrawPush>(), &fields, "Draw", &expected);
}

/// `HeightPush` in crates/waterline/src/passes/waves.rs is private, so its size is checked
/// through what it is made of: `MAX_WAVES` vec4 waves and one vec4 of
/// parameters, `repr(C)` with no padding (6 * 16 + 16 = 112 bytes).
#[test]
fn height_push_matches_the_waves_block() {
    let vec4 = std::mem::size_of::<[f32; 4]>();
    let fields = [
        HostField { name: "waves", offset: 0, size: MAX_WAVES * vec4 },
        HostField { name: "params", offset: MAX_WAVES * vec4, size: vec4 },
    ];
    let size = MAX_WAVES * vec4 + vec4;
    check("HeightPush", size, &fields, "Waves", &["waves_height.comp"]);
}

/// The march's pipelines, with every refraction lookup and wave filter (and the optics
/// test's, which runs the march's box test) fill every specialization
/// constant their shaders declare (the boxes
/// of `march_fixed_constants`, which hold no camera), and no other module
/// declares any.
#[test]
fn march_constants_fill_the_march_shaders() {
    use waterline::passes::frame::MARCH_CONSTANTS;
    // The march's also say whether they read the boxes around what a frame
    // moved: one more.
    let with_boxes = [("water_march.frag", 1), ("water_march_analysis.frag", 1), ("optics_test.comp", 0)];
    for &waterline_shaders::Module { name: module, spirv: bytes, .. } in SHADERS {
        let ids = spirv::specialization_ids(bytes).unwrap_or_else(|e| panic!("{module}: {e}"));
        // The march with every refraction lookup and wave filter.
        let march = ["water_march_refraction_", "water_march_waves_", "water_march_analysis_waves_"]
            .iter()
            .any(|prefix| module.starts_with(prefix))
            .then_some(&("", 1));
        if let Some((_, more)) = with_boxes.iter().find(|(m, _)| *m == module).or(march) {
            assert_eq!(ids, (0..(MARCH_CONSTANTS + more) as u32).collect::<Vec<_>>(), "{module}");
            assert_eq!(spirv::float_specialization_ids(bytes).expect("parses"), ids, "{module}: all floats");
        } else {
            assert!(ids.is_empty(), "{module} declares specialization constants {ids:?}");
        }
    }
}

/// The water pass's set 1, read back from every water and glint module:
/// each sampler sits at the binding `WaterBinding` gives its name, so that
/// two samplers of one type swapped in the GLSL fail here. Every binding is
/// declared by some module, and the shading variants of the paper's
/// methods declare the six maps they read.
#[test]
fn the_water_bindings_are_waterbindings() {
    use waterline_shaders::water_bindings::WaterBinding;
    let mut seen = std::collections::HashSet::new();
    let mut modules = 0;
    for module in SHADERS.iter().filter(|m| m.name.starts_with("water") || m.name.starts_with("glint")) {
        if module.name.ends_with(".vert") {
            continue;
        }
        modules += 1;
        let bindings = spirv::descriptor_bindings(module.spirv).unwrap_or_else(|e| panic!("{}: {e}", module.name));
        for b in bindings.iter().filter(|b| b.set == 1) {
            let expected: Vec<u32> =
                WaterBinding::ALL.iter().filter(|w| w.glsl_name() == b.name).map(|w| w.binding()).collect();
            assert!(
                expected.contains(&b.binding),
                "{}: {} at binding {}, where WaterBinding has {expected:?}",
                module.name,
                b.name,
                b.binding
            );
            seen.insert(b.binding);
        }
        if module.name == "water_dbs.frag" {
            let names: Vec<&str> = bindings.iter().filter(|b| b.set == 1).map(|b| b.name.as_str()).collect();
            for name in ["reflection_map", "refraction_map", "normal_map", "fresnel_table", "reflection_distance"] {
                assert!(names.contains(&name), "water_dbs.frag declares no {name}: {names:?}");
            }
        }
    }
    assert!(modules > 100, "only {modules} water modules");
    let all: std::collections::HashSet<u32> = WaterBinding::ALL.iter().map(|w| w.binding()).collect();
    assert_eq!(seen, all, "bindings no module declares");
}
