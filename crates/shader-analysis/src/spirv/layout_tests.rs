use super::*;
use crate::spirv::assembler::{compiled, decoration, is_unsupported, nested_module, op, Assembler};

fn member(name: &str, offset: u32, size: u32) -> BlockMember {
    BlockMember { name: name.to_owned(), offset, size }
}

#[test]
fn finds_the_frame_uniform_block() {
    let layout = block_layout(compiled("water.vert"), "Frame").unwrap();
    // std140: four mat4 of 64 bytes, nine vec4 of 16, an array of 4
    // vec4, a vec4, four floats, a vec2.
    let sizes = [
        ("view_proj", 64),
        ("reflection_view_proj", 64),
        ("inverse_view_proj", 64),
        ("inverse_reflection_view_proj", 64),
        ("water_colour", 16),
        ("water_grid", 16),
        ("wave_params", 16),
        ("sun_direction", 16),
        ("sun_colour", 16),
        ("ambient", 16),
        ("sky_zenith", 16),
        ("sky_horizon", 16),
        ("eye_from_origin", 16),
        ("moved_box", 4 * 16),
        ("moved_top", 16),
        ("waves", 6 * 16),
        ("displacement", 16),
        ("water_height", 4),
        ("sky_distance", 4),
        ("time", 4),
        ("global_distance", 4),
        ("typical_k", 8),
    ];
    let mut offset = 0;
    let expected: Vec<BlockMember> = sizes
        .iter()
        .map(|&(name, size)| {
            let m = member(name, offset, size);
            offset += size;
            m
        })
        .collect();
    assert_eq!(layout.name, "Frame");
    assert_eq!(layout.members, expected);
    assert_eq!(layout.size, 616);
}

#[test]
fn sizes_a_mat3_push_constant_by_its_matrix_stride() {
    let layout = block_layout(compiled("scene_main.vert"), "Draw").unwrap();
    let expected = vec![member("model", 0, 64), member("normal_matrix", 64, 48), member("colour", 112, 16)];
    assert_eq!(layout.members, expected);
    assert_eq!(layout.size, 128);
}

#[test]
fn sizes_an_array_by_its_array_stride() {
    let layout = block_layout(compiled("waves_height.comp"), "Waves").unwrap();
    assert_eq!(layout.members, vec![member("waves", 0, 96), member("params", 96, 16)]);
    assert_eq!(layout.size, 112);
}

#[test]
fn lists_the_blocks_a_module_declares() {
    assert_eq!(block_names(compiled("water.vert")).unwrap(), ["Frame"]);
    let mut scene = block_names(compiled("scene_main.vert")).unwrap();
    scene.sort();
    assert_eq!(scene, ["Draw", "Frame"]);
}

#[test]
fn every_compiled_module_parses() {
    for &waterline_shaders::Module { name, spirv: bytes, .. } in waterline_shaders::SHADERS {
        for block in block_names(bytes).unwrap_or_else(|e| panic!("{name}: {e}")) {
            block_layout(bytes, &block).unwrap_or_else(|e| panic!("{name}, block {block}: {e}"));
        }
    }
}

#[test]
fn reads_a_big_endian_module() {
    let little = compiled("scene_main.vert");
    let big: Vec<u8> = little.chunks_exact(4).flat_map(|w| [w[3], w[2], w[1], w[0]]).collect();
    assert_eq!(block_layout(&big, "Draw").unwrap(), block_layout(little, "Draw").unwrap());
}

#[test]
fn sizes_nested_structs_and_row_major_matrices() {
    let bytes = nested_module().bytes();
    let light = block_layout(&bytes, "Light").unwrap();
    assert_eq!(light.members, vec![member("", 0, 12), member("", 12, 4)]);
    assert_eq!(light.size, 16);
    let lights = block_layout(&bytes, "Lights").unwrap();
    // Row-major mat2x3: three rows of one 16-byte stride each.
    assert_eq!(lights.members, vec![member("m", 0, 48), member("lights", 48, 32)]);
    assert_eq!(lights.size, 80);
    assert_eq!(block_names(&bytes).unwrap(), ["Lights"]);
}

#[test]
fn a_runtime_array_spans_nothing() {
    // `buffer Items { vec3 first; float items[]; }`, std430.
    let (float, vec3, items, block) = (1, 2, 3, 4);
    let mut module = Assembler::new();
    module
        .name(op::NAME, &[block], "Items")
        .instruction(op::DECORATE, &[items, decoration::ARRAY_STRIDE, 4])
        .instruction(op::MEMBER_DECORATE, &[block, 0, decoration::OFFSET, 0])
        .instruction(op::MEMBER_DECORATE, &[block, 1, decoration::OFFSET, 12])
        .instruction(op::DECORATE, &[block, decoration::BLOCK])
        .instruction(op::TYPE_FLOAT, &[float, 32])
        .instruction(op::TYPE_VECTOR, &[vec3, float, 3])
        .instruction(op::TYPE_RUNTIME_ARRAY, &[items, float])
        .instruction(op::TYPE_STRUCT, &[block, vec3, items]);
    let layout = block_layout(&module.bytes(), "Items").unwrap();
    assert_eq!(layout.members, vec![member("", 0, 12), member("", 12, 0)]);
    assert_eq!(layout.size, 12);
}

