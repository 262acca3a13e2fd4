//! Just enough SPIR-V reflection to check host structs shared with shaders
//! against the compiled modules: the members of a block type found by its
//! `OpName`, each with the byte offset the compiler gave it and the size of
//! its type, and the block's size. No dependency: the module's words are read
//! as the SPIR-V specification's section 2.3 ("Physical Layout") lays them
//! out, and anything this module does not understand is an
//! `Error::Unsupported`, never a panic.

use std::collections::HashMap;

use crate::error::{Error, Result};

const MAGIC: u32 = 0x0723_0203;
/// Magic, version, generator, id bound, schema.
const HEADER_WORDS: usize = 5;
/// Guards the size computation against a malformed module whose structs
/// contain themselves; real blocks nest a few levels at most.
const MAX_NESTING: u32 = 64;

/// The opcodes read here (specification section 3.52).
mod op {
    pub const NAME: u32 = 5;
    pub const MEMBER_NAME: u32 = 6;
    pub const TYPE_VOID: u32 = 19;
    pub const TYPE_INT: u32 = 21;
    pub const TYPE_FLOAT: u32 = 22;
    pub const TYPE_VECTOR: u32 = 23;
    pub const TYPE_MATRIX: u32 = 24;
    pub const TYPE_ARRAY: u32 = 28;
    pub const TYPE_STRUCT: u32 = 30;
    /// The last type declaration with a result id in its first operand.
    pub const TYPE_PIPE: u32 = 38;
    pub const CONSTANT: u32 = 43;
    pub const SPEC_CONSTANT: u32 = 50;
    pub const DECORATE: u32 = 71;
    pub const MEMBER_DECORATE: u32 = 72;
}

/// The decorations read here (specification section 3.20).
mod decoration {
    pub const BLOCK: u32 = 2;
    pub const BUFFER_BLOCK: u32 = 3;
    pub const ROW_MAJOR: u32 = 4;
    pub const ARRAY_STRIDE: u32 = 6;
    pub const MATRIX_STRIDE: u32 = 7;
    pub const OFFSET: u32 = 35;
}

/// One member of a block, as the SPIR-V lays it out.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BlockMember {
    /// From `OpMemberName`; empty when the module carries no name for it.
    pub name: String,
    /// Bytes from the start of the block (the `Offset` decoration).
    pub offset: u32,
    /// Bytes the member's type spans: matrices and arrays by their strides,
    /// so a `mat3` with a 16-byte stride spans 48.
    pub size: u32,
}

/// A block's members in declaration order, and its size: the end of its last
/// byte (`max(offset + size)`), without any rounding up to an alignment.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BlockLayout {
    pub name: String,
    pub members: Vec<BlockMember>,
    pub size: u32,
}

/// The layout of the struct type named `block_name` (normally a uniform,
/// storage or push-constant block) in the module `spirv_bytes`.
pub fn block_layout(spirv_bytes: &[u8], block_name: &str) -> Result<BlockLayout> {
    let module = Module::parse(spirv_bytes).map_err(unsupported)?;
    let mut candidates = module.structs.iter().filter(|id| module.names.get(id).is_some_and(|n| n == block_name));
    let id = match (candidates.next(), candidates.next()) {
        (Some(id), None) => *id,
        (None, _) => {
            let blocks = module.block_names().join(", ");
            return Err(unsupported(format!("no struct type named '{block_name}' (the module's blocks: {blocks})")));
        }
        (Some(_), Some(_)) => return Err(unsupported(format!("more than one struct type is named '{block_name}'"))),
    };
    let (members, size) = module.struct_layout(id, 0).map_err(unsupported)?;
    Ok(BlockLayout { name: block_name.to_owned(), members, size })
}

/// The names of the blocks laid out in memory (uniform, storage and
/// push-constant blocks: decorated `Block` or `BufferBlock`, with an `Offset`
/// on every member) that `spirv_bytes` declares, in declaration order.
/// Interface blocks such as `gl_PerVertex` have no offsets and are left out.
/// A block the shader never uses is usually not declared at all: the
/// optimiser removes it.
pub fn block_names(spirv_bytes: &[u8]) -> Result<Vec<String>> {
    Ok(Module::parse(spirv_bytes).map_err(unsupported)?.block_names())
}

/// What the parser reports: a message, which the public functions turn
/// into `Error::Unsupported`.
type Parsed<T> = std::result::Result<T, String>;

