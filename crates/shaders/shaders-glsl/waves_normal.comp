#version 450
// The normal map from the height map, by central differences with
// wrap-around. The surface is S(x0) = x0 + (dx, height, dz)(x0) over the
// rest positions x0, and its normal the cross product of the two tangents
// dS/dz0 x dS/dx0, which for still displacement (dx = dz = 0) is exactly
// (-dh/dx, 1, -dh/dz). The map is indexed by the rest position, as the
// water mesh's wave coordinate is. Also level 0 of the slope moments
// (s_x, s_z, s_x^2, s_z^2), the slopes being the surface's over the
// scene's xz (-N.x / N.y, -N.z / N.y), which the host mipmaps for the
// filtered waves (lib/waterline_lookup.glsl, wl_mean_slope_normal).
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, rgba32f) uniform readonly image2D height_map;
layout(set = 0, binding = 1, rgba16f) uniform writeonly image2D normal_map;
layout(set = 0, binding = 2, rgba16f) uniform writeonly image2D slope_moments;

layout(push_constant) uniform Params {
    vec4 params;  // x: texel size in metres
} p;

vec3 surface_at(ivec2 texel, ivec2 size) { return imageLoad(height_map, (texel + size) % size).xyz; }

void main() {
    ivec2 size = imageSize(height_map);
    ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
    if (texel.x >= size.x || texel.y >= size.y) return;
    vec3 along_x = (surface_at(texel + ivec2(1, 0), size) - surface_at(texel - ivec2(1, 0), size)) / (2.0 * p.params.x);
    vec3 along_z = (surface_at(texel + ivec2(0, 1), size) - surface_at(texel - ivec2(0, 1), size)) / (2.0 * p.params.x);
    vec3 tangent_x = vec3(1.0 + along_x.x, along_x.y, along_x.z);
    vec3 tangent_z = vec3(along_z.x, along_z.y, 1.0 + along_z.z);
    vec3 up = cross(tangent_z, tangent_x);
    vec2 slope = -up.xz / up.y;
    imageStore(normal_map, texel, vec4(normalize(up), surface_at(texel, size).y));
    imageStore(slope_moments, texel, vec4(slope, slope * slope));
}
