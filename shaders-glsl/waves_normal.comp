#version 450
// The normal map from the height map: central differences with wrap-around,
// N' = normalize(-dh/dx, 1, -dh/dz); and level 0 of the slope moments
// (dh/dx, dh/dz, (dh/dx)^2, (dh/dz)^2), which the host mipmaps for the
// filtered waves (lib/waterline_lookup.glsl, wl_mean_slope_normal).
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, r32f) uniform readonly image2D height_map;
layout(set = 0, binding = 1, rgba16f) uniform writeonly image2D normal_map;
layout(set = 0, binding = 2, rgba16f) uniform writeonly image2D slope_moments;

layout(push_constant) uniform Params {
    vec4 params;  // x: texel size in metres
} p;

float height_at(ivec2 texel, ivec2 size) { return imageLoad(height_map, (texel + size) % size).r; }

void main() {
    ivec2 size = imageSize(height_map);
    ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
    if (texel.x >= size.x || texel.y >= size.y) return;
    float dx = (height_at(texel + ivec2(1, 0), size) - height_at(texel - ivec2(1, 0), size)) / (2.0 * p.params.x);
    float dz = (height_at(texel + ivec2(0, 1), size) - height_at(texel - ivec2(0, 1), size)) / (2.0 * p.params.x);
    vec3 n = normalize(vec3(-dx, 1.0, -dz));
    imageStore(normal_map, texel, vec4(n, height_at(texel, size)));
    imageStore(slope_moments, texel, vec4(dx, dz, dx * dx, dz * dz));
}