#[test]
fn finds_specialization_constants() {
    // A float constant with SpecId 3, an int one with SpecId 1, in a
    // module with an empty `main` (spirq reflects per entry point).
    let (void, function_type, main, label) = (5, 6, 7, 8);
    let mut module = Assembler::new();
    module
        .name(op::ENTRY_POINT, &[4, main], "main")
        .instruction(op::DECORATE, &[3, decoration::SPEC_ID, 3])
        .instruction(op::DECORATE, &[4, decoration::SPEC_ID, 1])
        .instruction(op::TYPE_FLOAT, &[1, 32])
        .instruction(op::TYPE_INT, &[2, 32, 0])
        .instruction(op::SPEC_CONSTANT, &[1, 3, 0])
        .instruction(op::SPEC_CONSTANT, &[2, 4, 7])
        .instruction(op::TYPE_VOID, &[void])
        .instruction(op::TYPE_FUNCTION, &[function_type, void])
        .instruction(op::FUNCTION, &[void, main, 0, function_type])
        .instruction(op::LABEL, &[label])
        .instruction(op::RETURN, &[])
        .instruction(op::FUNCTION_END, &[]);
    assert_eq!(float_specialization_ids(&module.bytes()).expect("parses"), [3]);
    assert_eq!(specialization_ids(&module.bytes()).expect("parses"), [1, 3]);
    assert!(specialization_ids(compiled("water.vert")).expect("parses").is_empty());
}

#[test]
fn rejects_what_is_not_spirv() {
    let good = nested_module().bytes();
    assert!(is_unsupported(block_layout(&[], "Lights")));
    assert!(is_unsupported(block_layout(&good[..good.len() - 2], "Lights")));
    assert!(is_unsupported(block_layout(&good[4..], "Lights")));
    // The last instruction cut short, and one with a word count of 0.
    assert!(is_unsupported(block_layout(&good[..good.len() - 4], "Lights")));
    let mut zero = nested_module();
    zero.words.push(0);
    assert!(is_unsupported(block_layout(&zero.bytes(), "Lights")));
    let mut unterminated = nested_module();
    unterminated.instruction(op::NAME, &[1, u32::from_le_bytes(*b"abcd")]);
    assert!(is_unsupported(block_layout(&unterminated.bytes(), "Lights")));
}

#[test]
fn rejects_layouts_it_cannot_size() {
    assert!(is_unsupported(block_layout(compiled("water.vert"), "Draw")));
    // A struct without Offset decorations.
    let mut module = Assembler::new();
    module.name(op::NAME, &[2], "Plain").instruction(op::TYPE_FLOAT, &[1, 32]).instruction(op::TYPE_STRUCT, &[2, 1]);
    assert!(is_unsupported(block_layout(&module.bytes(), "Plain")));
    // An array whose length is a specialization constant.
    let mut module = Assembler::new();
    module
        .name(op::NAME, &[5], "Sized")
        .instruction(op::MEMBER_DECORATE, &[5, 0, decoration::OFFSET, 0])
        .instruction(op::DECORATE, &[4, decoration::ARRAY_STRIDE, 4])
        .instruction(op::TYPE_FLOAT, &[1, 32])
        .instruction(op::TYPE_INT, &[2, 32, 0])
        .instruction(op::SPEC_CONSTANT, &[2, 3, 4])
        .instruction(op::TYPE_ARRAY, &[4, 1, 3])
        .instruction(op::TYPE_STRUCT, &[5, 4]);
    assert!(is_unsupported(block_layout(&module.bytes(), "Sized")));
    // A struct that contains itself.
    let mut module = Assembler::new();
    module
        .name(op::NAME, &[1], "Loop")
        .instruction(op::MEMBER_DECORATE, &[1, 0, decoration::OFFSET, 0])
        .instruction(op::TYPE_STRUCT, &[1, 1]);
    assert!(is_unsupported(block_layout(&module.bytes(), "Loop")));
    // An array of itself, and a length that is a float.
    let mut module = Assembler::new();
    module
        .name(op::NAME, &[5], "Arrays")
        .instruction(op::MEMBER_DECORATE, &[5, 0, decoration::OFFSET, 0])
        .instruction(op::DECORATE, &[4, decoration::ARRAY_STRIDE, 4])
        .instruction(op::TYPE_FLOAT, &[1, 32])
        .instruction(op::CONSTANT, &[1, 3, 2])
        .instruction(op::TYPE_ARRAY, &[4, 4, 3])
        .instruction(op::TYPE_STRUCT, &[5, 4]);
    assert!(is_unsupported(block_layout(&module.bytes(), "Arrays")));
}

/// What build.rs read off each module for the renderer (its specialization
/// constants) is what this crate's reader finds.
#[test]
fn the_build_reads_the_specialization_ids_this_reader_does() {
    for module in waterline_shaders::SHADERS {
        let read = specialization_ids(module.spirv).unwrap_or_else(|e| panic!("{}: {e}", module.name));
        let mut built = module.specialization_ids.to_vec();
        let mut read_sorted = read.clone();
        built.sort_unstable();
        read_sorted.sort_unstable();
        assert_eq!(built, read_sorted, "{}", module.name);
    }
    assert!(
        waterline_shaders::SHADERS.iter().any(|m| !m.specialization_ids.is_empty()),
        "some module (the march's) declares specialization constants"
    );
}
