//! The walk over one invocation of a function: the dependent-read depth of
//! every id, round loops until nothing changes, into the functions it calls.

use std::collections::HashMap;

use rspirv::dr::{self, Instruction};

use super::stats::{ids, role, Code, Role, ShaderStats};
use super::{id, literal, Parsed};

/// Calls nested deeper than this are taken for recursion, which SPIR-V
/// forbids.
const MAX_CALL_DEPTH: u32 = 64;
/// Instructions visited before the walk gives up: a malformed module can
/// call one function from many places many levels deep.
const MAX_WORK: u64 = 1 << 24;
/// GLSL.std.450's `Modf` and `Frexp`, which write through their last operand.
const GLSL_MODF: u32 = 35;
const GLSL_FREXP: u32 = 51;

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
pub(super) struct Invocation {
    pub(super) stats: ShaderStats,
    returned: u32,
    parameters: Vec<u32>,
    /// `(index in the body, depth)` of each read in the function's own
    /// body, in order.
    pub(super) reads: Vec<(usize, u32)>,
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

pub(super) struct Walk<'c, 'm> {
    pub(super) code: &'c Code<'m>,
    /// Instructions visited so far, against [`MAX_WORK`].
    pub(super) work: u64,
}

impl Walk<'_, '_> {
    pub(super) fn invocation(&mut self, id: u32, arguments: &[u32], call_depth: u32) -> Parsed<Invocation> {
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
                self.step(instruction, index, &mut frame, call_depth)
                    .map_err(|e| format!("instruction {index} of function %{id}: {e}"))?;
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

    fn step(&mut self, i: &Instruction, index: usize, frame: &mut Frame, call_depth: u32) -> Parsed<()> {
        let opname = i.class.opname;
        let Some(role) = role(i.class.opcode) else {
            return Err(format!("Op{opname} is not known to the shader analysis"));
        };
        let result = || i.result_id.ok_or_else(|| format!("Op{opname} has no result id"));
        let operand = |at: usize| id(i.operands.get(at)).ok_or_else(|| format!("Op{opname} has no id operand {at}"));
        let ids = ids(i);
        let counting = frame.counting;
        let depths = &mut frame.depths;
        let stats = &mut frame.stats;
        match role {
            Role::Value { arithmetic } => {
                if let Some(result) = i.result_id {
                    depths.raise(result, depths.max_of(&ids));
                }
                if arithmetic && counting {
                    stats.arithmetic += 1;
                }
            }
            Role::Texture => {
                let depth = depths.max_of(&ids).saturating_add(1);
                depths.raise(result()?, depth);
                let depth = depth.min(depths.cap);
                stats.dependent_read_depth = stats.dependent_read_depth.max(depth);
                frame.reads.insert(index, depth);
                if counting {
                    stats.texture_samples += 1;
                }
            }
            Role::ExtInst => {
                let set = operand(0)?;
                let Some(name) = self.code.extended_sets.get(&set) else {
                    return Err(format!("OpExtInst uses %{set}, which is no OpExtInstImport"));
                };
                if name == "GLSL.std.450" {
                    let depth = depths.max_of(&ids);
                    depths.raise(result()?, depth);
                    let instruction = match i.operands.get(1) {
                        Some(dr::Operand::LiteralExtInstInteger(n)) => Some(*n),
                        other => literal(other),
                    };
                    if matches!(instruction, Some(GLSL_MODF | GLSL_FREXP)) {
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
                let callee = operand(0)?;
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
                frame.depths.raise(result()?, invocation.returned);
                for (argument, depth) in arguments.iter().zip(&invocation.parameters) {
                    frame.depths.store(*argument, *depth);
                }
            }
            Role::Load => {
                let depth = depths.load(operand(0)?);
                depths.raise(result()?, depth);
            }
            Role::AccessChain => {
                let (result, base) = (result()?, operand(0)?);
                let root = depths.root(base);
                depths.roots.insert(result, root);
                let depth = depths.load(base).max(depths.max_of(&ids));
                depths.raise(result, depth);
            }
            Role::Store { value_at } => {
                let value = depths.load(operand(value_at)?);
                depths.store(operand(0)?, value);
            }
            Role::Kill => {
                if counting {
                    stats.kills += 1;
                }
            }
            Role::BranchConditional => {
                // Both ways to the same block is no decision.
                if counting && operand(1)? != operand(2)? {
                    stats.branches += 1;
                }
            }
            Role::Switch => {
                // A switch with only a default, as the optimiser leaves
                // round an early return, is an unconditional jump.
                if counting && i.operands.len() > 2 {
                    stats.branches += 1;
                }
            }
            Role::LoopMerge => {
                if counting {
                    stats.loops += 1;
                }
            }
            Role::ReturnValue => {
                frame.returned = frame.returned.max(depths.load(operand(0)?));
            }
            Role::Structure => {}
        }
        Ok(())
    }
}
