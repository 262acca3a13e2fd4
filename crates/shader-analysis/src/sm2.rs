//! The shader model 2 budget. The paper ran its water shaders on pixel
//! shader 2.0 hardware, so the variants it ran (typical, DBS, DBP) must stay
//! within what `ps_2_0` allowed: 32 texture and 64 arithmetic instructions,
//! four levels of dependent texture reads, and no flow control. The compiled
//! SPIR-V is measured by [`spirv::shader_stats`] (which says what counts as
//! what) and checked here; [`report`] is the table of every water fragment
//! variant, for the `tradeoff` command to print.

use std::fmt;

use crate::error::{Error, Result};
use crate::spirv::{self, ShaderStats};
use waterline_shaders::SHADERS;

/// What a pixel shader model allows one shader.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    pub name: &'static str,
    /// Texture reads and `texkill`s.
    pub texture_instructions: u32,
    pub arithmetic_instructions: u32,
    /// The longest chain of reads each at a coordinate computed from the
    /// read before ([`ShaderStats::dependent_read_depth`]); a chain round a
    /// loop exceeds any.
    pub dependent_read_levels: u32,
    /// Whether branches and loops are allowed at all.
    pub flow_control: bool,
}

/// Pixel shader 2.0 (Direct3D 9): the hardware the paper ran on.
pub const PS_2_0: Budget = Budget {
    name: "ps_2_0",
    texture_instructions: 32,
    arithmetic_instructions: 64,
    dependent_read_levels: 4,
    flow_control: false,
};

/// What the variants over the budget need instead.
pub const OVER_BUDGET: &str = "needs shader model 3";

/// One way a shader exceeds a budget.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Violation {
    TextureInstructions {
        used: u32,
        allowed: u32,
    },
    ArithmeticInstructions {
        used: u32,
        allowed: u32,
    },
    DependentReads {
        depth: u32,
        allowed: u32,
    },
    /// A read feeds its own coordinate round a loop: no fixed depth.
    DependentReadLoop,
    Branches(u32),
    Loops(u32),
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Violation::TextureInstructions { used, allowed } => {
                write!(f, "{used} texture instructions (at most {allowed})")
            }
            Violation::ArithmeticInstructions { used, allowed } => {
                write!(f, "{used} arithmetic instructions (at most {allowed})")
            }
            Violation::DependentReads { depth, allowed } => {
                write!(f, "dependent reads {depth} levels deep (at most {allowed})")
            }
            Violation::DependentReadLoop => write!(f, "dependent reads round a loop"),
            Violation::Branches(count) => write!(f, "{count} branch{}", if *count == 1 { "" } else { "es" }),
            Violation::Loops(count) => write!(f, "{count} loop{}", if *count == 1 { "" } else { "s" }),
        }
    }
}

impl Budget {
    /// Every way `stats` exceeds this budget; empty when it fits.
    pub fn violations(&self, stats: &ShaderStats) -> Vec<Violation> {
        let mut found = Vec::new();
        if stats.texture_instructions() > self.texture_instructions {
            let (used, allowed) = (stats.texture_instructions(), self.texture_instructions);
            found.push(Violation::TextureInstructions { used, allowed });
        }
        if stats.arithmetic > self.arithmetic_instructions {
            found.push(Violation::ArithmeticInstructions {
                used: stats.arithmetic,
                allowed: self.arithmetic_instructions,
            });
        }
        if stats.dependent_read_loop {
            found.push(Violation::DependentReadLoop);
        } else if stats.dependent_read_depth > self.dependent_read_levels {
            let (depth, allowed) = (stats.dependent_read_depth, self.dependent_read_levels);
            found.push(Violation::DependentReads { depth, allowed });
        }
        if !self.flow_control {
            if stats.branches > 0 {
                found.push(Violation::Branches(stats.branches));
            }
            if stats.loops > 0 {
                found.push(Violation::Loops(stats.loops));
            }
        }
        found
    }
}

/// Whether `module` (a name in [`SHADERS`]) is a variant of the water
/// surface's fragment shader, the shaders the budget is about.
pub fn is_water_fragment(module: &str) -> bool {
    module.starts_with("water_") && module.ends_with(".frag")
}

/// One water fragment variant, measured and checked against [`PS_2_0`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct VariantBudget {
    pub module: &'static str,
    pub stats: ShaderStats,
    pub violations: Vec<Violation>,
}

impl VariantBudget {
    /// "ps_2_0" within the budget, [`OVER_BUDGET`] otherwise.
    pub fn verdict(&self) -> &'static str {
        if self.violations.is_empty() {
            PS_2_0.name
        } else {
            OVER_BUDGET
        }
    }
}

/// Every water fragment variant that build.rs compiles, in its order.
/// Measured once a process: the modules are built in, and one trade-off
/// asks for their budgets four times.
pub fn water_variants() -> Result<Vec<VariantBudget>> {
    static MEASURED: std::sync::OnceLock<Vec<VariantBudget>> = std::sync::OnceLock::new();
    if let Some(measured) = MEASURED.get() {
        return Ok(measured.clone());
    }
    let measured = measure_water_variants()?;
    Ok(MEASURED.get_or_init(|| measured).clone())
}

fn measure_water_variants() -> Result<Vec<VariantBudget>> {
    SHADERS
        .iter()
        .filter(|m| is_water_fragment(m.name))
        .map(|&waterline_shaders::Module { name: module, spirv: bytes, .. }| {
            let stats = spirv::shader_stats(bytes)
                .map_err(|Error::Unsupported(message)| Error::Unsupported(format!("{module}: {message}")))?;
            Ok(VariantBudget { module, violations: PS_2_0.violations(&stats), stats })
        })
        .collect()
}

