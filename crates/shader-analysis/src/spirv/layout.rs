//! Block layouts and specialization constants.
//!
//! Layouts are read off rspirv's module rather than spirq's reflection,
//! which does not fit them: spirq sees only the types that an entry
//! point's variables reach, and it sizes an array whose length is a
//! specialization constant by the constant's default, where a host struct
//! can only match a block whose size the pipeline cannot change.

use std::collections::HashMap;

use rspirv::dr;
use rspirv::spirv::{Decoration, Op};

use super::{id, literal, load, names, string, unsupported, Parsed};
use crate::error::Result;

/// Guards the size computation against a malformed module whose structs
/// contain themselves; real blocks nest a few levels at most.
const MAX_NESTING: u32 = 64;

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
    let types = Types::read(&load(spirv_bytes)?).map_err(unsupported)?;
    let mut candidates = types.structs.iter().filter(|id| types.names.get(id).is_some_and(|n| n == block_name));
    let id = match (candidates.next(), candidates.next()) {
        (Some(id), None) => *id,
        (None, _) => {
            let blocks = types.block_names().join(", ");
            return Err(unsupported(format!("no struct type named '{block_name}' (the module's blocks: {blocks})")));
        }
        (Some(_), Some(_)) => return Err(unsupported(format!("more than one struct type is named '{block_name}'"))),
    };
    let (members, size) = types.struct_layout(id, 0).map_err(unsupported)?;
    Ok(BlockLayout { name: block_name.to_owned(), members, size })
}

/// The names of the blocks laid out in memory (uniform, storage and
/// push-constant blocks: decorated `Block` or `BufferBlock`, with an `Offset`
/// on every member) that `spirv_bytes` declares, in declaration order.
/// Interface blocks such as `gl_PerVertex` have no offsets and are left out.
/// A block the shader never uses is usually not declared at all: the
/// optimiser removes it.
pub fn block_names(spirv_bytes: &[u8]) -> Result<Vec<String>> {
    Ok(Types::read(&load(spirv_bytes)?).map_err(unsupported)?.block_names())
}

/// The `SpecId` of every specialization constant that `spirv_bytes`
/// declares, of any type, sorted.
pub fn specialization_ids(spirv_bytes: &[u8]) -> Result<Vec<u32>> {
    Ok(specialization_constants(spirv_bytes)?.into_iter().map(|(id, _)| id).collect())
}

/// The `SpecId` of every 32-bit float specialization constant that
/// `spirv_bytes` declares, sorted: what a pipeline's `VkSpecializationInfo`
/// of floats must fill.
pub fn float_specialization_ids(spirv_bytes: &[u8]) -> Result<Vec<u32>> {
    let float = spirq::ty::Type::Scalar(spirq::ty::ScalarType::f32());
    Ok(specialization_constants(spirv_bytes)?.into_iter().filter(|(_, ty)| *ty == float).map(|(id, _)| id).collect())
}

/// One descriptor that a module declares: its variable's name (empty where
/// the module carries none), its set and its binding.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct DescriptorBinding {
    pub set: u32,
    pub binding: u32,
    pub name: String,
}

/// Every descriptor that the module's entry points declare, as spirq
/// reflects them, sorted by set and binding.
pub fn descriptor_bindings(spirv_bytes: &[u8]) -> Result<Vec<DescriptorBinding>> {
    let words = rspirv::binary::Assemble::assemble(&load(spirv_bytes)?);
    let entry_points = spirq::ReflectConfig::new()
        .spv(words)
        .ref_all_rscs(true)
        .reflect()
        .map_err(|e| unsupported(format!("spirq: {e}")))?;
    let mut found: Vec<DescriptorBinding> = entry_points
        .iter()
        .flat_map(|entry| &entry.vars)
        .filter_map(|var| match var {
            spirq::var::Variable::Descriptor { name, desc_bind, .. } => Some(DescriptorBinding {
                set: desc_bind.set(),
                binding: desc_bind.bind(),
                name: name.clone().unwrap_or_default(),
            }),
            _ => None,
        })
        .collect();
    found.sort();
    found.dedup();
    Ok(found)
}

