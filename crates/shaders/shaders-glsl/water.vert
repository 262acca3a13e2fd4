#version 450
// The water surface: a projected grid (Johanson 2004) on the flat plane at
// the rest height, the waves in the normal map; and, for displaced water,
// each vertex moved with the waves (lib/waves.glsl). Section 4: "evaluate
// the eye vector within the vertex shader".
//
// Each vertex (u, v) is a point on the screen, u across it and v from the
// water's first row up to its last (frame.water_grid.xy: the screen edge
// below, and the horizon or the edge above), moved to where its eye ray
// meets the water. The grid covers exactly the water the view shows, to
// the horizon, from any camera. Points are homogeneous, (P W, W): the last
// row lies on the horizon, at infinity (W = 0), and every varying below is
// P's multiplied by W, which perspective-correct interpolation keeps
// exact; the fragment shader divides by the interpolated W where it needs
// P itself.
#include "lib/frame.glsl"
#include "lib/waves.glsl"

layout(location = 0) in vec2 grid_position;  // (u, v) in [0, 1]^2

layout(location = 0) out vec4 out_eye_vector;        // (P - C) W, W (P is eye-relative)
layout(location = 1) out vec3 out_wave_uv;           // (normal-map coordinate) W, W: a projective coordinate
layout(location = 2) out vec4 out_reflection_clip;   // Pr V M P W (= Pr V P W on the plane, where M P = P)
layout(location = 3) out vec4 out_view_clip;         // Pm V P W

// Where the displaced water point at rest at P (eye-relative, on the plane)
// is. Each wave is faded out where the grid's vertices are too far apart to
// follow it: the spacing of neighbouring vertices at P is the grid's angle
// per quad times |P| across the view, and times |P|^2 / height along it,
// where the grid's rows stretch towards the horizon. A wave is whole up to a
// spacing of an eighth of its wavelength and gone at a quarter (a quarter
// wavelength is already a crude polyline); the normal map keeps every wave.
// The reference traces the unfaded surface, so the fade is measured.
//
// The six waves are summed in straight code, each slot's (an unused slot
// is all zeros and adds nothing): Mesa 22.3's llvmpipe leaked host memory
// on every frame drawn with a vertex shader that looped over them, whether
// or not the loop ran (tests/soak.rs: 0.3 MiB a frame).
vec3 displaced_by(vec4 wave, vec2 position, float spacing) {
    float wavelength = 6.28318531 / max(length(wave.xy), 1e-6);
    float kept = clamp(2.0 - 8.0 * spacing / wavelength, 0.0, 1.0);
    return kept * wl_gerstner(wave, frame.displacement.x, position, frame.time);
}

vec3 displaced(vec3 p) {
    float reach = length(p);
    float spacing = frame.displacement.z * reach * max(1.0, reach / max(-water_height(), 1e-6));
    vec2 position = frame.water_grid.zw / frame.wave_params.x + p.xz;
    return p + displaced_by(frame.waves[0], position, spacing) + displaced_by(frame.waves[1], position, spacing)
             + displaced_by(frame.waves[2], position, spacing) + displaced_by(frame.waves[3], position, spacing)
             + displaced_by(frame.waves[4], position, spacing) + displaced_by(frame.waves[5], position, spacing);
}

void main() {
    vec2 ndc = vec2((2.0 * grid_position.x - 1.0) * (1.0 + frame.wave_params.w),
                    mix(frame.water_grid.x, frame.water_grid.y, grid_position.y));
    // The eye ray through that point of the screen (reverse Z: the near plane is at z = 1).
    vec4 near = frame.inverse_view_proj * vec4(ndc, 1.0, 1.0);
    vec3 ray = near.xyz / near.w;
    // P = ray h / ray.y. As a homogeneous point (P W, W) with W = ray.y / h
    // for a unit ray: (ray, -ray.y / |h|), whose clip w is the ray's
    // forward component, about 1 for any camera height (clip_to_uv's
    // threshold on w is absolute). W is held at 0 for the horizon's row (a
    // ray that does not fall meets the water at infinity), and Y = h W, so
    // that every point is on the plane.
    ray = normalize(ray);
    float w = max(-ray.y, 0.0) / -water_height();
    vec4 surface_point = vec4(ray.x, -max(-ray.y, 0.0), ray.z, w);
    // The normal map is indexed by the rest position, displaced or not.
    out_wave_uv = vec3(frame.water_grid.zw * w + surface_point.xz * frame.wave_params.x, w);
    // M P = P on the plane. Displaced, P leaves it: the lookups start from
    // the reflection map's coordinate of M P, the mirror image of P in the
    // rest plane, where the map shows P's surroundings. The horizon's row
    // stays at infinity, where no wave reaches.
    vec4 mirrored = surface_point;
    if (water_crest() > 0.0 && w > 0.0) {
        surface_point = vec4(displaced(surface_point.xyz / w) * w, w);
        mirrored = vec4(surface_point.x, 2.0 * water_height() * w - surface_point.y, surface_point.z, w);
    }
    out_eye_vector = surface_point;
    out_reflection_clip = frame.reflection_view_proj * mirrored;
    out_view_clip = frame.view_proj * surface_point;
    gl_Position = out_view_clip;
}
