// The per-frame uniforms every pass shares (host side: `FrameUniforms` in
// crates/waterline/src/passes/frame.rs; a test checks the two layouts agree). Everything in
// it is of one frame: its camera, time, object placement and lookup.
// All positions are eye-relative: world space translated so the camera sits
// at the origin, which keeps precision when the scene is far from the origin.
layout(set = 0, binding = 0, std140) uniform Frame {
    mat4 view_proj;                    // Pm * V
    mat4 reflection_view_proj;         // Pr * V, the widened reflection projection
    mat4 inverse_view_proj;
    mat4 inverse_reflection_view_proj;
    vec4 water_colour;   // rgb: deep-water colour, a: density (attenuation per metre)
    vec4 water_grid;     // xy: screen y (NDC) of the projected grid's first and last rows, zw: wave-map coordinate under the eye
    vec4 wave_params;    // x: 1 / tile size, y: ior, z: 1 / ior, w: how far the grid reaches past the screen's sides (NDC x past 1)
    vec4 sun_direction;  // xyz: towards the sun, w: the glint's unresolved slope variance per axis
    vec4 sun_colour;     // rgb: the sun's colour, w: 1 when the frame draws the glint (glint.frag)
    vec4 ambient;
    vec4 sky_zenith;
    vec4 sky_horizon;
    // The march's boxes (METHOD_MARCH, lib/reflected_bounds.glsl). Those
    // around where the scene places its objects are fixed for a renderer's
    // life, given relative to a scene origin O: eye_from_origin.xyz is C - O.
    // Those around the objects this frame moves elsewhere are here,
    // eye-relative: moved_box[n] = (min x, min z, max x, max z), rising
    // from the water to moved_top[n].
    vec4 eye_from_origin;
    vec4 moved_box[4];
    vec4 moved_top;
    // The waves as the height map takes them, (kx, kz, amplitude, angular
    // frequency), for the displaced mesh (lib/waves.glsl), and
    // displacement: x choppiness, y the wave count, z the projected grid's
    // widest angle per quad (radians), w the crest (0: flat water).
    vec4 waves[6];
    vec4 displacement;
    float water_height;    // h - C.y
    float sky_distance;    // d_sky
    float time;            // seconds
    float global_distance; // METHOD_GLOBAL's one distance, the adaptive method's probe scale
    vec2 typical_k;        // the typical method's constant k in reflection-map uv per axis
} frame;

float water_height() { return frame.water_height; }
// How far the displaced surface rises above (and falls below) the rest
// height; 0 for the paper's flat water.
float water_crest() { return frame.displacement.w; }
float sky_distance() { return frame.sky_distance; }
