// From radiance to a picture (crates/scene/src/picture.rs, `Picture::map`): the
// exposure's multiplier `scale` (2^stops), then the tone mapping,
// `tone_mapping` 0 for the clamp to 0..1 and 1 for ACES as Narkowicz
// fitted it (with his 0.6 pre-exposure folded into the coefficients, as
// FLIP writes it). Linear display values in 0..1 come out; the sRGB
// encoding follows.
#ifndef WL_PICTURE_GLSL
#define WL_PICTURE_GLSL

vec3 wl_picture(vec3 radiance, float scale, float tone_mapping) {
    // Bounded so that x^2 stays finite.
    vec3 x = clamp(radiance * scale, vec3(0.0), vec3(1e18));
    vec3 aces = (x * x * (0.6 * 0.6 * 2.51) + x * (0.6 * 0.03)) / (x * x * (0.6 * 0.6 * 2.43) + x * (0.6 * 0.59) + 0.14);
    return clamp(tone_mapping > 0.5 ? aces : x, vec3(0.0), vec3(1.0));
}

#endif  // WL_PICTURE_GLSL