/// `(SpecId, type)` of each specialization constant, sorted by id, as spirq
/// reflects them; spirq lists them per entry point, so each comes once
/// however many entry points the module has.
fn specialization_constants(spirv_bytes: &[u8]) -> Result<Vec<(u32, spirq::ty::Type)>> {
    // rspirv reads the module first, so that what spirq is given is known
    // to be well formed, and in the byte order spirq reads.
    let words = rspirv::binary::Assemble::assemble(&load(spirv_bytes)?);
    let entry_points = spirq::ReflectConfig::new()
        .spv(words)
        .ref_all_rscs(true)
        .reflect()
        .map_err(|e| unsupported(format!("spirq: {e}")))?;
    let mut found: Vec<(u32, spirq::ty::Type)> = entry_points
        .iter()
        .flat_map(|entry| &entry.vars)
        .filter_map(|var| match var {
            spirq::var::Variable::SpecConstant { spec_id, ty, .. } => Some((*spec_id, ty.clone())),
            _ => None,
        })
        .collect();
    found.sort_by_key(|(id, _)| *id);
    found.dedup_by_key(|(id, _)| *id);
    Ok(found)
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
        opcode: Op,
    },
}

#[derive(Debug)]
struct Constant {
    type_id: u32,
    value: Vec<dr::Operand>,
    specialization: bool,
}

/// A decoration and its first literal, where it has one.
#[derive(Clone, Copy, Debug)]
struct Decorated {
    kind: Decoration,
    value: Option<u32>,
}

/// How the enclosing member lays out a matrix (member decorations).
#[derive(Clone, Copy, Debug)]
struct MatrixLayout {
    stride: Option<u32>,
    row_major: bool,
}

/// What a module says of its types and their layout, by id.
#[derive(Debug, Default)]
struct Types {
    names: HashMap<u32, String>,
    member_names: HashMap<(u32, u32), String>,
    decorations: HashMap<u32, Vec<Decorated>>,
    member_decorations: HashMap<(u32, u32), Vec<Decorated>>,
    types: HashMap<u32, Type>,
    constants: HashMap<u32, Constant>,
    /// Struct type ids in declaration order.
    structs: Vec<u32>,
}

impl Types {
    fn read(module: &dr::Module) -> Parsed<Types> {
        let mut types = Types { names: names(module), ..Types::default() };
        for i in &module.debug_names {
            if i.class.opcode == Op::MemberName {
                let (Some(target), Some(member), Some(name)) =
                    (id(i.operands.first()), literal(i.operands.get(1)), string(i.operands.get(2)))
                else {
                    return Err("an OpMemberName without its target, member or name".to_owned());
                };
                types.member_names.insert((target, member), name.to_owned());
            }
        }
        for i in &module.annotations {
            let decorated = |at: usize| match i.operands.get(at) {
                Some(dr::Operand::Decoration(kind)) => {
                    Ok(Decorated { kind: *kind, value: literal(i.operands.get(at + 1)) })
                }
                _ => Err(format!("an {} without its decoration", i.class.opname)),
            };
            match i.class.opcode {
                Op::Decorate => {
                    let target = id(i.operands.first()).ok_or("an OpDecorate without its target")?;
                    types.decorations.entry(target).or_default().push(decorated(1)?);
                }
                Op::MemberDecorate => {
                    let (Some(target), Some(member)) = (id(i.operands.first()), literal(i.operands.get(1))) else {
                        return Err("an OpMemberDecorate without its target or member".to_owned());
                    };
                    types.member_decorations.entry((target, member)).or_default().push(decorated(2)?);
                }
                _ => {}
            }
        }
        for i in &module.types_global_values {
            types.declare(i)?;
        }
        Ok(types)
    }