fn unsupported(message: String) -> Error {
    Error::Unsupported(format!("SPIR-V: {message}"))
}

#[derive(Debug)]
enum Type {
    /// `OpTypeInt` or `OpTypeFloat`.
    Scalar {
        bytes: u32,
        integer: bool,
    },
    Vector {
        component: u32,
        count: u32,
    },
    Matrix {
        column: u32,
        columns: u32,
    },
    Array {
        element: u32,
        length: u32,
    },
    Struct {
        members: Vec<u32>,
    },
    /// Any other type declaration, kept for the error message.
    Other {
        opcode: u32,
    },
}

#[derive(Debug)]
struct Constant {
    type_id: u32,
    words: Vec<u32>,
    specialization: bool,
}

/// A decoration's kind and its first literal, where it has one.
#[derive(Clone, Copy, Debug)]
struct Decoration {
    kind: u32,
    value: Option<u32>,
}

/// How the enclosing member lays out a matrix (member decorations).
#[derive(Clone, Copy, Debug)]
struct MatrixLayout {
    stride: Option<u32>,
    row_major: bool,
}

/// The parts of a module that describe types and their layout.
#[derive(Debug, Default)]
struct Module {
    names: HashMap<u32, String>,
    member_names: HashMap<(u32, u32), String>,
    decorations: HashMap<u32, Vec<Decoration>>,
    member_decorations: HashMap<(u32, u32), Vec<Decoration>>,
    types: HashMap<u32, Type>,
    constants: HashMap<u32, Constant>,
    /// Struct type ids in declaration order.
    structs: Vec<u32>,
}

impl Module {
    fn parse(bytes: &[u8]) -> Parsed<Module> {
        let words = words(bytes)?;
        let mut module = Module::default();
        let mut at = HEADER_WORDS;
        while at < words.len() {
            let word_count = (words[at] >> 16) as usize;
            let opcode = words[at] & 0xffff;
            if word_count == 0 {
                return Err(format!("instruction at word {at} (opcode {opcode}) has a word count of 0"));
            }
            let Some(instruction) = words.get(at..at + word_count) else {
                return Err(format!(
                    "instruction at word {at} (opcode {opcode}) needs {word_count} words; the module ends after {}",
                    words.len() - at
                ));
            };
            module.read(opcode, &Operands { words: &instruction[1..], at, opcode })?;
            at += word_count;
        }
        Ok(module)
    }

    fn read(&mut self, opcode: u32, operands: &Operands) -> Parsed<()> {
        match opcode {
            op::NAME => {
                self.names.insert(operands.get(0)?, operands.string(1)?);
            }
            op::MEMBER_NAME => {
                self.member_names.insert((operands.get(0)?, operands.get(1)?), operands.string(2)?);
            }
            op::DECORATE => {
                let target = operands.get(0)?;
                let found = Decoration { kind: operands.get(1)?, value: operands.words.get(2).copied() };
                self.decorations.entry(target).or_default().push(found);
            }
            op::MEMBER_DECORATE => {
                let target = (operands.get(0)?, operands.get(1)?);
                let found = Decoration { kind: operands.get(2)?, value: operands.words.get(3).copied() };
                self.member_decorations.entry(target).or_default().push(found);
            }
            op::TYPE_INT | op::TYPE_FLOAT => {
                let width = operands.get(1)?;
                if width == 0 || !width.is_multiple_of(8) {
                    return Err(format!("type %{} is {width} bits wide", operands.get(0)?));
                }
                let scalar = Type::Scalar { bytes: width / 8, integer: opcode == op::TYPE_INT };
                self.types.insert(operands.get(0)?, scalar);
            }
            op::TYPE_VECTOR => {
                let vector = Type::Vector { component: operands.get(1)?, count: operands.get(2)? };
                self.types.insert(operands.get(0)?, vector);
            }
            op::TYPE_MATRIX => {
                let matrix = Type::Matrix { column: operands.get(1)?, columns: operands.get(2)? };
                self.types.insert(operands.get(0)?, matrix);
            }
            op::TYPE_ARRAY => {
                let array = Type::Array { element: operands.get(1)?, length: operands.get(2)? };
                self.types.insert(operands.get(0)?, array);
            }
            op::TYPE_STRUCT => {
                let id = operands.get(0)?;
                self.types.insert(id, Type::Struct { members: operands.words[1..].to_vec() });
                self.structs.push(id);
            }
            op::TYPE_VOID..=op::TYPE_PIPE => {
                self.types.insert(operands.get(0)?, Type::Other { opcode });
            }
            op::CONSTANT | op::SPEC_CONSTANT => {
                let constant = Constant {
                    type_id: operands.get(0)?,
                    words: operands.words[2.min(operands.words.len())..].to_vec(),
                    specialization: opcode == op::SPEC_CONSTANT,
                };
                self.constants.insert(operands.get(1)?, constant);
            }
            _ => {}
        }
        Ok(())
    }

