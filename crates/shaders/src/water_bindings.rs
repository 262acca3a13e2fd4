// The water pass's descriptor set 1, one combined image sampler a binding.
//
// The one source of its numbering: build.rs `include!`s this file and
// defines `WATER_BINDING_<NAME>` for every shader from it (water.frag and
// glint.frag declare `layout(set = 1, binding = WATER_BINDING_...)`), and
// the renderer's water pass writes each binding by its variant here. A test
// (crates/waterline/tests/it/layout.rs) reads every binding back from the compiled SPIR-V
// and requires each sampler, by its GLSL name, at its binding here.
//
// It holds plain items only, so that it compiles in both places.

/// A binding of the water pass's set 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum WaterBinding {
    /// rgb: the mirrored scene, a: d; linear, clamped.
    ReflectionMap,
    /// rgb: the underwater scene, a: s; linear, clamped.
    RefractionMap,
    /// xyz: the wave normal N', w: the height; linear, repeating.
    NormalMap,
    /// r: air-to-water R, g: water-to-air T; linear, clamped.
    FresnelTable,
    /// The reflection map again, nearest: between an object and the sky
    /// behind it a filtered distance would be neither.
    ReflectionDistance,
    /// The refraction map again, nearest, for its path length.
    RefractionPath,
    /// The main view's colour before the water (screen-space methods).
    OpaqueColour,
    /// The main view's depth before the water (screen-space methods).
    OpaqueDepth,
    /// The slope moments' mip chain (filtered waves), trilinear, repeating.
    SlopeMoments,
    /// The reflection map's colour with a mip chain, trilinear (`lean`).
    ReflectionMips,
    /// The same through an anisotropic sampler (`lean-aniso`).
    ReflectionMipsAnisotropic,
}

impl WaterBinding {
    /// Every binding, in binding order.
    pub const ALL: [WaterBinding; 11] = [
        WaterBinding::ReflectionMap,
        WaterBinding::RefractionMap,
        WaterBinding::NormalMap,
        WaterBinding::FresnelTable,
        WaterBinding::ReflectionDistance,
        WaterBinding::RefractionPath,
        WaterBinding::OpaqueColour,
        WaterBinding::OpaqueDepth,
        WaterBinding::SlopeMoments,
        WaterBinding::ReflectionMips,
        WaterBinding::ReflectionMipsAnisotropic,
    ];

    /// Its binding number in set 1.
    pub const fn binding(self) -> u32 {
        self as u32
    }

    /// The macro the shaders read its binding from.
    pub const fn macro_name(self) -> &'static str {
        match self {
            WaterBinding::ReflectionMap => "WATER_BINDING_REFLECTION_MAP",
            WaterBinding::RefractionMap => "WATER_BINDING_REFRACTION_MAP",
            WaterBinding::NormalMap => "WATER_BINDING_NORMAL_MAP",
            WaterBinding::FresnelTable => "WATER_BINDING_FRESNEL_TABLE",
            WaterBinding::ReflectionDistance => "WATER_BINDING_REFLECTION_DISTANCE",
            WaterBinding::RefractionPath => "WATER_BINDING_REFRACTION_PATH",
            WaterBinding::OpaqueColour => "WATER_BINDING_OPAQUE_COLOUR",
            WaterBinding::OpaqueDepth => "WATER_BINDING_OPAQUE_DEPTH",
            WaterBinding::SlopeMoments => "WATER_BINDING_SLOPE_MOMENTS",
            WaterBinding::ReflectionMips => "WATER_BINDING_REFLECTION_MIPS",
            WaterBinding::ReflectionMipsAnisotropic => "WATER_BINDING_REFLECTION_MIPS_ANISOTROPIC",
        }
    }

    /// The name of the sampler the shaders declare at it (the two mip
    /// chains' bindings hold one name, chosen by the wave filter).
    pub const fn glsl_name(self) -> &'static str {
        match self {
            WaterBinding::ReflectionMap => "reflection_map",
            WaterBinding::RefractionMap => "refraction_map",
            WaterBinding::NormalMap => "normal_map",
            WaterBinding::FresnelTable => "fresnel_table",
            WaterBinding::ReflectionDistance => "reflection_distance",
            WaterBinding::RefractionPath => "refraction_path",
            WaterBinding::OpaqueColour => "opaque_colour",
            WaterBinding::OpaqueDepth => "opaque_depth",
            WaterBinding::SlopeMoments => "slope_moments",
            WaterBinding::ReflectionMips | WaterBinding::ReflectionMipsAnisotropic => "reflection_mips",
        }
    }
}
