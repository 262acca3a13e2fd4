//! The reflection lookup methods, keyed to their compiled shader variants.

use std::fmt;
use std::str::FromStr;

/// Where the water shader looks up the reflection (DESIGN.md, "Where the
/// reflection is looked up").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Method {
    /// `uv0 + k N'.xz` with a constant k (Lombard 2004).
    Typical,
    /// Distance-based sphere: `AP = P + d R'`.
    Dbs,
    /// Distance-based plane: `R'` meets the vertical plane through `RP`.
    Dbp,
    /// The distance taken as infinite: only `R'`'s direction (as Crest does).
    Direction,
    /// One distance for the whole scene (as Unreal's planar reflections'
    /// normal-distortion strength amounts to); the renderer's
    /// `global_distance`.
    Global,
    /// DBS re-reading the distance where the last guess landed, 1 to 4 times
    /// (the paper's iterative version).
    DbsIterative(u8),
    /// A search on the reflection map's distances along `R'`, as GPU Gems 3
    /// chapter 17 searches distance maps: 12 geometric linear steps for the
    /// first crossing, 3 bisections and a secant step inside it.
    Secant,
    /// A march along `R'` through the reflection map from DBS's guess, in
    /// steps measured in map pixels (1, doubling up to 8), each crossing
    /// halved down to 2 pixels, kept if the ray went through the surface
    /// there rather than behind a nearer object's edge, and closed with a
    /// secant step; 16 reads at most.
    March,
    /// DBS, refined by the secant search (8 linear steps) only where DBS is in doubt: the distance
    /// found at the DBS point differs from the one DBS assumed by more than
    /// 5 % (the paper's error estimate), or one of three probes along `R'`
    /// (at 0.2, 1 and 5 times the scene's median distance, `global_distance`)
    /// is already behind a surface.
    Adaptive,
}

impl Method {
    /// The paper's three, which ran on shader model 2 hardware.
    pub const ALL: [Method; 3] = [Method::Typical, Method::Dbs, Method::Dbp];

    /// Every method waterline has.
    pub const EVERY: [Method; 12] = [
        Method::Typical,
        Method::Dbs,
        Method::Dbp,
        Method::Direction,
        Method::Global,
        Method::DbsIterative(1),
        Method::DbsIterative(2),
        Method::DbsIterative(3),
        Method::DbsIterative(4),
        Method::Secant,
        Method::March,
        Method::Adaptive,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Method::Typical => "typical",
            Method::Dbs => "dbs",
            Method::Dbp => "dbp",
            Method::Direction => "direction",
            Method::Global => "global",
            Method::DbsIterative(1) => "dbs-iter1",
            Method::DbsIterative(2) => "dbs-iter2",
            Method::DbsIterative(3) => "dbs-iter3",
            Method::DbsIterative(_) => "dbs-iter4",
            Method::Secant => "secant",
            Method::March => "march",
            Method::Adaptive => "adaptive",
        }
    }

    /// The compiled water fragment shader of this method (build.rs names).
    pub fn fragment_shader(self, analysis: bool) -> &'static str {
        macro_rules! pick {
            ($name:literal) => {
                if analysis {
                    concat!("water_", $name, "_analysis.frag")
                } else {
                    concat!("water_", $name, ".frag")
                }
            };
        }
        match self {
            Method::Typical => pick!("typical"),
            Method::Dbs => pick!("dbs"),
            Method::Dbp => pick!("dbp"),
            Method::Direction => pick!("direction"),
            Method::Global => pick!("global"),
            Method::DbsIterative(1) => pick!("dbs_iter1"),
            Method::DbsIterative(2) => pick!("dbs_iter2"),
            Method::DbsIterative(3) => pick!("dbs_iter3"),
            Method::DbsIterative(_) => pick!("dbs_iter4"),
            Method::Secant => pick!("secant"),
            Method::March => pick!("march"),
            Method::Adaptive => pick!("adaptive"),
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Method, String> {
        Method::EVERY.into_iter().find(|m| m.name().eq_ignore_ascii_case(s)).ok_or_else(|| {
            let names: Vec<&str> = Method::EVERY.iter().map(|m| m.name()).collect();
            format!("unknown method '{s}' (expected one of {})", names.join(", "))
        })
    }
}

/// What a frame's fragment shaders compute: the full shading with a lookup
/// method, or the benchmark's floor (the same passes, targets and draws with
/// constant-output fragment shaders).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Shading {
    Lookup(Method),
    Floor,
}

impl Shading {
    pub fn name(self) -> &'static str {
        match self {
            Shading::Lookup(m) => m.name(),
            Shading::Floor => "floor",
        }
    }
}

impl fmt::Display for Shading {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
