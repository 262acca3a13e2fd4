//! Just enough SPIR-V reflection to check host structs shared with shaders
//! against the compiled modules: the members of a block type found by its
//! `OpName`, each with the byte offset the compiler gave it and the size of
//! its type, and the block's size; and what an entry point's code asks of the
//! hardware ([`shader_stats`]: texture reads, arithmetic, how deep reads
//! depend on reads, flow control), for the shader model 2 budget of
//! [`crate::sm2`]. No dependency: the module's words are read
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

/// The opcodes read by name here (specification section 3.52); the shader
/// analysis classifies the rest by number in [`role`].
mod op {
    pub const NAME: u32 = 5;
    pub const EXT_INST_IMPORT: u32 = 11;
    pub const ENTRY_POINT: u32 = 15;
    pub const MEMBER_NAME: u32 = 6;
    pub const TYPE_VOID: u32 = 19;
    pub const TYPE_INT: u32 = 21;
    pub const TYPE_FLOAT: u32 = 22;
    pub const TYPE_VECTOR: u32 = 23;
    pub const TYPE_MATRIX: u32 = 24;
    pub const TYPE_ARRAY: u32 = 28;
    pub const TYPE_RUNTIME_ARRAY: u32 = 29;
    pub const TYPE_STRUCT: u32 = 30;
    /// The last type declaration with a result id in its first operand.
    pub const TYPE_PIPE: u32 = 38;
    pub const CONSTANT: u32 = 43;
    pub const SPEC_CONSTANT: u32 = 50;
    pub const FUNCTION: u32 = 54;
    pub const FUNCTION_PARAMETER: u32 = 55;
    pub const FUNCTION_END: u32 = 56;
    pub const DECORATE: u32 = 71;
    pub const MEMBER_DECORATE: u32 = 72;
}

