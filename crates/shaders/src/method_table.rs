// The reflection lookup methods, one row each.
//
// This file is read twice: `include!`d by build.rs, which compiles
// shaders-glsl/water.frag once per row with the row's defines (and again
// with ANALYSIS added), and as this crate's `method_table` module, which
// the renderer's `method.rs` reads for the names, parameters and
// expectations. Adding a method is adding a row here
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
        // three.js's Water (examples/jsm/objects/Water.js) shifts its mirror
        // lookup by N.xz (0.001 + 1 / distance) distortionScale, the eye's
        // distance to P; its default distortionScale of 20, read as metres,
        // is where the shift is typical's (WL_TYPICAL_EYE_REFERENCE).
        name: "typical-eye",
        defines: &["METHOD_TYPICAL_EYE"],
        parameters: &[LookupParameter::TypicalK],
        paper: false,
        fits_ps_2_0: true,
        screen_space: false,
        summary: "typical scaled by the eye's distance, as three.js's Water: k N'.xz 20 m (0.001 / m + 1 / |P - C|)",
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

/// One refraction lookup: where the refraction map is read, and the path
/// length the attenuation uses. Every reflection method is compiled with
/// each; the first row is the default, whose modules carry no suffix.
#[derive(Clone, Copy, Debug)]
pub struct RefractionRow {
    /// The command-line name, also what reports call it.
    pub name: &'static str,
    /// The macro definitions water.frag is compiled with, besides the
    /// reflection method's.
    pub defines: &'static [&'static str],
    /// Whether the water shader with DBS's reflection and this refraction
    /// fits the ps_2_0 budget (`sm2`); a test holds the SPIR-V to this.
    pub fits_ps_2_0: bool,
    /// One line for `--help` and the docs.
    pub summary: &'static str,
}

pub const REFRACTION_TABLE: &[RefractionRow] = &[
    RefractionRow {
        // The default, the first row: on harbor it came closest to the frame
        // traced of the lookups that fit ps_2_0, for `bend`'s water-pass
        // time (docs/measurements-2026-12-16.md, "The refraction lookups
        // against the truth"; DBP's shader with it takes all 64 of ps_2_0's
        // arithmetic instructions).
        name: "snell",
        defines: &["REFRACTION_SNELL", "SNELL_REREADS=0"],
        fits_ps_2_0: true,
        summary: "along T' to a floor at the depth the map shows behind P; attenuated over the path along T'",
    },
    RefractionRow {
        name: "typical",
        defines: &["REFRACTION_TYPICAL"],
        fits_ps_2_0: true,
        summary: "uv0 + k N'.xz, the paper's perturbation; attenuated over the eye ray's s there",
    },
    RefractionRow {
        name: "bend",
        defines: &["REFRACTION_BEND"],
        fits_ps_2_0: true,
        summary: "uv(P + s (E + T' - T)), s at P; attenuated over the straight eye ray's s",
    },
    RefractionRow {
        name: "snell-reread",
        defines: &["REFRACTION_SNELL", "SNELL_REREADS=1"],
        fits_ps_2_0: false,
        summary: "snell, then at the depth the map shows where that lands (one more dependent read)",
    },
    RefractionRow {
        name: "march",
        defines: &["REFRACTION_MARCH", "REFRACTION_STEPS=12", "REFRACTION_REFINE_STEPS=4"],
        fits_ps_2_0: false,
        summary: "the first crossing along T' of the refraction map's geometry (12 steps, 4 bisections)",
    },
];

/// How the water's normals are filtered over a pixel's footprint. Every
/// reflection method is compiled with each, and with each refraction; the
/// first row is the default, whose modules carry no suffix.
#[derive(Clone, Copy, Debug)]
pub struct WaveFilterRow {
    /// The command-line name, also what reports call it.
    pub name: &'static str,
    /// The macro definitions water.frag is compiled with, besides the
    /// reflection method's and the refraction's.
    pub defines: &'static [&'static str],
    /// Whether the water shader with DBS's reflection, the default
    /// refraction and this filter fits the ps_2_0 budget (`sm2`).
    pub fits_ps_2_0: bool,
    /// One line for `--help` and the docs.
    pub summary: &'static str,
}

pub const WAVE_FILTER_TABLE: &[WaveFilterRow] = &[
    WaveFilterRow {
        name: "none",
        defines: &[],
        fits_ps_2_0: true,
        summary: "the full-resolution normal map, bilinear, as the paper reads it: the far water aliases",
    },
    WaveFilterRow {
        name: "mean",
        defines: &["WAVES_MEAN"],
        fits_ps_2_0: true,
        summary: "the mean slope over the footprint (mipmaps) alone: the far water turns mirror-flat",
    },
    WaveFilterRow {
        name: "lean",
        defines: &["WAVES_LEAN"],
        fits_ps_2_0: false,
        summary:
            "mean and variance of the slopes (LEAN): the reflection blurred by the slope lobe, Fresnel averaged over it",
    },
    WaveFilterRow {
        // On harbor the anisotropic read kept the distant posts'
        // reflections, which lean's one level blurs away, but scored worse
        // than lean against the reference, and flickered more, for about
        // twice lean's water pass on lavapipe (docs/measurements-2026-12-16.md,
        // "Filtered waves"). It stays a choice, not the default.
        name: "lean-aniso",
        defines: &["WAVES_LEAN", "WAVES_ANISOTROPIC"],
        fits_ps_2_0: false,
        summary: "lean, the reflection read anisotropically along the slope lobe (16 times, where the device can)",
    },
];

/// The shading module of the method named `name` with the refraction
/// lookup of row `refraction` and the wave filter of row `waves` (rows 0,
/// the defaults, add no suffix), or (`analysis`) its analysis variant,
/// which reads no refraction.
pub fn water_module_name(name: &str, refraction: usize, waves: usize, analysis: bool) -> String {
    let mut module = format!("water_{}", name.replace('-', "_"));
    if analysis {
        module.push_str("_analysis");
    } else if refraction != 0 {
        module.push_str(&format!("_refraction_{}", REFRACTION_TABLE[refraction].name.replace('-', "_")));
    }
    if waves != 0 {
        module.push_str(&format!("_waves_{}", WAVE_FILTER_TABLE[waves].name));
    }
    module + ".frag"
}

/// The sun glint's module with the wave filter of row `waves` (row 0 adds
/// no suffix).
pub fn glint_module_name(waves: usize) -> String {
    if waves == 0 {
        "glint.frag".to_string()
    } else {
        format!("glint_waves_{}.frag", WAVE_FILTER_TABLE[waves].name.replace('-', "_"))
    }
}

/// The analysis module of the refraction lookup `refraction`: DBS's water
/// shader writing what the refraction lookup used.
pub fn water_refraction_analysis_module_name(refraction: usize) -> String {
    format!("water_refraction_{}_analysis.frag", REFRACTION_TABLE[refraction].name.replace('-', "_"))
}
