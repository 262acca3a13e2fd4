// The Fresnel table (crates/waterline/src/passes/fresnel.rs, fresnel.comp): 256 texels of
// cos(alpha) from 0 to 1 across, and rows of the slopes' standard deviation
// from 0 to FRESNEL_MAX_SIGMA up (row 0: the still mirror's). Its r is the
// air-to-water reflectance, g the water-to-air transmittance.
#ifndef FRESNEL_TABLE_GLSL
#define FRESNEL_TABLE_GLSL

const float FRESNEL_TABLE_SIZE = 256.0;
const float FRESNEL_SLOPE_ROWS = 32.0;
const float FRESNEL_MAX_SIGMA = 0.5;

// The coordinate of the texel centres for cos(alpha) in 0..1 and a row
// (0 to FRESNEL_SLOPE_ROWS - 1, fractional between rows).
vec2 fresnel_table_uv(float cos_alpha, float row) {
    return vec2((cos_alpha * (FRESNEL_TABLE_SIZE - 1.0) + 0.5) / FRESNEL_TABLE_SIZE, (row + 0.5) / FRESNEL_SLOPE_ROWS);
}

#endif  // FRESNEL_TABLE_GLSL