/// The table of [`water_variants`]: one line a variant with its counts and
/// whether it fits ps_2_0, and if not, why. A dependent depth of "loop" is a
/// read that feeds its own coordinate round a loop. Of the variants with a
/// refraction lookup or a wave filter other than the default, DBS's alone
/// are listed, with one of the two other than the default at a time.
pub fn report() -> Result<String> {
    let listed = |module: &str| {
        let (refraction, waves) = (module.contains("_refraction_"), module.contains("_waves_"));
        let dbs = ["water_dbs_refraction_", "water_dbs_waves_", "water_dbs_analysis_waves_"]
            .iter()
            .any(|prefix| module.starts_with(prefix));
        !(refraction || waves) || (dbs && !(refraction && waves))
    };
    let variants: Vec<VariantBudget> = water_variants()?.into_iter().filter(|v| listed(v.module)).collect();
    Ok(table(&variants))
}

fn table(variants: &[VariantBudget]) -> String {
    let width = variants.iter().map(|v| v.module.len()).chain(["module".len()]).max().unwrap_or(0);
    let mut out = format!(
        "{:<width$}  {:>7}  {:>10}  {:>9}  {:>8}  {:>5}  shader model\n",
        "module", "texture", "arithmetic", "dependent", "branches", "loops"
    );
    for variant in variants {
        let stats = &variant.stats;
        let dependent =
            if stats.dependent_read_loop { "loop".to_owned() } else { stats.dependent_read_depth.to_string() };
        let mut verdict = variant.verdict().to_owned();
        if !variant.violations.is_empty() {
            let reasons: Vec<String> = variant.violations.iter().map(Violation::to_string).collect();
            verdict = format!("{verdict}: {}", reasons.join(", "));
        }
        out.push_str(&format!(
            "{:<width$}  {:>7}  {:>10}  {:>9}  {:>8}  {:>5}  {verdict}\n",
            variant.module,
            stats.texture_instructions(),
            stats.arithmetic,
            dependent,
            stats.branches,
            stats.loops
        ));
    }
    out.push_str(&format!(
        "budget ({}): {} texture, {} arithmetic, {} dependent levels, {}\n",
        PS_2_0.name,
        PS_2_0.texture_instructions,
        PS_2_0.arithmetic_instructions,
        PS_2_0.dependent_read_levels,
        if PS_2_0.flow_control { "flow control" } else { "no flow control" }
    ));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stats(texture_samples: u32, arithmetic: u32, dependent_read_depth: u32) -> ShaderStats {
        ShaderStats { texture_samples, arithmetic, dependent_read_depth, ..ShaderStats::default() }
    }

    #[test]
    fn the_limits_themselves_fit() {
        assert_eq!(PS_2_0.violations(&stats(32, 64, 4)), []);
        assert_eq!(PS_2_0.violations(&ShaderStats::default()), []);
    }

    #[test]
    fn one_over_each_limit_is_a_violation() {
        assert_eq!(
            PS_2_0.violations(&stats(33, 65, 5)),
            [
                Violation::TextureInstructions { used: 33, allowed: 32 },
                Violation::ArithmeticInstructions { used: 65, allowed: 64 },
                Violation::DependentReads { depth: 5, allowed: 4 },
            ]
        );
        // texkill is a texture instruction.
        let killing = ShaderStats { kills: 1, ..stats(32, 0, 1) };
        assert_eq!(PS_2_0.violations(&killing), [Violation::TextureInstructions { used: 33, allowed: 32 }]);
    }

    #[test]
    fn any_flow_control_is_a_violation() {
        let looping = ShaderStats { branches: 1, loops: 1, ..stats(1, 1, 1) };
        assert_eq!(PS_2_0.violations(&looping), [Violation::Branches(1), Violation::Loops(1)]);
        let allowing = Budget { flow_control: true, ..PS_2_0 };
        assert_eq!(allowing.violations(&looping), []);
    }

    #[test]
    fn picks_every_water_fragment_variant() {
        assert!(is_water_fragment("water_dbs.frag"));
        assert!(is_water_fragment("water_dbp_analysis.frag"));
        assert!(!is_water_fragment("water.vert"));
        assert!(!is_water_fragment("scene_lit.frag"));
        let variants = water_variants().unwrap();
        let expected: Vec<&str> = SHADERS.iter().map(|m| m.name).filter(|m| is_water_fragment(m)).collect();
        assert_eq!(variants.iter().map(|v| v.module).collect::<Vec<_>>(), expected);
        for name in ["water_typical.frag", "water_dbs.frag", "water_dbp.frag"] {
            assert!(expected.contains(&name), "{name} is not compiled");
        }
    }

    #[test]
    fn the_table_marks_each_variant() {
        let within = VariantBudget { module: "water_a.frag", stats: stats(5, 40, 2), violations: Vec::new() };
        let looping = ShaderStats { branches: 2, loops: 1, ..stats(9, 70, 3) };
        let over = VariantBudget { module: "water_b.frag", violations: PS_2_0.violations(&looping), stats: looping };
        let text = table(&[within, over]);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 4, "{text}");
        assert!(lines[1].starts_with("water_a.frag") && lines[1].ends_with("  ps_2_0"), "{text}");
        assert!(lines[2].contains("needs shader model 3: 70 arithmetic instructions (at most 64), 2 branches, 1 loop"));
        let report = report().unwrap();
        assert!(report.lines().any(|l| l.starts_with("water_dbs.frag ")), "{report}");
    }
}
