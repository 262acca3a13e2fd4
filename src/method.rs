//! The reflection lookup methods: each is one row of `METHOD_TABLE`
//! (src/method_table.rs, shared with build.rs), and a `Method` is an index
//! into it.

use std::fmt;
use std::str::FromStr;

include!("method_table.rs");

/// Where the water shader looks up the reflection (the README lists them,
/// "What is computed, and where"): one row of [`METHOD_TABLE`].
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Method(u8);

impl Method {
    /// `uv0 + k N'.xz` with a constant k (Lombard 2004).
    pub const TYPICAL: Method = Method::named("typical");
    /// Distance-based sphere: `AP = P + d R'`.
    pub const DBS: Method = Method::named("dbs");
    /// Distance-based plane: `R'` meets the vertical plane through `RP`.
    pub const DBP: Method = Method::named("dbp");
    /// Typical with the engines' edge fade where the water is shallow.
    pub const TYPICAL_FADE: Method = Method::named("typical-fade");
    /// One distance for the whole scene.
    pub const GLOBAL: Method = Method::named("global");
    /// The secant search on the map's distances (GPU Gems 3, chapter 17).
    pub const SECANT: Method = Method::named("secant");
    /// The bounded march in map-pixel steps.
    pub const MARCH: Method = Method::named("march");

    /// The row named `name`; a compile-time error when there is none.
    const fn named(name: &str) -> Method {
        let mut i = 0;
        while i < METHOD_TABLE.len() {
            if const_str_eq(METHOD_TABLE[i].name, name) {
                return Method(i as u8);
            }
            i += 1;
        }
        panic!("no method of that name in METHOD_TABLE");
    }

    /// Every method, in the table's order.
    pub fn every() -> impl Iterator<Item = Method> + Clone {
        (0..METHOD_TABLE.len()).map(|i| Method(i as u8))
    }

    /// The paper's three, which ran on shader model 2 hardware.
    pub fn paper() -> impl Iterator<Item = Method> + Clone {
        Method::every().filter(|m| m.row().paper)
    }

    pub fn row(self) -> &'static MethodRow {
        &METHOD_TABLE[self.0 as usize]
    }

    pub fn name(self) -> &'static str {
        self.row().name
    }

    /// Whether it reads `parameter` from the frame.
    pub fn reads(self, parameter: LookupParameter) -> bool {
        self.row().parameters.contains(&parameter)
    }

    /// The compiled water fragment shader of this method (build.rs names it).
    pub fn fragment_shader(self, analysis: bool) -> String {
        water_module_name(self.name(), analysis)
    }

    /// The names of every method, comma-separated, for messages and `--help`.
    pub fn names() -> String {
        Method::every().map(Method::name).collect::<Vec<_>>().join(", ")
    }
}

const fn const_str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

impl fmt::Debug for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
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
        Method::every()
            .find(|m| m.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| format!("unknown method '{s}' (expected one of {})", Method::names()))
    }
}

/// Where the water shader reads the refraction map, and over which path
/// it attenuates the refracted light: one row of [`REFRACTION_TABLE`].
/// The default is the table's first row, `snell`.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct Refraction(u8);

impl Refraction {
    /// Along T' to a floor at the depth behind P (the default).
    pub const SNELL: Refraction = Refraction::named("snell");
    /// The straight eye ray's point at s, bent by T' - T.
    pub const BEND: Refraction = Refraction::named("bend");

    /// The row named `name`; a compile-time error when there is none.
    const fn named(name: &str) -> Refraction {
        let mut i = 0;
        while i < REFRACTION_TABLE.len() {
            if const_str_eq(REFRACTION_TABLE[i].name, name) {
                return Refraction(i as u8);
            }
            i += 1;
        }
        panic!("no refraction lookup of that name in REFRACTION_TABLE");
    }

    /// Every refraction lookup, in the table's order.
    pub fn every() -> impl Iterator<Item = Refraction> + Clone {
        (0..REFRACTION_TABLE.len()).map(|i| Refraction(i as u8))
    }

    pub fn row(self) -> &'static RefractionRow {
        &REFRACTION_TABLE[self.0 as usize]
    }

    pub fn name(self) -> &'static str {
        self.row().name
    }

    /// The compiled water fragment shader of `method` with this refraction.
    pub fn fragment_shader(self, method: Method) -> String {
        water_refraction_module_name(method.name(), self.0 as usize)
    }

    /// Its analysis module: DBS's water shader writing what this lookup
    /// used (refraction-map uv, the path attenuated over, s at P).
    pub fn analysis_shader(self) -> String {
        water_refraction_analysis_module_name(self.0 as usize)
    }

    /// The names of every refraction lookup, comma-separated.
    pub fn names() -> String {
        Refraction::every().map(Refraction::name).collect::<Vec<_>>().join(", ")
    }
}

impl fmt::Debug for Refraction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl fmt::Display for Refraction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Refraction {
    type Err = String;
    fn from_str(s: &str) -> Result<Refraction, String> {
        Refraction::every()
            .find(|r| r.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| format!("unknown refraction lookup '{s}' (expected one of {})", Refraction::names()))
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_parse_back() {
        let mut seen = std::collections::HashSet::new();
        for m in Method::every() {
            assert!(seen.insert(m.name()), "{m} twice");
            assert_eq!(m.name().parse::<Method>(), Ok(m));
            assert!(!m.row().defines.is_empty(), "{m} selects no code in water.frag");
        }
        assert!("nope".parse::<Method>().unwrap_err().contains("dbs, dbp"));
        assert_eq!(Method::paper().map(Method::name).collect::<Vec<_>>(), ["typical", "dbs", "dbp"]);
    }

    #[test]
    fn every_method_has_its_modules() {
        for m in Method::every() {
            for analysis in [false, true] {
                let module = m.fragment_shader(analysis);
                assert!(crate::gpu::shaders::spirv(&module).is_some(), "build.rs compiled no {module}");
            }
        }
    }
}
