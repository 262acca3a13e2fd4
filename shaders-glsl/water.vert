#version 450
// The water surface, a flat grid at the rest height (the waves live in the
// normal map). Section 4: "evaluate the eye vector within the vertex shader".
#include "lib/frame.glsl"

layout(location = 0) in vec2 grid_position;  // x, z relative to the water's centre

layout(location = 0) out vec3 out_eye_vector;        // P - C (P is eye-relative)
layout(location = 1) out vec2 out_wave_uv;           // normal-map coordinate
layout(location = 2) out vec4 out_reflection_clip;   // Pr V M P = Pr V P, since M P = P
layout(location = 3) out vec4 out_view_clip;         // Pm V P

void main() {
    vec3 surface_point = vec3(frame.water_grid.x + grid_position.x, water_height(), frame.water_grid.y + grid_position.y);
    out_eye_vector = surface_point;
    out_wave_uv = frame.water_grid.zw + grid_position * frame.wave_params.x;
    out_reflection_clip = frame.reflection_view_proj * vec4(surface_point, 1.0);
    out_view_clip = frame.view_proj * vec4(surface_point, 1.0);
    gl_Position = out_view_clip;
}