    fn block_names(&self) -> Vec<String> {
        self.structs
            .iter()
            .filter(|id| {
                self.has_decoration(**id, decoration::BLOCK) || self.has_decoration(**id, decoration::BUFFER_BLOCK)
            })
            .filter(|id| self.has_offsets(**id))
            .filter_map(|id| self.names.get(id).cloned())
            .collect()
    }

    /// Whether every member of struct `id` has an `Offset` decoration.
    fn has_offsets(&self, id: u32) -> bool {
        let Some(Type::Struct { members }) = self.types.get(&id) else {
            return false;
        };
        (0u32..).zip(members).all(|(index, _)| {
            self.member_decorations
                .get(&(id, index))
                .is_some_and(|all| all.iter().any(|d| d.kind == decoration::OFFSET))
        })
    }

    fn has_decoration(&self, id: u32, kind: u32) -> bool {
        self.decorations.get(&id).is_some_and(|all| all.iter().any(|d| d.kind == kind))
    }

    /// The literal of decoration `kind` on `id`; `None` when `id` lacks it.
    fn decoration_value(&self, id: u32, kind: u32) -> Parsed<Option<u32>> {
        value_of(self.decorations.get(&id), kind).map_err(|()| format!("decoration {kind} on %{id} has no value"))
    }

    fn member_decoration_value(&self, member: (u32, u32), kind: u32) -> Parsed<Option<u32>> {
        value_of(self.member_decorations.get(&member), kind)
            .map_err(|()| format!("decoration {kind} on member {} of %{} has no value", member.1, member.0))
    }

    fn describe(&self, id: u32) -> String {
        match self.names.get(&id) {
            Some(name) if !name.is_empty() => format!("%{id} ('{name}')"),
            _ => format!("%{id}"),
        }
    }

    /// The members of struct `id` and its size, `max(offset + size)`.
    fn struct_layout(&self, id: u32, depth: u32) -> Parsed<(Vec<BlockMember>, u32)> {
        let Some(Type::Struct { members: member_types }) = self.types.get(&id) else {
            return Err(format!("{} is not a struct type", self.describe(id)));
        };
        let mut members = Vec::with_capacity(member_types.len());
        let mut end = 0u32;
        for (index, &member_type) in (0u32..).zip(member_types) {
            let key = (id, index);
            let name = self.member_names.get(&key).cloned().unwrap_or_default();
            let Some(offset) = self.member_decoration_value(key, decoration::OFFSET)? else {
                return Err(format!("member {index} ('{name}') of {} has no Offset decoration", self.describe(id)));
            };
            let matrix = MatrixLayout {
                stride: self.member_decoration_value(key, decoration::MATRIX_STRIDE)?,
                row_major: self
                    .member_decorations
                    .get(&key)
                    .is_some_and(|all| all.iter().any(|d| d.kind == decoration::ROW_MAJOR)),
            };
            // Only the outermost struct names the member, so that a struct
            // that contains itself gives one line, not one per level.
            let size = self.type_size(member_type, matrix, depth).map_err(|e| match depth {
                0 => format!("member {index} ('{name}') of {}: {e}", self.describe(id)),
                _ => e,
            })?;
            let member_end = offset
                .checked_add(size)
                .ok_or_else(|| format!("member {index} ('{name}') of {} ends past 4 GiB", self.describe(id)))?;
            end = end.max(member_end);
            members.push(BlockMember { name, offset, size });
        }
        Ok((members, end))
    }

