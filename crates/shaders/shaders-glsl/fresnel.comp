#version 450
// The Fresnel lookup table, built once: texel (i, j) holds, for
// cos(alpha) = i/(N-1) and slopes of standard deviation
// sigma = j/(M-1) * sigma_max about the mean normal,
//   r: the air-to-water reflectance at the eye's incidence angle alpha,
//      averaged over the slopes (mean_fresnel_reflectance; row 0, sigma 0,
//      is the exact reflectance, the paper's table);
//   g: the water-to-air transmittance of underwater light at the matching
//      angle theta, sin(theta) = sin(alpha) / n (Snell), 1 - R by reciprocity.
#include "lib/optics.glsl"
layout(local_size_x = 64) in;
layout(set = 0, binding = 0, rgba32f) uniform writeonly image2D table;
layout(push_constant) uniform Params { vec4 params; } p;  // x: ior, y: sigma_max

void main() {
    ivec2 size = imageSize(table);
    ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
    if (texel.x >= size.x || texel.y >= size.y) return;
    float ior = p.params.x;
    float cos_alpha = float(texel.x) / float(size.x - 1);
    float sigma = size.y > 1 ? float(texel.y) / float(size.y - 1) * p.params.y : 0.0;
    float reflectance = mean_fresnel_reflectance(cos_alpha, sigma, 1.0, ior);
    // Stokes reciprocity: the water side reflects at theta what the air side
    // reflects at alpha. Computed from the air side, since near grazing theta
    // lies within f32 rounding of the critical angle (crates/scene/src/optics.rs).
    float transmittance = 1.0 - reflectance;
    imageStore(table, texel, vec4(reflectance, transmittance, 0.0, 1.0));
}
