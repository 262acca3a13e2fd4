// The per-frame uniforms every pass shares (host side: `FrameUniforms` in
// src/passes/frame.rs; a test checks the two layouts agree).
// All positions are eye-relative: world space translated so the camera sits
// at the origin, which keeps precision when the scene is far from the origin.
layout(set = 0, binding = 0, std140) uniform Frame {
    mat4 view_proj;                    // Pm * V
    mat4 reflection_view_proj;         // Pr * V, the widened reflection projection
    mat4 inverse_view_proj;
    mat4 inverse_reflection_view_proj;
    vec4 water;          // x: water height h - C.y, y: d_sky, z: time (s), w: global distance (METHOD_GLOBAL)
    vec4 water_colour;   // rgb: deep-water colour, a: density (attenuation per metre)
    vec4 water_grid;     // xy: water centre (x, z) relative to the eye, zw: its wave-map coordinate
    vec4 wave_params;    // x: 1 / tile size, y: ior, z: 1 / ior, w: unused
    vec4 typical;        // xy: the typical method's constant k in reflection-map uv per axis
    vec4 sun_direction;  // xyz: towards the sun
    vec4 sun_colour;
    vec4 ambient;
    vec4 sky_zenith;
    vec4 sky_horizon;
} frame;

float water_height() { return frame.water.x; }
float sky_distance() { return frame.water.y; }
