//! The reflection lookup methods, keyed to their compiled shader variants.

use std::fmt;
use std::str::FromStr;

/// Where the water shader looks up the reflection (DESIGN.md, "Where the
/// reflection is looked up").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// `uv0 + k N'.xz` with a constant k (Lombard 2004).
    Typical,
    /// Distance-based sphere: `AP = P + d R'`.
    Dbs,
    /// Distance-based plane: `R'` meets the vertical plane through `RP`.
    Dbp,
}

impl Method {
    pub const ALL: [Method; 3] = [Method::Typical, Method::Dbs, Method::Dbp];

    pub fn name(self) -> &'static str {
        match self {
            Method::Typical => "typical",
            Method::Dbs => "dbs",
            Method::Dbp => "dbp",
        }
    }

    /// The compiled water fragment shader of this method (build.rs names).
    pub fn fragment_shader(self, analysis: bool) -> &'static str {
        match (self, analysis) {
            (Method::Typical, false) => "water_typical.frag",
            (Method::Dbs, false) => "water_dbs.frag",
            (Method::Dbp, false) => "water_dbp.frag",
            (Method::Typical, true) => "water_typical_analysis.frag",
            (Method::Dbs, true) => "water_dbs_analysis.frag",
            (Method::Dbp, true) => "water_dbp_analysis.frag",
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
        Method::ALL
            .into_iter()
            .find(|m| m.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| format!("unknown method '{s}' (expected typical, dbs or dbp)"))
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
