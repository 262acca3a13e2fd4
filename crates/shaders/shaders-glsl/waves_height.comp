#version 450
// The height map, animated in real time: a sum of waves over one tile,
// each a Gerstner wave (lib/waves.glsl; choppiness 0, the paper's water,
// is a sum of sines). Each texel holds where the water point at rest there
// is: (dx, height, dz), its horizontal displacement and its height. The
// host snaps the wave vectors to the tile's lattice so the map repeats
// seamlessly.
#include "lib/waves.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, rgba32f) uniform writeonly image2D height_map;

layout(push_constant) uniform Waves {
    vec4 waves[6];
    vec4 params;  // x: tile size (m), y: time (s), z: wave count, w: choppiness
} waves;

void main() {
    ivec2 size = imageSize(height_map);
    ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
    if (texel.x >= size.x || texel.y >= size.y) return;
    vec2 position = vec2(texel) / vec2(size) * waves.params.x;
    vec3 surface = vec3(0.0);
    int count = int(waves.params.z);
    for (int i = 0; i < count; ++i) {
        surface += wl_gerstner(waves.waves[i], waves.params.w, position, waves.params.y);
    }
    imageStore(height_map, texel, vec4(surface, 0.0));
}