/// The decorations read here (specification section 3.20).
mod decoration {
    pub const SPEC_ID: u32 = 1;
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
    /// so a `mat3` with a 16-byte stride spans 48. A runtime array (a
    /// storage buffer's `T items[]`, as long as the buffer bound) spans 0.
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

/// The `SpecId` of every specialization constant that `spirv_bytes`
/// declares, of any type, sorted (only specialization constants carry one).
pub fn specialization_ids(spirv_bytes: &[u8]) -> Result<Vec<u32>> {
    let module = Module::parse(spirv_bytes).map_err(unsupported)?;
    let mut ids: Vec<u32> = module
        .decorations
        .values()
        .flatten()
        .filter(|d| d.kind == decoration::SPEC_ID)
        .map(|d| d.value.ok_or_else(|| unsupported("a SpecId without its value".into())))
        .collect::<Result<_>>()?;
    ids.sort_unstable();
    Ok(ids)
}

/// The `SpecId` of every 32-bit float specialization constant that
/// `spirv_bytes` declares, sorted: what a pipeline's `VkSpecializationInfo`
/// of floats must fill.
pub fn float_specialization_ids(spirv_bytes: &[u8]) -> Result<Vec<u32>> {
    let module = Module::parse(spirv_bytes).map_err(unsupported)?;
    let mut ids = Vec::new();
    for (id, constant) in &module.constants {
        let float = matches!(module.types.get(&constant.type_id), Some(Type::Scalar { bytes: 4, integer: false }));
        if constant.specialization && float {
            let spec_id = module.decoration_value(*id, decoration::SPEC_ID).map_err(unsupported)?;
            ids.push(spec_id.ok_or_else(|| unsupported(format!("specialization constant %{id} has no SpecId")))?);
        }
    }
    ids.sort_unstable();
    Ok(ids)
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
    /// `OpTypeArray`, or with no length `OpTypeRuntimeArray`.
    Array {
        element: u32,
        length: Option<u32>,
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
        for instruction in instructions(&words)? {
            module.read(instruction.opcode, &instruction)?;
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
                let array = Type::Array { element: operands.get(1)?, length: Some(operands.get(2)?) };
                self.types.insert(operands.get(0)?, array);
            }
            op::TYPE_RUNTIME_ARRAY => {
                self.types.insert(operands.get(0)?, Type::Array { element: operands.get(1)?, length: None });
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
                match length {
                    Some(length) => self.array_length(*length)?.checked_mul(stride).ok_or_else(overflow),
                    // A runtime array is as long as the buffer bound.
                    None => Ok(0),
                }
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

/// What one entry point asks of the hardware, in the units of a shader model
/// 2 budget (the budget itself is [`crate::sm2`]). A function the entry
/// point calls is counted once per call, as a compiler that inlines it would
/// emit it. See [`shader_stats`] for what counts as what.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ShaderStats {
    /// Texture reads: `OpImageSample*`, `OpImageFetch`, `OpImageGather`,
    /// `OpImageDrefGather`, `OpImageRead` and their sparse forms.
    pub texture_samples: u32,
    /// `discard` (`OpKill`, `OpTerminateInvocation`,
    /// `OpDemoteToHelperInvocation`), which ps_2_0 did with `texkill`, one
    /// of its texture instructions.
    pub kills: u32,
    /// Instructions that compute, one each (see [`shader_stats`]).
    pub arithmetic: u32,
    /// The longest chain of texture reads in which each read's coordinate
    /// is computed from the read before it: 1 where every read is at
    /// interpolated or uniform coordinates, 0 where nothing is read. Where
    /// [`dependent_read_loop`](Self::dependent_read_loop) is set, the chain
    /// is as deep as the loop runs, and this counts each read once.
    pub dependent_read_depth: u32,
    /// Whether a read's coordinate depends on that same read round a loop
    /// (iterative refinement), which no fixed number of levels bounds.
    pub dependent_read_loop: bool,
    /// Conditional branches: `OpBranchConditional`, and `OpSwitch` with at
    /// least one case besides its default.
    pub branches: u32,
    /// Loops (`OpLoopMerge`).
    pub loops: u32,
}

impl ShaderStats {
    /// What counts against ps_2_0's texture-instruction limit: reads and
    /// `texkill`s.
    pub fn texture_instructions(&self) -> u32 {
        self.texture_samples.saturating_add(self.kills)
    }

    /// Adds the counts of a called function; depths are not sums.
    fn add_call(&mut self, callee: &ShaderStats) {
        self.texture_samples = self.texture_samples.saturating_add(callee.texture_samples);
        self.kills = self.kills.saturating_add(callee.kills);
        self.arithmetic = self.arithmetic.saturating_add(callee.arithmetic);
        self.branches = self.branches.saturating_add(callee.branches);
        self.loops = self.loops.saturating_add(callee.loops);
        self.dependent_read_depth = self.dependent_read_depth.max(callee.dependent_read_depth);
        self.dependent_read_loop |= callee.dependent_read_loop;
    }
}

/// The texture reads, arithmetic, dependent-read depth and flow control of
/// the one entry point of `spirv_bytes`, with the functions it calls.
///
/// ps_2_0 counted each instruction once whatever its width (a `vec4` add is
/// one `add`), so one SPIR-V instruction counts as one:
/// - arithmetic: the arithmetic instructions (`OpFAdd` .. `OpSMulExtended`,
///   so `OpFNegate`, `OpDot`, `OpVectorTimesScalar`, `OpMatrixTimesVector`
///   included), conversions between numbers (`OpConvert*`, `OpQuantizeToF16`),
///   comparisons and logic (`OpFOrd*`, `OpSLessThan`, `OpLogicalNot`,
///   `OpAny`, ..), `OpSelect` (what `?:` becomes; ps_2_0's `cmp`), bit
///   instructions, derivatives, `OpImageQueryLod`, atomics, and every
///   `OpExtInst` of GLSL.std.450 (`normalize`, `reflect`, `refract`, `sqrt`,
///   `exp`, `clamp`, `mix`, `fma`, `min`, `max`, ..);
/// - free: data movement and addressing, which ps_2_0 did with source
///   swizzles, write masks and register naming rather than instructions: `OpLoad`, `OpStore`, `OpAccessChain`, `OpVariable`,
///   `OpVectorShuffle`, `OpCompositeConstruct`/`Extract`/`Insert`,
///   `OpVectorExtractDynamic`/`InsertDynamic`, `OpCopyObject`,
///   `OpTranspose`, `OpBitcast`, `OpPhi`, `OpUndef`, `OpSampledImage`,
///   `OpImage`, the image size queries, `OpImageWrite`, labels, merges,
///   unconditional branches, returns, debug lines, and the `OpExtInst`s of
///   non-semantic (debug information) sets.
///
/// The count is of the SPIR-V, not of what a ps_2_0 compiler would emit:
/// `OpFNegate` and a `clamp` to [0, 1] would be free source and result
/// modifiers there, while `normalize` (`nrm`, 3 slots), a `mat4` times a
/// `vec4` (`m4x4`, 4), a division (`rcp` and `mul`) or `refract` (several)
/// take more than one slot. An opcode this table does not know is an
/// `Error::Unsupported` rather than a guess.
///
/// Dependent reads follow the data flow of ids: an instruction's result
/// depends on its id operands (literals, such as `OpVectorShuffle`'s
/// component indices, are not ids), a load on what was stored through the
/// variable it reads, a call's result on the callee's `OpReturnValue`; a
/// read's depth is 1 more than the deepest read its coordinate (or `Dref`,
/// `Lod`, gradient, offset) depends on. Flow is followed round loops until
/// nothing changes; a chain of reads that feeds itself round a loop sets
/// `dependent_read_loop`. Control dependence is not followed: a value that
/// a branch on a read picks does not count as depending on that read (code
/// with branches is over the ps_2_0 budget anyway).
pub fn shader_stats(spirv_bytes: &[u8]) -> Result<ShaderStats> {
    let words = words(spirv_bytes).map_err(unsupported)?;
    let code = Code::parse(&words).map_err(unsupported)?;
    let entry = code.entry_point().map_err(unsupported)?;
    let mut walk = Walk { code: &code, work: 0 };
    Ok(walk.invocation(entry, &[], 0).map_err(unsupported)?.stats)
}

/// One texture read of an entry point and how deep it depends on reads.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TextureRead {
    /// The `OpName` of the texture (or sampler) variable read, or `%id`
    /// where the module names none.
    pub texture: String,
    /// 1 for a read at interpolated or uniform coordinates, 1 more than the
    /// deepest read its coordinate depends on otherwise.
    pub depth: u32,
    /// The textures of the earlier reads whose results its coordinate is
    /// computed from (through values, not through variables: the
    /// optimiser leaves none), in code order.
    pub reads_from: Vec<String>,
}

/// The texture reads in the body of the one entry point of `spirv_bytes`
/// (reads in functions it calls are left out), in code order, each with its
/// dependent-read depth as [`shader_stats`] follows it.
pub fn texture_reads(spirv_bytes: &[u8]) -> Result<Vec<TextureRead>> {
    let words = words(spirv_bytes).map_err(unsupported)?;
    let code = Code::parse(&words).map_err(unsupported)?;
    let names = Module::parse(spirv_bytes).map_err(unsupported)?.names;
    let entry = code.entry_point().map_err(unsupported)?;
    let invocation = Walk { code: &code, work: 0 }.invocation(entry, &[], 0).map_err(unsupported)?;
    let Some(function) = code.functions.get(&entry) else {
        return Err(unsupported(format!("entry point %{entry} is not a function")));
    };
    // Where each id of the body is defined: operand 1 of an instruction
    // with a result type.
    let defined: HashMap<u32, usize> = function
        .body
        .iter()
        .enumerate()
        .filter(|(_, instruction)| {
            let role = role(instruction.opcode);
            let results = [Role::ExtInst, Role::Call, Role::Load, Role::AccessChain];
            matches!(role, Some(Role::Value { .. } | Role::Texture { .. }))
                || role.is_some_and(|r| results.contains(&r))
        })
        .filter_map(|(index, instruction)| Some((*instruction.words.get(1)?, index)))
        .collect();
    let texture_name = |mut id: u32| {
        // Back from the image operand through OpSampledImage, loads and
        // access chains to the variable, a few steps at most.
        for _ in 0..8 {
            let Some(instruction) = defined.get(&id).map(|index| &function.body[*index]) else { break };
            if !matches!(instruction.opcode, OP_LOAD | OP_SAMPLED_IMAGE | OP_ACCESS_CHAIN | OP_COPY_OBJECT) {
                break;
            }
            let Some(next) = instruction.words.get(2) else { break };
            id = *next;
        }
        names.get(&id).filter(|n| !n.is_empty()).cloned().unwrap_or_else(|| format!("%{id}"))
    };
    let name_of_read = |index: usize| {
        let image = function.body.get(index).and_then(|i| i.words.get(2).copied()).unwrap_or_default();
        texture_name(image)
    };
    // The reads a read's ids come from: back through the values that
    // compute them, stopping at each read reached.
    let reads_before = |index: usize| {
        let mut found = Vec::new();
        let mut seen = std::collections::HashSet::new();
        let read = function.body.get(index);
        let mut pending = read.and_then(|i| Some(operand_ids(role(i.opcode)?, i.words))).unwrap_or_default();
        while let Some(id) = pending.pop() {
            let Some(&at) = defined.get(&id) else { continue };
            if !seen.insert(at) {
                continue;
            }
            let instruction = &function.body[at];
            match role(instruction.opcode) {
                Some(Role::Texture { .. }) => found.push(at),
                Some(role) => pending.extend(operand_ids(role, instruction.words)),
                None => {}
            }
        }
        found.sort_unstable();
        found.into_iter().map(name_of_read).collect()
    };
    Ok(invocation
        .reads
        .into_iter()
        .map(|(index, depth)| TextureRead { texture: name_of_read(index), depth, reads_from: reads_before(index) })
        .collect())
}

/// Calls nested deeper than this are taken for recursion, which SPIR-V
/// forbids.
const MAX_CALL_DEPTH: u32 = 64;
/// Instructions visited before the walk gives up: a malformed module can
/// call one function from many places many levels deep.
const MAX_WORK: u64 = 1 << 24;
/// GLSL.std.450's `Modf` and `Frexp`, which write through their last operand.
const GLSL_MODF: u32 = 35;
const GLSL_FREXP: u32 = 51;
/// What [`texture_reads`] follows back from a read to its texture.
const OP_LOAD: u32 = 61;
const OP_SAMPLED_IMAGE: u32 = 86;
const OP_ACCESS_CHAIN: u32 = 65;
const OP_COPY_OBJECT: u32 = 83;

/// What an instruction in a function body is to [`shader_stats`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
    /// Computes its result (operand 1) from the ids `operands[ids.0..ids.1]`
    /// (operand 0 is the result type): an arithmetic instruction, or free.
    Value {
        arithmetic: bool,
        ids: (usize, usize),
    },
    /// A texture read; its image-operands mask, a literal, is operand
    /// `mask_at`, the ids around it are the image, coordinate and the rest.
    Texture {
        mask_at: usize,
    },
    ExtInst,
    Call,
    Load,
    AccessChain,
    /// Writes operand `value_at` (a value or, for `OpCopyMemory`, a pointer)
    /// through the pointer in operand 0.
    Store {
        value_at: usize,
    },
    Kill,
    BranchConditional,
    Switch,
    LoopMerge,
    ReturnValue,
    /// Neither computes nor decides, nor has a result anything reads.
    Structure,
}

/// The role of `opcode` (specification section 3.52, by number, first and
/// last of each range named), or `None` for one not known here.
fn role(opcode: u32) -> Option<Role> {
    const ALL: (usize, usize) = (2, usize::MAX);
    let arithmetic = Role::Value { arithmetic: true, ids: ALL };
    let free = Role::Value { arithmetic: false, ids: ALL };
    let role = match opcode {
        // OpConvertFToU ..= OpQuantizeToF16, OpSatConvertSToU, OpSatConvertUToS.
        109..=116 | 118 | 119 => arithmetic,
        // OpSNegate ..= OpSMulExtended.
        126..=152 => arithmetic,
        // OpAny ..= OpFUnordGreaterThanEqual, with OpSelect.
        154..=191 => arithmetic,
        // OpShiftRightLogical ..= OpBitCount.
        194..=205 => arithmetic,
        // OpDPdx ..= OpFwidthCoarse.
        207..=215 => arithmetic,
        // OpImageQueryLod, OpAtomicLoad, OpAtomicExchange ..= OpAtomicXor.
        105 | 227 | 229..=242 => arithmetic,
        // OpImageSample{Implicit,Explicit}Lod, OpImageSampleProj*Lod,
        // OpImageFetch, OpImageRead and their sparse forms.
        87 | 88 | 91 | 92 | 95 | 98 | 305 | 306 | 309 | 310 | 313 | 320 => Role::Texture { mask_at: 4 },
        // The Dref forms and the gathers, with one more id before the mask.
        89 | 90 | 93 | 94 | 96 | 97 | 307 | 308 | 311 | 312 | 314 | 315 => Role::Texture { mask_at: 5 },
        // OpUndef, OpImageTexelPointer, OpVectorExtractDynamic,
        // OpVectorInsertDynamic, OpCompositeConstruct, OpCopyObject,
        // OpTranspose, OpSampledImage, OpImage ..= OpImageQuerySize,
        // OpImageQueryLevels, OpImageQuerySamples, OpBitcast, OpPhi,
        // OpImageSparseTexelsResident, OpCopyLogical, OpIsHelperInvocationEXT.
        1 | 60 | 77 | 78 | 80 | 83 | 84 | 86 | 100..=104 | 106 | 107 | 124 | 245 | 316 | 400 | 5381 => free,
        // OpVariable: a storage class (literal), then an optional initializer.
        59 => Role::Value { arithmetic: false, ids: (3, usize::MAX) },
        // OpArrayLength, OpCompositeExtract: one id, then literals.
        68 | 81 => Role::Value { arithmetic: false, ids: (2, 3) },
        // OpVectorShuffle, OpCompositeInsert: two ids, then literals.
        79 | 82 => Role::Value { arithmetic: false, ids: (2, 4) },
        61 => Role::Load,
        // OpAccessChain, OpInBoundsAccessChain, OpPtrAccessChain,
        // OpInBoundsPtrAccessChain.
        65..=67 | 70 => Role::AccessChain,
        // OpStore, OpCopyMemory, OpCopyMemorySized; OpAtomicStore.
        62..=64 => Role::Store { value_at: 1 },
        228 => Role::Store { value_at: 3 },
        12 => Role::ExtInst,
        57 => Role::Call,
        // OpKill, OpTerminateInvocation, OpDemoteToHelperInvocation.
        252 | 4416 | 5380 => Role::Kill,
        250 => Role::BranchConditional,
        251 => Role::Switch,
        246 => Role::LoopMerge,
        254 => Role::ReturnValue,
        // OpNop, OpLine, OpImageWrite, OpEmitVertex ..= OpEndStreamPrimitive,
        // OpControlBarrier, OpMemoryBarrier, OpSelectionMerge, OpLabel,
        // OpBranch, OpReturn, OpUnreachable, OpLifetimeStart, OpLifetimeStop,
        // OpNoLine.
        0 | 8 | 99 | 218..=221 | 224 | 225 | 247..=249 | 253 | 255..=257 | 317 => Role::Structure,
        _ => return None,
    };
    Some(role)
}

/// The ids among `operands` that an instruction of `role` reads, in order:
/// for a texture read the image, the coordinate and the ids after the
/// image-operands mask; for `OpExtInst` its arguments; for a call its
/// arguments; for a store the pointer and the value.
fn operand_ids(role: Role, operands: &[u32]) -> Vec<u32> {
    let range = |from: usize, to: usize| {
        let len = operands.len();
        operands.get(from.min(len)..to.min(len)).unwrap_or_default()
    };
    match role {
        Role::Value { ids: (from, to), .. } => range(from, to).to_vec(),
        Role::Texture { mask_at } => [range(2, mask_at), range(mask_at + 1, usize::MAX)].concat(),
        Role::ExtInst => range(4, usize::MAX).to_vec(),
        Role::Call => range(3, usize::MAX).to_vec(),
        Role::Load => range(2, 3).to_vec(),
        Role::AccessChain => range(2, usize::MAX).to_vec(),
        Role::Store { value_at } => [range(0, 1), range(value_at, value_at + 1)].concat(),
        Role::BranchConditional | Role::Switch | Role::ReturnValue => range(0, 1).to_vec(),
        Role::Kill | Role::LoopMerge | Role::Structure => Vec::new(),
    }
}

/// A function's parameter ids and the instructions of its body.
struct Function<'a> {
    parameters: Vec<u32>,
    body: Vec<Operands<'a>>,
}

