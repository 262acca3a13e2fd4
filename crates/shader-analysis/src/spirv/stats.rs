//! What one entry point's code asks of the hardware, counted off rspirv's
//! instructions: texture reads, arithmetic, how deep reads depend on reads,
//! flow control.

use std::collections::{HashMap, HashSet};

use rspirv::dr::{self, Instruction};
use rspirv::spirv::Op;

use super::walk::Walk;
use super::{id, load, names, string, unsupported, Parsed};
use crate::error::Result;

/// What one entry point asks of the hardware, in the units of a shader model
/// 2 budget (the budget itself is [`crate::sm2`]). A
/// function the entry point calls is counted once per call, as a compiler
/// that inlines it would emit it. See [`shader_stats`] for what counts as
/// what.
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
    pub(super) fn add_call(&mut self, callee: &ShaderStats) {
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
///   swizzles, write masks and register naming rather than instructions:
///   `OpLoad`, `OpStore`, `OpAccessChain`, `OpVariable`,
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
    let module = load(spirv_bytes)?;
    let code = Code::read(&module).map_err(unsupported)?;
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
    let module = load(spirv_bytes)?;
    let code = Code::read(&module).map_err(unsupported)?;
    let names = names(&module);
    let entry = code.entry_point().map_err(unsupported)?;
    let invocation = Walk { code: &code, work: 0 }.invocation(entry, &[], 0).map_err(unsupported)?;
    let Some(function) = code.functions.get(&entry) else {
        return Err(unsupported(format!("entry point %{entry} is not a function")));
    };
    // Where each id of the body is defined.
    let defined: HashMap<u32, usize> =
        function.body.iter().enumerate().filter_map(|(index, i)| Some((i.result_id?, index))).collect();
    let texture_name = |mut at: u32| {
        // Back from the image operand through OpSampledImage, loads and
        // access chains to the variable, a few steps at most.
        for _ in 0..8 {
            let Some(i) = defined.get(&at).map(|index| function.body[*index]) else { break };
            if !matches!(i.class.opcode, Op::Load | Op::SampledImage | Op::AccessChain | Op::CopyObject) {
                break;
            }
            let Some(next) = id(i.operands.first()) else { break };
            at = next;
        }
        names.get(&at).filter(|n| !n.is_empty()).cloned().unwrap_or_else(|| format!("%{at}"))
    };
    let name_of_read =
        |index: usize| texture_name(function.body.get(index).and_then(|i| id(i.operands.first())).unwrap_or_default());
    // The reads a read's ids come from: back through the values that
    // compute them, stopping at each read reached.
    let reads_before = |index: usize| {
        let mut found = Vec::new();
        let mut seen = HashSet::new();
        let mut pending = function.body.get(index).map(|i| ids(i)).unwrap_or_default();
        while let Some(at) = pending.pop() {
            let Some(&at) = defined.get(&at) else { continue };
            if !seen.insert(at) {
                continue;
            }
            let i = function.body[at];
            match role(i.class.opcode) {
                Some(Role::Texture) => found.push(at),
                Some(_) => pending.extend(ids(i)),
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

/// What an instruction in a function body is to [`shader_stats`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Role {
    /// Computes its result from its id operands: an arithmetic instruction,
    /// or free.
    Value {
        arithmetic: bool,
    },
    Texture,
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

/// Whether `op` lies in the specification's range `first ..= last`.
fn within(op: Op, first: Op, last: Op) -> bool {
    (first as u32..=last as u32).contains(&(op as u32))
}

/// The role of `op`, or `None` for one not known here.
pub(super) fn role(op: Op) -> Option<Role> {
    use Op::*;
    let arithmetic = Role::Value { arithmetic: true };
    let free = Role::Value { arithmetic: false };
    let role = match op {
        _ if within(op, ConvertFToU, QuantizeToF16) => arithmetic,
        SatConvertSToU | SatConvertUToS => arithmetic,
        _ if within(op, SNegate, SMulExtended) => arithmetic,
        // With OpSelect.
        _ if within(op, Any, FUnordGreaterThanEqual) => arithmetic,
        _ if within(op, ShiftRightLogical, BitCount) => arithmetic,
        _ if within(op, DPdx, FwidthCoarse) => arithmetic,
        ImageQueryLod | AtomicLoad => arithmetic,
        _ if within(op, AtomicExchange, AtomicXor) => arithmetic,
        ImageSampleImplicitLod | ImageSampleExplicitLod | ImageSampleDrefImplicitLod | ImageSampleDrefExplicitLod => {
            Role::Texture
        }
        ImageSampleProjImplicitLod
        | ImageSampleProjExplicitLod
        | ImageSampleProjDrefImplicitLod
        | ImageSampleProjDrefExplicitLod => Role::Texture,
        ImageFetch | ImageGather | ImageDrefGather | ImageRead | ImageSparseRead => Role::Texture,
        _ if within(op, ImageSparseSampleImplicitLod, ImageSparseDrefGather) => Role::Texture,
        Undef | ImageTexelPointer | VectorExtractDynamic | VectorInsertDynamic | CompositeConstruct => free,
        CopyObject | Transpose | SampledImage | ImageQueryLevels | ImageQuerySamples | Bitcast | Phi => free,
        ImageSparseTexelsResident | CopyLogical | IsHelperInvocationEXT => free,
        _ if within(op, Image, ImageQuerySize) => free,
        // Their literal operands (a storage class, component indices) are
        // not ids, which rspirv's typed operands keep apart.
        Variable | ArrayLength | CompositeExtract | VectorShuffle | CompositeInsert => free,
        Load => Role::Load,
        AccessChain | InBoundsAccessChain | PtrAccessChain | InBoundsPtrAccessChain => Role::AccessChain,
        Store | CopyMemory | CopyMemorySized => Role::Store { value_at: 1 },
        // After the pointer, a scope and memory semantics.
        AtomicStore => Role::Store { value_at: 3 },
        ExtInst => Role::ExtInst,
        FunctionCall => Role::Call,
        Kill | TerminateInvocation | DemoteToHelperInvocation => Role::Kill,
        BranchConditional => Role::BranchConditional,
        Switch => Role::Switch,
        LoopMerge => Role::LoopMerge,
        ReturnValue => Role::ReturnValue,
        Nop | Line | NoLine | ImageWrite | ControlBarrier | MemoryBarrier | SelectionMerge | Label | Branch => {
            Role::Structure
        }
        Return | Unreachable | LifetimeStart | LifetimeStop => Role::Structure,
        _ if within(op, EmitVertex, EndStreamPrimitive) => Role::Structure,
        _ => return None,
    };
    Some(role)
}

/// The ids an instruction reads, in order: every id operand, less the
/// callee of a call and the set of an `OpExtInst`, which are not values.
pub(super) fn ids(i: &Instruction) -> Vec<u32> {
    let skip = usize::from(matches!(i.class.opcode, Op::FunctionCall | Op::ExtInst));
    i.operands.iter().skip(skip).filter_map(dr::Operand::id_ref_any).collect()
}

/// A function's parameter ids and the instructions of its body, labels
/// included, in order.
pub(super) struct Function<'m> {
    pub(super) parameters: Vec<u32>,
    pub(super) body: Vec<&'m Instruction>,
}

/// The parts of a module that hold code.
pub(super) struct Code<'m> {
    /// `(name, function id)` of each `OpEntryPoint`.
    pub(super) entry_points: Vec<(String, u32)>,
    /// `OpExtInstImport`: id to the set's name.
    pub(super) extended_sets: HashMap<u32, String>,
    pub(super) functions: HashMap<u32, Function<'m>>,
}

impl<'m> Code<'m> {
    fn read(module: &'m dr::Module) -> Parsed<Code<'m>> {
        let mut entry_points = Vec::new();
        for i in &module.entry_points {
            let (Some(function), Some(name)) = (id(i.operands.get(1)), string(i.operands.get(2))) else {
                return Err("an OpEntryPoint without its function or name".to_owned());
            };
            entry_points.push((name.to_owned(), function));
        }
        let mut extended_sets = HashMap::new();
        for i in &module.ext_inst_imports {
            let (Some(set), Some(name)) = (i.result_id, string(i.operands.first())) else {
                return Err("an OpExtInstImport without its id or name".to_owned());
            };
            extended_sets.insert(set, name.to_owned());
        }
        let mut functions = HashMap::new();
        for f in &module.functions {
            let Some(function_id) = f.def.as_ref().and_then(|d| d.result_id) else {
                return Err("an OpFunction without its id".to_owned());
            };
            let parameters = f
                .parameters
                .iter()
                .map(|p| p.result_id.ok_or_else(|| "an OpFunctionParameter without its id".to_owned()));
            let body = f.blocks.iter().flat_map(|b| b.label.iter().chain(&b.instructions)).collect();
            let function = Function { parameters: parameters.collect::<Parsed<_>>()?, body };
            if functions.insert(function_id, function).is_some() {
                return Err(format!("function %{function_id} is defined twice"));
            }
        }
        Ok(Code { entry_points, extended_sets, functions })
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

#[cfg(test)]
#[path = "stats_tests.rs"]
mod tests;
