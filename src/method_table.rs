// The reflection lookup methods, one row each.
//
// This file is `include!`d twice: by build.rs, which compiles
// shaders-glsl/water.frag once per row with the row's defines (and again
// with ANALYSIS added), and by src/method.rs, where the host reads the
// names, parameters and expectations. Adding a method is adding a row here
// and its code: a function in shaders-glsl/lib/waterline_lookup.glsl and
// its call in water.frag under the row's macro, nothing else.
//
// It holds plain items only, so that it compiles in both places.

/// A per-frame value a lookup reads besides the maps (`frame::Lookup`
/// carries them; the uniform block has a member for each).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LookupParameter {
    /// The typical method's constant k, in main-view uv per unit of N'.xz.
    TypicalK,
    /// One distance for every reflection, in metres.
    GlobalDistance,
}

/// One lookup method.
#[derive(Clone, Copy, Debug)]
pub struct MethodRow {
    /// The command-line name, also what reports call it.
    pub name: &'static str,
    /// The macro definitions water.frag is compiled with (NAME or NAME=VALUE).
    pub defines: &'static [&'static str],
    /// The per-frame values it reads.
    pub parameters: &'static [LookupParameter],
    /// One of the three the paper ran (on pixel shader 2.0 hardware).
    pub paper: bool,
    /// Whether its shading variant fits the ps_2_0 budget (`sm2`); a test
    /// holds the compiled SPIR-V to this.
    pub fits_ps_2_0: bool,
    /// Whether it reads the main view's opaque colour and depth (the
    /// screen-space methods): the renderer then draws the objects and the
    /// sky first, copies their colour and depth where the water samples
    /// them, and draws the water in a second render pass
    /// (`passes/screen_space.rs`). The water then writes no depth.
    pub screen_space: bool,
    /// One line for `--help` and the docs.
    pub summary: &'static str,
}