/// The parts of a module that hold code.
struct Code<'a> {
    /// `(name, function id)` of each `OpEntryPoint`.
    entry_points: Vec<(String, u32)>,
    /// `OpExtInstImport`: id to the set's name.
    extended_sets: HashMap<u32, String>,
    functions: HashMap<u32, Function<'a>>,
}

impl<'a> Code<'a> {
    fn parse(words: &'a [u32]) -> Parsed<Code<'a>> {
        let mut code = Code { entry_points: Vec::new(), extended_sets: HashMap::new(), functions: HashMap::new() };
        let mut open: Option<(u32, Function<'a>)> = None;
        for instruction in instructions(words)? {
            match (instruction.opcode, open.as_mut()) {
                (op::FUNCTION, Some((id, _))) => {
                    return Err(format!("function %{id} has no OpFunctionEnd before the next OpFunction"));
                }
                (op::FUNCTION, None) => {
                    open = Some((instruction.get(1)?, Function { parameters: Vec::new(), body: Vec::new() }));
                }
                (op::FUNCTION_PARAMETER, Some((_, function))) => function.parameters.push(instruction.get(1)?),
                (op::FUNCTION_END, Some(_)) => {
                    if let Some((id, function)) = open.take() {
                        if code.functions.insert(id, function).is_some() {
                            return Err(format!("function %{id} is defined twice"));
                        }
                    }
                }
                (op::FUNCTION_PARAMETER | op::FUNCTION_END, None) => {
                    return Err(format!(
                        "instruction at word {} (opcode {}) is outside a function",
                        instruction.at, instruction.opcode
                    ));
                }
                (_, Some((_, function))) => function.body.push(instruction),
                (op::ENTRY_POINT, None) => code.entry_points.push((instruction.string(2)?, instruction.get(1)?)),
                (op::EXT_INST_IMPORT, None) => {
                    code.extended_sets.insert(instruction.get(0)?, instruction.string(1)?);
                }
                _ => {}
            }
        }
        if let Some((id, _)) = open {
            return Err(format!("the module ends inside function %{id}"));
        }
        Ok(code)
    }

    /// The function of the module's only entry point.
    fn entry_point(&self) -> Parsed<u32> {
        match self.entry_points.as_slice() {
            [(_, id)] if self.functions.contains_key(id) => Ok(*id),
            [(name, id)] => Err(format!("entry point '{name}' is %{id}, which is not a function defined here")),
            [] => Err("the module has no entry point".to_owned()),
            several => {
                let names: Vec<&str> = several.iter().map(|(name, _)| name.as_str()).collect();
                Err(format!("the module has {} entry points ({}); one was expected", names.len(), names.join(", ")))
            }
        }
    }
}

/// For each id of one invocation of a function, the depth of the deepest
/// texture read it depends on (0: none; absent ids, such as constants,
/// globals and labels, are 0).
struct Depths {
    depth: HashMap<u32, u32>,
    /// The variable (or pointer parameter) each access chain points into.
    roots: HashMap<u32, u32>,
    /// No depth is raised above this: what keeps a loop that feeds a read
    /// back into its own coordinate from going on for ever. Without such a
    /// loop no depth reaches past it.
    cap: u32,
    /// Whether a depth was held at `cap`: a read feeds itself round a loop.
    saturated: bool,
    /// Whether this pass raised any depth.
    changed: bool,
}

impl Depths {
    fn of(&self, id: u32) -> u32 {
        self.depth.get(&id).copied().unwrap_or(0)
    }

    fn max_of(&self, ids: &[u32]) -> u32 {
        ids.iter().map(|id| self.of(*id)).max().unwrap_or(0)
    }

    fn raise(&mut self, id: u32, value: u32) {
        if value > self.cap {
            self.saturated = true;
        }
        let value = value.min(self.cap);
        let entry = self.depth.entry(id).or_insert(0);
        if value > *entry {
            *entry = value;
            self.changed = true;
        }
    }

    fn root(&self, pointer: u32) -> u32 {
        self.roots.get(&pointer).copied().unwrap_or(pointer)
    }

    /// What a load through `pointer` depends on: what was stored through
    /// it or anywhere in the variable it points into. For a value that is
    /// not a pointer, its own depth.
    fn load(&self, pointer: u32) -> u32 {
        self.of(pointer).max(self.of(self.root(pointer)))
    }

    fn store(&mut self, pointer: u32, value: u32) {
        self.raise(pointer, value);
        self.raise(self.root(pointer), value);
    }
}

/// One call of a function: its counts (with those of what it calls), the
/// depth of what it returns, and the depth each parameter ends with (a
/// pointer parameter can be written through).
struct Invocation {
    stats: ShaderStats,
    returned: u32,
    parameters: Vec<u32>,
    /// `(index in the body, depth)` of each read in the function's own
    /// body, in order.
    reads: Vec<(usize, u32)>,
}

/// The state of one invocation while its body is walked.
struct Frame {
    depths: Depths,
    stats: ShaderStats,
    returned: u32,
    /// Each call site's argument depths and what came back, so that a later
    /// pass walks a callee again only when what it is given has changed.
    calls: HashMap<usize, (Vec<u32>, Invocation)>,
    /// The first pass counts; later ones only follow the data flow.
    counting: bool,
    /// The depth of each read of this body, by its index, from the latest
    /// pass.
    reads: HashMap<usize, u32>,
}

struct Walk<'c, 'a> {
    code: &'c Code<'a>,
    /// Instructions visited so far, against [`MAX_WORK`].
    work: u64,
}

impl Walk<'_, '_> {
    fn invocation(&mut self, id: u32, arguments: &[u32], call_depth: u32) -> Parsed<Invocation> {
        if call_depth > MAX_CALL_DEPTH {
            return Err(format!("calls nest more than {MAX_CALL_DEPTH} deep (a recursive call?)"));
        }
        let code = self.code;
        let Some(function) = code.functions.get(&id) else {
            return Err(format!("%{id} is called but is not a function defined in the module"));
        };
        if function.parameters.len() != arguments.len() {
            return Err(format!(
                "function %{id} has {} parameters but is called with {} arguments",
                function.parameters.len(),
                arguments.len()
            ));
        }
        let depths =
            Depths { depth: HashMap::new(), roots: HashMap::new(), cap: u32::MAX, saturated: false, changed: false };
        let mut frame = Frame {
            depths,
            stats: ShaderStats::default(),
            returned: 0,
            calls: HashMap::new(),
            counting: true,
            reads: HashMap::new(),
        };
        for (parameter, argument) in function.parameters.iter().zip(arguments) {
            frame.depths.raise(*parameter, *argument);
        }
        loop {
            frame.depths.changed = false;
            for (index, instruction) in function.body.iter().enumerate() {
                self.work += 1;
                if self.work > MAX_WORK {
                    return Err(format!("the entry point's calls take more than {MAX_WORK} instructions to walk"));
                }
                self.step(instruction, index, &mut frame, call_depth)?;
            }
            if frame.counting {
                // A chain of reads without a loop in it is at most as long
                // as the reads there are, on top of what came in; the first
                // pass, in order, follows no loop round.
                let incoming = arguments.iter().copied().max().unwrap_or(0);
                frame.depths.cap = incoming.saturating_add(frame.stats.texture_samples);
                frame.counting = false;
            }
            if !frame.depths.changed {
                break;
            }
        }
        frame.stats.dependent_read_loop |= frame.depths.saturated;
        let parameters = function.parameters.iter().map(|p| frame.depths.of(*p)).collect();
        let mut reads: Vec<(usize, u32)> = frame.reads.into_iter().collect();
        reads.sort_unstable();
        Ok(Invocation { stats: frame.stats, returned: frame.returned, parameters, reads })
    }

    fn step(&mut self, instruction: &Operands, index: usize, frame: &mut Frame, call_depth: u32) -> Parsed<()> {
        let Some(role) = role(instruction.opcode) else {
            return Err(format!(
                "instruction at word {} has opcode {}, which the shader analysis does not know",
                instruction.at, instruction.opcode
            ));
        };
        let operands = instruction.words;
        let ids = operand_ids(role, operands);
        let counting = frame.counting;
        let depths = &mut frame.depths;
        let stats = &mut frame.stats;
        match role {
            Role::Value { arithmetic, .. } => {
                let depth = depths.max_of(&ids);
                depths.raise(instruction.get(1)?, depth);
                if arithmetic && counting {
                    stats.arithmetic += 1;
                }
            }
            Role::Texture { .. } => {
                let depth = depths.max_of(&ids).saturating_add(1);
                depths.raise(instruction.get(1)?, depth);
                let depth = depth.min(depths.cap);
                stats.dependent_read_depth = stats.dependent_read_depth.max(depth);
                frame.reads.insert(index, depth);
                if counting {
                    stats.texture_samples += 1;
                }
            }
            Role::ExtInst => {
                let set = instruction.get(2)?;
                let Some(name) = self.code.extended_sets.get(&set) else {
                    return Err(format!(
                        "OpExtInst at word {} uses %{set}, which is no OpExtInstImport",
                        instruction.at
                    ));
                };
                if name == "GLSL.std.450" {
                    let depth = depths.max_of(&ids);
                    depths.raise(instruction.get(1)?, depth);
                    if matches!(instruction.get(3)?, GLSL_MODF | GLSL_FREXP) {
                        if let Some(pointer) = ids.last() {
                            depths.store(*pointer, depth);
                        }
                    }
                    if counting {
                        stats.arithmetic += 1;
                    }
                } else if !name.starts_with("NonSemantic.") {
                    return Err(format!("extended instruction set '{name}' is not known to the shader analysis"));
                }
            }
            Role::Call => {
                let callee = instruction.get(2)?;
                let arguments = &ids;
                let given: Vec<u32> = arguments.iter().map(|a| depths.load(*a)).collect();
                let known = frame.calls.get(&index).filter(|(before, _)| *before == given).map(|(_, i)| i);
                let invocation = match known {
                    Some(invocation) => invocation,
                    None => {
                        let invocation = self.invocation(callee, &given, call_depth + 1)?;
                        &frame.calls.entry(index).insert_entry((given, invocation)).into_mut().1
                    }
                };
                if counting {
                    frame.stats.add_call(&invocation.stats);
                }
                frame.stats.dependent_read_depth =
                    frame.stats.dependent_read_depth.max(invocation.stats.dependent_read_depth);
                frame.depths.raise(instruction.get(1)?, invocation.returned);
                for (argument, depth) in arguments.iter().zip(&invocation.parameters) {
                    frame.depths.store(*argument, *depth);
                }
            }
            Role::Load => {
                let depth = depths.load(instruction.get(2)?);
                depths.raise(instruction.get(1)?, depth);
            }
            Role::AccessChain => {
                let (result, base) = (instruction.get(1)?, instruction.get(2)?);
                let root = depths.root(base);
                depths.roots.insert(result, root);
                let depth = depths.load(base).max(depths.max_of(&ids));
                depths.raise(result, depth);
            }
            Role::Store { value_at } => {
                let value = depths.load(instruction.get(value_at)?);
                depths.store(instruction.get(0)?, value);
            }
            Role::Kill => {
                if counting {
                    stats.kills += 1;
                }
            }
            Role::BranchConditional => {
                // Both ways to the same block is no decision.
                if counting && instruction.get(1)? != instruction.get(2)? {
                    stats.branches += 1;
                }
            }
            Role::Switch => {
                // A switch with only a default, as the optimiser leaves
                // round an early return, is an unconditional jump.
                if counting && operands.len() > 2 {
                    stats.branches += 1;
                }
            }
            Role::LoopMerge => {
                if counting {
                    stats.loops += 1;
                }
            }
            Role::ReturnValue => {
                frame.returned = frame.returned.max(depths.load(instruction.get(0)?));
            }
            Role::Structure => {}
        }
        Ok(())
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

/// The instructions after the header, each checked to lie inside the module.
fn instructions(words: &[u32]) -> Parsed<Vec<Operands<'_>>> {
    let mut found = Vec::new();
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
        found.push(Operands { words: &instruction[1..], at, opcode });
        at += word_count;
    }
    Ok(found)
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
        assert_eq!(layout.size, 504);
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

    fn is_unsupported<T: std::fmt::Debug>(result: Result<T>) -> bool {
        matches!(result, Err(Error::Unsupported(_)))
    }

    #[test]
    fn finds_specialization_constants() {
        // A float constant with SpecId 3, an int one with SpecId 1.
        let mut module = Assembler::new();
        module
            .instruction(op::DECORATE, &[3, decoration::SPEC_ID, 3])
            .instruction(op::DECORATE, &[4, decoration::SPEC_ID, 1])
            .instruction(op::TYPE_FLOAT, &[1, 32])
            .instruction(op::TYPE_INT, &[2, 32, 0])
            .instruction(op::SPEC_CONSTANT, &[1, 3, 0])
            .instruction(op::SPEC_CONSTANT, &[2, 4, 7]);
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

    /// Opcodes the hand-assembled shaders below use.
    mod code {
        pub const EXT_INST: u32 = 12;
        pub const CALL: u32 = 57;
        pub const VARIABLE: u32 = 59;
        pub const LOAD: u32 = 61;
        pub const STORE: u32 = 62;
        pub const VECTOR_SHUFFLE: u32 = 79;
        pub const COMPOSITE_EXTRACT: u32 = 81;
        pub const SAMPLE: u32 = 87;
        pub const SAMPLE_EXPLICIT_LOD: u32 = 88;
        pub const FADD: u32 = 129;
        pub const FMUL: u32 = 133;
        pub const FORD_LESS_THAN: u32 = 184;
        pub const GROUP_NON_UNIFORM_ELECT: u32 = 333;
        pub const PHI: u32 = 245;
        pub const LOOP_MERGE: u32 = 246;
        pub const SELECTION_MERGE: u32 = 247;
        pub const LABEL: u32 = 248;
        pub const BRANCH: u32 = 249;
        pub const BRANCH_CONDITIONAL: u32 = 250;
        pub const SWITCH: u32 = 251;
        pub const KILL: u32 = 252;
        pub const RETURN: u32 = 253;
        pub const RETURN_VALUE: u32 = 254;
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
        let found: Vec<(&str, u32, Vec<&str>)> = dbs
            .iter()
            .map(|r| (r.texture.as_str(), r.depth, r.reads_from.iter().map(String::as_str).collect()))
            .collect();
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
        // The `for` over the waves, its test, and the early return's two
        // conditions; the merge-return pass's one-way switch is no branch.
        assert_eq!((stats.loops, stats.branches), (1, 3), "{stats:?}");
        assert_eq!(stats.texture_samples, 0);
    }

    #[test]
    fn every_compiled_module_is_measured() {
        for (name, bytes) in shaders::SHADERS {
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
        }
    }
}