    fn declare(&mut self, i: &dr::Instruction) -> Parsed<()> {
        let Some(result) = i.result_id else { return Ok(()) };
        let missing = || format!("{} %{result} lacks an operand", i.class.opname);
        let ids = |at: usize| id(i.operands.get(at)).ok_or_else(missing);
        let number = |at: usize| literal(i.operands.get(at)).ok_or_else(missing);
        let declared = match i.class.opcode {
            Op::TypeInt | Op::TypeFloat => {
                let width = number(0)?;
                if width == 0 || !width.is_multiple_of(8) {
                    return Err(format!("type %{result} is {width} bits wide"));
                }
                Type::Scalar { bytes: width / 8, integer: i.class.opcode == Op::TypeInt }
            }
            Op::TypeVector => Type::Vector { component: ids(0)?, count: number(1)? },
            Op::TypeMatrix => Type::Matrix { column: ids(0)?, columns: number(1)? },
            Op::TypeArray => Type::Array { element: ids(0)?, length: Some(ids(1)?) },
            Op::TypeRuntimeArray => Type::Array { element: ids(0)?, length: None },
            Op::TypeStruct => {
                self.structs.push(result);
                let members = i.operands.iter().map(|o| o.id_ref_any().ok_or_else(missing));
                Type::Struct { members: members.collect::<Parsed<_>>()? }
            }
            Op::Constant | Op::SpecConstant => {
                let type_id = i.result_type.ok_or_else(missing)?;
                let specialization = i.class.opcode == Op::SpecConstant;
                self.constants.insert(result, Constant { type_id, value: i.operands.clone(), specialization });
                return Ok(());
            }
            opcode if i.class.opcode.is_type() => Type::Other { opcode },
            _ => return Ok(()),
        };
        self.types.insert(result, declared);
        Ok(())
    }

    fn block_names(&self) -> Vec<String> {
        self.structs
            .iter()
            .filter(|id| {
                self.has_decoration(**id, Decoration::Block) || self.has_decoration(**id, Decoration::BufferBlock)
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
                .is_some_and(|all| all.iter().any(|d| d.kind == Decoration::Offset))
        })
    }

    fn has_decoration(&self, id: u32, kind: Decoration) -> bool {
        self.decorations.get(&id).is_some_and(|all| all.iter().any(|d| d.kind == kind))
    }

    /// The literal of decoration `kind` on `id`; `None` when `id` lacks it.
    fn decoration_value(&self, id: u32, kind: Decoration) -> Parsed<Option<u32>> {
        value_of(self.decorations.get(&id), kind).map_err(|()| format!("decoration {kind:?} on %{id} has no value"))
    }

    fn member_decoration_value(&self, member: (u32, u32), kind: Decoration) -> Parsed<Option<u32>> {
        value_of(self.member_decorations.get(&member), kind)
            .map_err(|()| format!("decoration {kind:?} on member {} of %{} has no value", member.1, member.0))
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
            let Some(offset) = self.member_decoration_value(key, Decoration::Offset)? else {
                return Err(format!("member {index} ('{name}') of {} has no Offset decoration", self.describe(id)));
            };
            let matrix = MatrixLayout {
                stride: self.member_decoration_value(key, Decoration::MatrixStride)?,
                row_major: self
                    .member_decorations
                    .get(&key)
                    .is_some_and(|all| all.iter().any(|d| d.kind == Decoration::RowMajor)),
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
                let Some(stride) = self.decoration_value(id, Decoration::ArrayStride)? else {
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
            Some(Type::Other { opcode }) => Err(format!("type {} ({opcode:?}) is not supported", self.describe(id))),
            None => Err(format!("%{id} is not a type declared in the module")),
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
        match constant.value.as_slice() {
            [dr::Operand::LiteralBit32(value)] => Ok(*value),
            [dr::Operand::LiteralBit64(value)] => {
                u32::try_from(*value).map_err(|_| format!("array length %{id} does not fit 32 bits"))
            }
            _ => Err(format!("array length %{id} has no value")),
        }
    }
}

/// `Ok(None)` when no decoration of `kind` is there, `Err(())` when one is
/// there without its literal.
fn value_of(decorations: Option<&Vec<Decorated>>, kind: Decoration) -> std::result::Result<Option<u32>, ()> {
    match decorations.and_then(|all| all.iter().find(|d| d.kind == kind)) {
        Some(Decorated { value: Some(value), .. }) => Ok(Some(*value)),
        Some(Decorated { value: None, .. }) => Err(()),
        None => Ok(None),
    }
}

#[cfg(test)]
#[path = "layout_tests.rs"]
mod tests;
