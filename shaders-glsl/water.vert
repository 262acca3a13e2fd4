#version 450
// The water surface: a projected grid (Johanson 2004) on the flat plane at
// the rest height (the waves live in the normal map). Section 4: "evaluate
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

layout(location = 0) in vec2 grid_position;  // (u, v) in [0, 1]^2

layout(location = 0) out vec4 out_eye_vector;        // (P - C) W, W (P is eye-relative)
layout(location = 1) out vec3 out_wave_uv;           // (normal-map coordinate) W, W: a projective coordinate
layout(location = 2) out vec4 out_reflection_clip;   // Pr V M P W = Pr V P W, since M P = P
layout(location = 3) out vec4 out_view_clip;         // Pm V P W

void main() {
    vec2 ndc = vec2(2.0 * grid_position.x - 1.0, mix(frame.water_grid.x, frame.water_grid.y, grid_position.y));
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
    out_eye_vector = surface_point;
    out_wave_uv = vec3(frame.water_grid.zw * w + surface_point.xz * frame.wave_params.x, w);
    out_reflection_clip = frame.reflection_view_proj * surface_point;
    out_view_clip = frame.view_proj * surface_point;
    gl_Position = out_view_clip;
}