pub const METHOD_TABLE: &[MethodRow] = &[
    MethodRow {
        name: "typical",
        defines: &["METHOD_TYPICAL"],
        parameters: &[LookupParameter::TypicalK],
        paper: true,
        fits_ps_2_0: true,
        screen_space: false,
        summary: "uv0 + k N'.xz with a constant k (Lombard 2004)",
    },
    MethodRow {
        name: "dbs",
        defines: &["METHOD_DBS"],
        parameters: &[],
        paper: true,
        fits_ps_2_0: true,
        screen_space: false,
        summary: "distance-based sphere: AP = P + d R'",
    },
    MethodRow {
        name: "dbp",
        defines: &["METHOD_DBP"],
        parameters: &[],
        paper: true,
        fits_ps_2_0: true,
        screen_space: false,
        summary: "distance-based plane: R' meets the vertical plane through P + d R facing the eye",
    },
    MethodRow {
        // The fade length: 1 m of water behind P, what engines' "depth
        // fade" or "edge fade" defaults to in the order of magnitude; the
        // trade-off measures what it buys (docs/measurements-*.md).
        name: "typical-fade",
        defines: &["METHOD_TYPICAL_FADE", "FADE_DEPTH=1.0"],
        parameters: &[LookupParameter::TypicalK],
        paper: false,
        fits_ps_2_0: true,
        screen_space: false,
        summary: "typical with the engines' edge fade: k scaled by min(s / 1 m, 1), s the water behind P",
    },
    MethodRow {
        name: "direction",
        defines: &["METHOD_DIRECTION"],
        parameters: &[],
        paper: false,
        fits_ps_2_0: true,
        screen_space: false,
        summary: "the distance taken as infinite: only R''s direction counts (as Crest does)",
    },
    MethodRow {
        name: "global",
        defines: &["METHOD_GLOBAL"],
        parameters: &[LookupParameter::GlobalDistance],
        paper: false,
        fits_ps_2_0: true,
        screen_space: false,
        summary: "one distance for the whole scene (a planar reflection's single distortion strength)",
    },
    MethodRow {
        name: "dbs-iter1",
        defines: &["METHOD_DBS_ITERATIVE", "ITERATIONS=1"],
        parameters: &[],
        paper: false,
        fits_ps_2_0: true,
        screen_space: false,
        summary: "the paper's iterative DBS, one re-read of d where the guess landed",
    },
    MethodRow {
        name: "dbs-iter2",
        defines: &["METHOD_DBS_ITERATIVE", "ITERATIONS=2"],
        parameters: &[],
        paper: false,
        fits_ps_2_0: false,
        screen_space: false,
        summary: "iterative DBS, two re-reads",
    },
    MethodRow {
        name: "dbs-iter3",
        defines: &["METHOD_DBS_ITERATIVE", "ITERATIONS=3"],
        parameters: &[],
        paper: false,
        fits_ps_2_0: false,
        screen_space: false,
        summary: "iterative DBS, three re-reads",
    },
    MethodRow {
        name: "dbs-iter4",
        defines: &["METHOD_DBS_ITERATIVE", "ITERATIONS=4"],
        parameters: &[],
        paper: false,
        fits_ps_2_0: false,
        screen_space: false,
        summary: "iterative DBS, four re-reads",
    },
    MethodRow {
        name: "secant",
        defines: &["METHOD_SECANT", "LINEAR_STEPS=12", "REFINE_STEPS=3"],
        parameters: &[],
        paper: false,
        fits_ps_2_0: false,
        screen_space: false,
        summary: "a search along R' on the map's distances: 12 geometric steps, 3 bisections, a secant step",
    },
    MethodRow {
        name: "march",
        defines: &[
            "METHOD_MARCH",
            "MARCH_STEP_PX=8.0",
            "MARCH_MAX_ITERATIONS=16",
            "MARCH_DEPTH_TOLERANCE=0.5",
            "MARCH_BRACKET_PX=2.0",
        ],
        parameters: &[],
        paper: false,
        fits_ps_2_0: false,
        screen_space: false,
        summary: "a march along R' in map-pixel steps, bounded by boxes around what the map shows",
    },
    MethodRow {
        name: "adaptive",
        defines: &["METHOD_ADAPTIVE", "LINEAR_STEPS=8", "REFINE_STEPS=3", "ADAPTIVE_THRESHOLD=0.05"],
        parameters: &[LookupParameter::GlobalDistance],
        paper: false,
        fits_ps_2_0: false,
        screen_space: false,
        summary: "DBS, refined by the secant search only where DBS is in doubt",
    },
    MethodRow {
        // McGuire and Mara (2014), "Efficient GPU Screen-Space Ray Tracing"
        // (JCGT 3(4)): R' marched through the main view's depth by a
        // perspective-correct DDA in screen pixels (shaders-glsl/lib/ssr.glsl).
        // One pixel a step sees every surface the depth holds; 384 steps
        // cross a 512-pixel-wide view at 45 degrees and more; the depth's
        // surfaces are taken as 0.5 m thick, under the thinnest objects the
        // bundled scenes stand in the water (posts of 0.6 m). Off screen,
        // past the steps, or with nothing hit, the sky along R'.
        // ANALYSIS writes (uv, t, +1) where the march hit: uv the hit texel's
        // centre in the main view, t the distance along R' from P to the
        // ray there, in metres; and (uv, d_sky, -1) where it did not: uv
        // where R''s direction shows in the reflection map (what
        // `direction` looks up). `lab::ssr::coverage` counts them.
        name: "ssr",
        defines: &["METHOD_SSR", "SSR_STRIDE_PX=1.0", "SSR_MAX_STEPS=384", "SSR_THICKNESS=0.5"],
        parameters: &[],
        paper: false,
        fits_ps_2_0: false,
        screen_space: true,
        summary:
            "screen-space reflection: R' marched through the main view's depth (McGuire and Mara 2014), else the sky",
    },
    MethodRow {
        // The march of `ssr`; where it has no answer, DBS's lookup of the
        // reflection map. ANALYSIS: as `ssr` where the march hit; where it
        // did not, (DBS's reflection-map uv, the distance found there, -1).
        name: "ssr-dbs",
        defines: &["METHOD_SSR_DBS", "SSR_STRIDE_PX=1.0", "SSR_MAX_STEPS=384", "SSR_THICKNESS=0.5"],
        parameters: &[],
        paper: false,
        fits_ps_2_0: false,
        screen_space: true,
        summary: "ssr where the march hits, DBS's reflection-map lookup where it does not",
    },
];

/// The compiled water fragment module of the method named `name`: it
/// shades, or (`analysis`) writes what its lookup used.
pub fn water_module_name(name: &str, analysis: bool) -> String {
    let stem = name.replace('-', "_");
    if analysis {
        format!("water_{stem}_analysis.frag")
    } else {
        format!("water_{stem}.frag")
    }
}
