// The waves' shape, once in GLSL (crates/scene/src/optics.rs `gerstner` is its copy;
// tests/optics_gpu.rs holds the two to each other). The height map
// (waves_height.comp) and the displaced water mesh (water.vert) both
// evaluate it, so the normal map and the surface drawn are one surface.
//
// One Gerstner wave (Tessendorf 2001, "Simulating Ocean Water"): the water
// point at rest at `position` (metres, the scene's xz) moves to
//   position + choppiness * a * k/|k| * cos(theta),  height a * sin(theta),
// with theta = k.position - w t. Choppiness 0 is the sum of sines the paper
// animates; towards 1 the points crowd under the crests, which sharpen,
// and the troughs flatten. A sum of such waves folds over itself where
// choppiness * sum(a |k|) reaches 1: the scene check refuses that.
//
// wave: (kx, kz, amplitude a, angular frequency w). Returns (dx, height, dz).
vec3 wl_gerstner(vec4 wave, float choppiness, vec2 position, float time) {
    float theta = dot(wave.xy, position) - wave.w * time;
    float k = length(wave.xy);
    vec2 along = k > 0.0 ? wave.xy / k : vec2(0.0);
    float c = cos(theta);
    return vec3(along.x * (choppiness * wave.z * c), wave.z * sin(theta), along.y * (choppiness * wave.z * c));
}
