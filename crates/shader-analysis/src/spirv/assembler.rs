//! A hand-assembled module, for what the compiled shaders do not use, with
//! the opcodes and decorations the tests write, named from rspirv's tables.

use rspirv::spirv::{Decoration, Op, MAGIC_NUMBER};

use crate::error::{Error, Result};
use waterline_shaders as shaders;

pub fn compiled(name: &str) -> &'static [u8] {
    shaders::spirv(name).unwrap_or_else(|| panic!("build.rs compiles no module named {name}"))
}

pub fn is_unsupported<T: std::fmt::Debug>(result: Result<T>) -> bool {
    matches!(result, Err(Error::Unsupported(_)))
}

/// The opcodes the layout tests write.
pub mod op {
    use super::Op;
    pub const NAME: u32 = Op::Name as u32;
    pub const MEMBER_NAME: u32 = Op::MemberName as u32;
    pub const EXT_INST_IMPORT: u32 = Op::ExtInstImport as u32;
    pub const ENTRY_POINT: u32 = Op::EntryPoint as u32;
    pub const TYPE_VOID: u32 = Op::TypeVoid as u32;
    pub const TYPE_INT: u32 = Op::TypeInt as u32;
    pub const TYPE_FLOAT: u32 = Op::TypeFloat as u32;
    pub const TYPE_VECTOR: u32 = Op::TypeVector as u32;
    pub const TYPE_MATRIX: u32 = Op::TypeMatrix as u32;
    pub const TYPE_ARRAY: u32 = Op::TypeArray as u32;
    pub const TYPE_RUNTIME_ARRAY: u32 = Op::TypeRuntimeArray as u32;
    pub const TYPE_STRUCT: u32 = Op::TypeStruct as u32;
    pub const TYPE_FUNCTION: u32 = Op::TypeFunction as u32;
    pub const CONSTANT: u32 = Op::Constant as u32;
    pub const SPEC_CONSTANT: u32 = Op::SpecConstant as u32;
    pub const FUNCTION: u32 = Op::Function as u32;
    pub const FUNCTION_PARAMETER: u32 = Op::FunctionParameter as u32;
    pub const FUNCTION_END: u32 = Op::FunctionEnd as u32;
    pub const LABEL: u32 = Op::Label as u32;
    pub const RETURN: u32 = Op::Return as u32;
    pub const DECORATE: u32 = Op::Decorate as u32;
    pub const MEMBER_DECORATE: u32 = Op::MemberDecorate as u32;
}

/// The decorations the layout tests write.
pub mod decoration {
    use super::Decoration;
    pub const SPEC_ID: u32 = Decoration::SpecId as u32;
    pub const BLOCK: u32 = Decoration::Block as u32;
    pub const ROW_MAJOR: u32 = Decoration::RowMajor as u32;
    pub const ARRAY_STRIDE: u32 = Decoration::ArrayStride as u32;
    pub const MATRIX_STRIDE: u32 = Decoration::MatrixStride as u32;
    pub const OFFSET: u32 = Decoration::Offset as u32;
}

/// A hand-assembled module, for what the shaders do not use.
pub struct Assembler {
    pub words: Vec<u32>,
}

impl Assembler {
    pub fn new() -> Assembler {
        Assembler { words: vec![MAGIC_NUMBER, 0x0001_0000, 0, 100, 0] }
    }

    pub fn instruction(&mut self, opcode: u32, operands: &[u32]) -> &mut Assembler {
        self.words.push(((operands.len() as u32 + 1) << 16) | opcode);
        self.words.extend_from_slice(operands);
        self
    }

    pub fn name(&mut self, opcode: u32, ids: &[u32], name: &str) -> &mut Assembler {
        let mut bytes = name.as_bytes().to_vec();
        bytes.resize((bytes.len() / 4 + 1) * 4, 0);
        let mut operands = ids.to_vec();
        operands.extend(bytes.chunks_exact(4).map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]])));
        self.instruction(opcode, &operands)
    }

    pub fn bytes(&self) -> Vec<u8> {
        self.words.iter().flat_map(|w| w.to_le_bytes()).collect()
    }
}

/// `struct Light { vec3 position; float range; }` and
/// `Lights { layout(row_major) mat2x3 m; Light lights[2]; }`.
pub fn nested_module() -> Assembler {
    let (float, vec3, vec2, mat2x3, uint, two, light, lights_array, lights) = (1, 2, 3, 4, 5, 6, 7, 8, 9);
    let mut module = Assembler::new();
    module
        .name(op::NAME, &[lights], "Lights")
        .name(op::MEMBER_NAME, &[lights, 0], "m")
        .name(op::MEMBER_NAME, &[lights, 1], "lights")
        .name(op::NAME, &[light], "Light")
        .instruction(op::MEMBER_DECORATE, &[light, 0, decoration::OFFSET, 0])
        .instruction(op::MEMBER_DECORATE, &[light, 1, decoration::OFFSET, 12])
        .instruction(op::DECORATE, &[lights_array, decoration::ARRAY_STRIDE, 16])
        .instruction(op::MEMBER_DECORATE, &[lights, 0, decoration::ROW_MAJOR])
        .instruction(op::MEMBER_DECORATE, &[lights, 0, decoration::OFFSET, 0])
        .instruction(op::MEMBER_DECORATE, &[lights, 0, decoration::MATRIX_STRIDE, 16])
        .instruction(op::MEMBER_DECORATE, &[lights, 1, decoration::OFFSET, 48])
        .instruction(op::DECORATE, &[lights, decoration::BLOCK])
        .instruction(op::TYPE_FLOAT, &[float, 32])
        .instruction(op::TYPE_VECTOR, &[vec3, float, 3])
        .instruction(op::TYPE_VECTOR, &[vec2, float, 2])
        .instruction(op::TYPE_MATRIX, &[mat2x3, vec3, 2])
        .instruction(op::TYPE_INT, &[uint, 32, 0])
        .instruction(op::CONSTANT, &[uint, two, 2])
        .instruction(op::TYPE_STRUCT, &[light, vec3, float])
        .instruction(op::TYPE_ARRAY, &[lights_array, light, two])
        .instruction(op::TYPE_STRUCT, &[lights, mat2x3, lights_array]);
    module
}
