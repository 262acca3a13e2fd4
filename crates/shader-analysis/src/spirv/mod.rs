//! Reading the compiled SPIR-V: the layout of a block, to check host structs
//! shared with shaders against the modules (`layout`), the
//! specialization constants a pipeline must fill, and what an entry
//! point's code asks of the hardware (`stats`: texture reads,
//! arithmetic, how deep reads depend on reads, flow control), for the
//! shader model 2 budget of [`super::sm2`].
//!
//! rspirv reads the module into typed instructions and spirq reflects its
//! specialization constants; what is the project's own is what it reads
//! off them. Anything not understood is an `Error::Unsupported`, never a
//! panic.

mod layout;
mod stats;
mod walk;

#[cfg(test)]
mod assembler;

pub use layout::{
    block_layout, block_names, descriptor_bindings, float_specialization_ids, specialization_ids, BlockLayout,
    BlockMember, DescriptorBinding,
};
pub use stats::{shader_stats, texture_reads, ShaderStats, TextureRead};

use rspirv::dr;
use rspirv::spirv;

use crate::error::{Error, Result};

/// What the readers here report: a message, which the public functions
/// turn into `Error::Unsupported`.
type Parsed<T> = std::result::Result<T, String>;

fn unsupported(message: String) -> Error {
    Error::Unsupported(format!("SPIR-V: {message}"))
}

/// The module in `bytes`, read by rspirv. rspirv reads only little-endian
/// modules; the specification allows either byte order (the magic number
/// tells which), so a big-endian one is swapped first.
fn load(bytes: &[u8]) -> Result<dr::Module> {
    if !bytes.len().is_multiple_of(4) {
        return Err(unsupported(format!("a module of {} bytes is not a whole number of words", bytes.len())));
    }
    let magic = bytes.get(..4).map(|m| u32::from_le_bytes([m[0], m[1], m[2], m[3]]));
    let words: Vec<u32> = if magic == Some(spirv::MAGIC_NUMBER.swap_bytes()) {
        bytes.chunks_exact(4).map(|w| u32::from_be_bytes([w[0], w[1], w[2], w[3]])).collect()
    } else {
        bytes.chunks_exact(4).map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]])).collect()
    };
    check_framing(&words).map_err(unsupported)?;
    rspirv::dr::load_words(words).map_err(|e| unsupported(e.to_string()))
}

/// Words before the first instruction: magic, version, generator, id bound,
/// schema.
const HEADER_WORDS: usize = 5;

/// Each instruction's word count is at least 1 and ends inside the module.
/// rspirv trusts the count when it reads a string operand, and a count
/// that runs past the end makes it panic (rspirv 0.13), so it is checked
/// here first.
fn check_framing(words: &[u32]) -> Parsed<()> {
    let mut at = HEADER_WORDS;
    while at < words.len() {
        let (count, opcode) = ((words[at] >> 16) as usize, words[at] & 0xffff);
        if count == 0 {
            return Err(format!("instruction at word {at} (opcode {opcode}) has a word count of 0"));
        }
        if at + count > words.len() {
            let left = words.len() - at;
            return Err(format!(
                "instruction at word {at} (opcode {opcode}) needs {count} words; the module ends after {left}"
            ));
        }
        at += count;
    }
    Ok(())
}

/// The id an operand names, for operands that are ids.
fn id(operand: Option<&dr::Operand>) -> Option<u32> {
    operand.and_then(dr::Operand::id_ref_any)
}

/// A literal number operand.
fn literal(operand: Option<&dr::Operand>) -> Option<u32> {
    match operand {
        Some(dr::Operand::LiteralBit32(value)) => Some(*value),
        _ => None,
    }
}

/// A literal string operand.
fn string(operand: Option<&dr::Operand>) -> Option<&str> {
    match operand {
        Some(dr::Operand::LiteralString(value)) => Some(value),
        _ => None,
    }
}

/// The `OpName` of every id that has one.
fn names(module: &dr::Module) -> std::collections::HashMap<u32, String> {
    module
        .debug_names
        .iter()
        .filter(|i| i.class.opcode == spirv::Op::Name)
        .filter_map(|i| Some((id(i.operands.first())?, string(i.operands.get(1))?.to_owned())))
        .collect()
}