    /// Bytes a value of type `id` spans inside a block; `matrix` is the
    /// enclosing member's matrix layout, which an array passes on to its
    /// matrix elements.
    fn type_size(&self, id: u32, matrix: MatrixLayout, depth: u32) -> Parsed<u32> {
        if depth > MAX_NESTING {
            return Err(format!("type {} nests more than {MAX_NESTING} levels deep", self.describe(id)));
        }
        let overflow = || format!("type {} is larger than 4 GiB", self.describe(id));
        match self.types.get(&id) {
            Some(Type::Scalar { bytes, .. }) => Ok(*bytes),
            Some(Type::Vector { component, count }) => match self.types.get(component) {
                Some(Type::Scalar { bytes, .. }) => bytes.checked_mul(*count).ok_or_else(overflow),
                _ => Err(format!("vector type %{id} has a component type %{component} that is not a scalar")),
            },
            Some(Type::Matrix { column, columns }) => {
                let Some(Type::Vector { count: rows, .. }) = self.types.get(column) else {
                    return Err(format!("matrix type %{id} has a column type %{column} that is not a vector"));
                };
                let Some(stride) = matrix.stride else {
                    return Err(format!("matrix type %{id} is used without a MatrixStride decoration"));
                };
                // A row-major matrix stores one stride per row.
                let strides = if matrix.row_major { *rows } else { *columns };
                strides.checked_mul(stride).ok_or_else(overflow)
            }
            Some(Type::Array { element, length }) => {
                let Some(stride) = self.decoration_value(id, decoration::ARRAY_STRIDE)? else {
                    return Err(format!("array type %{id} has no ArrayStride decoration"));
                };
                // Elements are `stride` apart; one that spans more would
                // overlap the next.
                let element_size = self.type_size(*element, matrix, depth + 1)?;
                if element_size > stride {
                    return Err(format!(
                        "array type %{id} has an ArrayStride of {stride}, less than its element's size {element_size}"
                    ));
                }
                self.array_length(*length)?.checked_mul(stride).ok_or_else(overflow)
            }
            Some(Type::Struct { .. }) => Ok(self.struct_layout(id, depth + 1)?.1),
            Some(Type::Other { opcode }) => {
                Err(format!("type {} (opcode {opcode}) is not supported", self.describe(id)))
            }
            None => Err(format!("%{id} is not a type declared before its use")),
        }
    }

    /// The value of the integer constant `id`, an array's length.
    fn array_length(&self, id: u32) -> Parsed<u32> {
        let Some(constant) = self.constants.get(&id) else {
            return Err(format!("array length %{id} is not an OpConstant"));
        };
        if constant.specialization {
            return Err(format!("array length {} is a specialization constant", self.describe(id)));
        }
        if !matches!(self.types.get(&constant.type_id), Some(Type::Scalar { integer: true, .. })) {
            return Err(format!("array length %{id} is not an integer constant"));
        }
        // Wider literals take several words, low-order word first.
        match constant.words.as_slice() {
            [low] => Ok(*low),
            [low, rest @ ..] if rest.iter().all(|w| *w == 0) => Ok(*low),
            [] => Err(format!("array length %{id} has no value")),
            _ => Err(format!("array length %{id} does not fit 32 bits")),
        }
    }
}

/// `Ok(None)` when no decoration of `kind` is there, `Err(())` when one is
/// there without its literal.
fn value_of(decorations: Option<&Vec<Decoration>>, kind: u32) -> std::result::Result<Option<u32>, ()> {
    match decorations.and_then(|all| all.iter().find(|d| d.kind == kind)) {
        Some(Decoration { value: Some(value), .. }) => Ok(Some(*value)),
        Some(Decoration { value: None, .. }) => Err(()),
        None => Ok(None),
    }
}

/// The operands of one instruction (the words after its first), for reading
/// with bounds checks.
struct Operands<'a> {
    words: &'a [u32],
    at: usize,
    opcode: u32,
}

impl Operands<'_> {
    fn get(&self, index: usize) -> Parsed<u32> {
        self.words
            .get(index)
            .copied()
            .ok_or_else(|| format!("instruction at word {} (opcode {}) has no operand {index}", self.at, self.opcode))
    }

    /// A literal string from operand `index` on: UTF-8, NUL-terminated,
    /// packed four bytes a word with the first byte in the low-order bits.
    fn string(&self, index: usize) -> Parsed<String> {
        let rest = self.words.get(index..).unwrap_or_default();
        let bytes: Vec<u8> = rest.iter().flat_map(|w| w.to_le_bytes()).collect();
        let Some(end) = bytes.iter().position(|b| *b == 0) else {
            return Err(format!("instruction at word {} (opcode {}) has an unterminated string", self.at, self.opcode));
        };
        String::from_utf8(bytes[..end].to_vec()).map_err(|_| {
            format!("instruction at word {} (opcode {}) has a string that is not UTF-8", self.at, self.opcode)
        })
    }
}

