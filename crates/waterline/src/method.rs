//! The reflection lookup methods: each is one row of `METHOD_TABLE`
//! (`waterline_shaders::method_table`, shared with build.rs), and a `Method` is an index
//! into it.

use std::fmt;
use std::str::FromStr;

pub use waterline_shaders::method_table::*;

/// An index into one of the row tables of method_table.rs: `$name(u8)`,
/// with a compile-time constructor by name (`named`), every row in order
/// (`every`), the row itself and its name, the names for messages, and
/// `Display`/`Debug` by name and `FromStr` from it (any case); `$what`
/// is what an unknown name is called in the error.
macro_rules! row_index {
    ($(#[$doc:meta])* $name:ident, $row:ty, $table:expr, $what:literal) => {
        $(#[$doc])*
        #[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(u8);

        impl $name {
            /// The row named `name`; a compile-time error when there is none.
            const fn named(name: &str) -> $name {
                let mut i = 0;
                while i < $table.len() {
                    if const_str_eq($table[i].name, name) {
                        return $name(i as u8);
                    }
                    i += 1;
                }
                panic!(concat!("no ", $what, " of that name in its table"));
            }

            /// Every row, in the table's order.
            pub fn every() -> impl Iterator<Item = $name> + Clone {
                (0..$table.len()).map(|i| $name(i as u8))
            }

            pub fn row(self) -> &'static $row {
                &$table[self.0 as usize]
            }

            pub fn name(self) -> &'static str {
                self.row().name
            }

            /// Its row's index in the table (0: the default).
            pub fn index(self) -> usize {
                self.0 as usize
            }

            /// Every name, comma-separated, for messages and `--help`.
            pub fn names() -> String {
                $name::every().map($name::name).collect::<Vec<_>>().join(", ")
            }
        }

        impl fmt::Debug for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.name())
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.name())
            }
        }

        impl FromStr for $name {
            type Err = String;
            fn from_str(s: &str) -> Result<$name, String> {
                $name::every()
                    .find(|r| r.name().eq_ignore_ascii_case(s))
                    .ok_or_else(|| format!(concat!("unknown ", $what, " '{}' (expected one of {})"), s, $name::names()))
            }
        }
    };
}

row_index!(
    /// Where the water shader looks up the reflection (docs/method.md lists them,
    /// "What is computed, and where"): one row of [`METHOD_TABLE`].
    Method,
    MethodRow,
    METHOD_TABLE,
    "method"
);

impl Method {
    /// `uv0 + k N'.xz` with a constant k (Lombard 2004).
    pub const TYPICAL: Method = Method::named("typical");
    /// Distance-based sphere: `AP = P + d R'`.
    pub const DBS: Method = Method::named("dbs");
    /// Distance-based plane: `R'` meets the vertical plane through `RP`.
    pub const DBP: Method = Method::named("dbp");
    /// Typical with the engines' edge fade where the water is shallow.
    pub const TYPICAL_FADE: Method = Method::named("typical-fade");
    /// Typical scaled by the eye's distance, as three.js's Water.
    pub const TYPICAL_EYE: Method = Method::named("typical-eye");
    /// One distance for the whole scene.
    pub const GLOBAL: Method = Method::named("global");
    /// The secant search on the map's distances (GPU Gems 3, chapter 17).
    pub const SECANT: Method = Method::named("secant");
    /// The bounded march in map-pixel steps.
    pub const MARCH: Method = Method::named("march");

    /// The paper's three, which ran on shader model 2 hardware.
    pub fn paper() -> impl Iterator<Item = Method> + Clone {
        Method::every().filter(|m| m.row().paper)
    }

    /// Whether it reads `parameter` from the frame.
    pub fn reads(self, parameter: LookupParameter) -> bool {
        self.row().parameters.contains(&parameter)
    }

