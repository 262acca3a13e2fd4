#version 450
// The Fresnel lookup table, built once: texel i holds, for cos(alpha) = i/(N-1),
//   r: the air-to-water reflectance at the eye's incidence angle alpha;
//   g: the water-to-air transmittance of underwater light at the matching
//      angle theta, sin(theta) = sin(alpha) / n (Snell).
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
    float sin_alpha = sqrt(max(1.0 - cos_alpha * cos_alpha, 0.0));
    float sin_theta = sin_alpha / ior;
    float cos_theta = sqrt(max(1.0 - sin_theta * sin_theta, 0.0));
    float reflectance = fresnel_reflectance(cos_alpha, 1.0, ior);
    float transmittance = 1.0 - fresnel_reflectance(cos_theta, ior, 1.0);
    imageStore(table, ivec2(i, 0), vec4(reflectance, transmittance, 0.0, 1.0));
}
