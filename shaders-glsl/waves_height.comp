#version 450
// The height map, animated in real time: a sum of sines over one tile.
// Each wave is (kx, kz, amplitude, angular frequency); the host snaps the
// wave vectors to the tile's lattice so the map repeats seamlessly.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, r32f) uniform writeonly image2D height_map;

layout(push_constant) uniform Waves {
    vec4 waves[6];
    vec4 params;  // x: tile size (m), y: time (s), z: wave count
} waves;

void main() {
    ivec2 size = imageSize(height_map);
    ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
    if (texel.x >= size.x || texel.y >= size.y) return;
    vec2 position = vec2(texel) / vec2(size) * waves.params.x;
    float height = 0.0;
    int count = int(waves.params.z);
    for (int i = 0; i < count; ++i) {
        vec4 w = waves.waves[i];
        height += w.z * sin(dot(w.xy, position) - w.w * waves.params.y);
    }
    imageStore(height_map, texel, vec4(height));
}
