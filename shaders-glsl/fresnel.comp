#version 450
// The Fresnel lookup table, built once: texel i holds, for cos(alpha) = i/(N-1),
//   r: the air-to-water reflectance at the eye's incidence angle alpha;
//   g: the water-to-air transmittance of underwater light at the matching
//      angle theta, sin(theta) = sin(alpha) / n (Snell), 1 - R by reciprocity.
#include "lib/optics.glsl"
layout(local_size_x = 64) in;
layout(set = 0, binding = 0, rgba32f) uniform writeonly image2D table;
layout(push_constant) uniform Params { vec4 params; } p;  // x: ior

void main() {
    int size = imageSize(table).x;
    int i = int(gl_GlobalInvocationID.x);
    if (i >= size) return;
    float ior = p.params.x;
    float cos_alpha = float(i) / float(size - 1);
    float reflectance = fresnel_reflectance(cos_alpha, 1.0, ior);
    // Stokes reciprocity: the water side reflects at theta what the air side
    // reflects at alpha. Computed from the air side, since near grazing theta
    // lies within f32 rounding of the critical angle (src/optics.rs).
    float transmittance = 1.0 - reflectance;
    imageStore(table, ivec2(i, 0), vec4(reflectance, transmittance, 0.0, 1.0));
}