/// The module's words, in either byte order (the magic number tells which).
fn words(bytes: &[u8]) -> Parsed<Vec<u32>> {
    if !bytes.len().is_multiple_of(4) {
        return Err(format!("a module of {} bytes is not a whole number of words", bytes.len()));
    }
    if bytes.len() < HEADER_WORDS * 4 {
        return Err(format!("a module of {} bytes is shorter than the {HEADER_WORDS}-word header", bytes.len()));
    }
    let magic = [bytes[0], bytes[1], bytes[2], bytes[3]];
    let read: fn([u8; 4]) -> u32 = if u32::from_le_bytes(magic) == MAGIC {
        u32::from_le_bytes
    } else if u32::from_be_bytes(magic) == MAGIC {
        u32::from_be_bytes
    } else {
        return Err(format!("magic number {:#010x} is not SPIR-V's", u32::from_le_bytes(magic)));
    };
    Ok(bytes.chunks_exact(4).map(|w| read([w[0], w[1], w[2], w[3]])).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::shaders;

    fn compiled(name: &str) -> &'static [u8] {
        shaders::spirv(name).unwrap_or_else(|| panic!("build.rs compiles no module named {name}"))
    }

    fn member(name: &str, offset: u32, size: u32) -> BlockMember {
        BlockMember { name: name.to_owned(), offset, size }
    }

    #[test]
    fn finds_the_frame_uniform_block() {
        let layout = block_layout(compiled("water.vert"), "Frame").unwrap();
        let names = [
            "view_proj",
            "reflection_view_proj",
            "inverse_view_proj",
            "inverse_reflection_view_proj",
            "water",
            "water_colour",
            "water_grid",
            "wave_params",
            "typical",
            "sun_direction",
            "sun_colour",
            "ambient",
            "sky_zenith",
            "sky_horizon",
        ];
        // std140: four mat4 of 64 bytes, then ten vec4 of 16.
        let expected: Vec<BlockMember> = (0u32..)
            .zip(names)
            .map(|(i, name)| if i < 4 { member(name, 64 * i, 64) } else { member(name, 256 + 16 * (i - 4), 16) })
            .collect();
        assert_eq!(layout.name, "Frame");
        assert_eq!(layout.members, expected);
        assert_eq!(layout.size, 416);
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
        for (name, bytes) in shaders::SHADERS {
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

    /// A hand-assembled module, for what the shaders do not use.
    struct Assembler {
        words: Vec<u32>,
    }

    impl Assembler {
        fn new() -> Assembler {
            Assembler { words: vec![MAGIC, 0x0001_0000, 0, 100, 0] }
        }

        fn instruction(&mut self, opcode: u32, operands: &[u32]) -> &mut Assembler {
            self.words.push(((operands.len() as u32 + 1) << 16) | opcode);
            self.words.extend_from_slice(operands);
            self
        }

        fn name(&mut self, opcode: u32, ids: &[u32], name: &str) -> &mut Assembler {
            let mut bytes = name.as_bytes().to_vec();
            bytes.resize((bytes.len() / 4 + 1) * 4, 0);
            let mut operands = ids.to_vec();
            operands.extend(bytes.chunks_exact(4).map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]])));
            self.instruction(opcode, &operands)
        }

        fn bytes(&self) -> Vec<u8> {
            self.words.iter().flat_map(|w| w.to_le_bytes()).collect()
        }
    }

    /// `struct Light { vec3 position; float range; }` and
    /// `Lights { layout(row_major) mat2x3 m; Light lights[2]; }`.
    fn nested_module() -> Assembler {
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

    fn is_unsupported<T: std::fmt::Debug>(result: Result<T>) -> bool {
        matches!(result, Err(Error::Unsupported(_)))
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
        module
            .name(op::NAME, &[2], "Plain")
            .instruction(op::TYPE_FLOAT, &[1, 32])
            .instruction(op::TYPE_STRUCT, &[2, 1]);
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
}