    /// The compiled water fragment shader of this method with the default
    /// refraction and wave filter (build.rs names it): shading, or
    /// (`analysis`) writing what its lookup used.
    pub fn fragment_shader(self, analysis: bool) -> String {
        water_module_name(self.name(), 0, 0, analysis)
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

row_index!(
    /// Where the water shader reads the refraction map, and over which path
    /// it attenuates the refracted light: one row of [`REFRACTION_TABLE`].
    /// The default is the table's first row, `snell`.
    Refraction,
    RefractionRow,
    REFRACTION_TABLE,
    "refraction lookup"
);

/// The table's first row.
impl Default for Refraction {
    fn default() -> Refraction {
        Refraction(0)
    }
}

impl Refraction {
    /// Along T' to a floor at the depth behind P (the default).
    pub const SNELL: Refraction = Refraction::named("snell");
    /// The straight eye ray's point at s, bent by T' - T.
    pub const BEND: Refraction = Refraction::named("bend");

    /// The compiled water fragment shader of `method` with this refraction
    /// and the default wave filter.
    pub fn fragment_shader(self, method: Method) -> String {
        shading_module(method, self, WaveFilter::default())
    }

    /// Its analysis module: DBS's water shader writing what this lookup
    /// used (refraction-map uv, the path attenuated over, s at P).
    pub fn analysis_shader(self) -> String {
        water_refraction_analysis_module_name(self.index())
    }
}

row_index!(
    /// How the water's normals are filtered over each pixel's footprint: one
    /// row of [`WAVE_FILTER_TABLE`]. The default is the first row, `none`.
    WaveFilter,
    WaveFilterRow,
    WAVE_FILTER_TABLE,
    "wave filter"
);

/// The table's first row.
impl Default for WaveFilter {
    fn default() -> WaveFilter {
        WaveFilter(0)
    }
}

impl WaveFilter {
    /// The full-resolution normal map, unfiltered (the default).
    pub const NONE: WaveFilter = WaveFilter::named("none");
    /// The mean slope alone.
    pub const MEAN: WaveFilter = WaveFilter::named("mean");
    /// The mean and variance of the slopes.
    pub const LEAN: WaveFilter = WaveFilter::named("lean");

    /// Whether the water reads the slope moments' mip chain.
    pub fn filters(self) -> bool {
        self != WaveFilter::NONE
    }

    /// Whether the water reads the reflection map's mip chain.
    pub fn blurs_reflection(self) -> bool {
        self.row().defines.contains(&"WAVES_LEAN")
    }
}

/// The compiled water fragment module that shades with `method`,
/// `refraction` and `waves` (build.rs names it).
pub fn shading_module(method: Method, refraction: Refraction, waves: WaveFilter) -> String {
    water_module_name(method.name(), refraction.index(), waves.index(), false)
}

/// The compiled module of the sun's glint with `waves`.
pub fn glint_module(waves: WaveFilter) -> String {
    glint_module_name(waves.index())
}

/// The compiled module that writes what `method`'s reflection lookup used,
/// with `waves`.
pub fn analysis_module(method: Method, waves: WaveFilter) -> String {
    water_module_name(method.name(), 0, waves.index(), true)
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
            for w in WaveFilter::every() {
                let mut modules = vec![analysis_module(m, w)];
                modules.extend(Refraction::every().map(|r| shading_module(m, r, w)));
                for module in modules {
                    assert!(crate::shaders::spirv(&module).is_some(), "build.rs compiled no {module}");
                }
            }
        }
        assert_eq!(shading_module(Method::DBS, Refraction::default(), WaveFilter::default()), "water_dbs.frag");
        assert_eq!(
            shading_module(Method::DBS, Refraction::BEND, WaveFilter::LEAN),
            "water_dbs_refraction_bend_waves_lean.frag"
        );
        assert_eq!(analysis_module(Method::DBS, WaveFilter::MEAN), "water_dbs_analysis_waves_mean.frag");
        assert!("x"
            .parse::<WaveFilter>()
            .unwrap_err()
            .contains("unknown wave filter 'x' (expected one of none, mean, lean, lean-aniso)"));
    }
}
