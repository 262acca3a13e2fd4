#version 450
#extension GL_EXT_control_flow_attributes : require
// A water fragment shader built on waterline_lookup.glsl alone: DBS for the
// reflection, the distance-based refraction, Schlick's Fresnel. Everything
// the include needs is declared here; docs/ADOPTING.md says what each map
// must hold. waterline's build compiles this file against the include and
// nothing else (build.rs), so it cannot fall out of date.

// Optional: the include's fixed-count loops unroll (needs the extension above).
#define WL_UNROLL [[unroll]]
#include "waterline_lookup.glsl"

// The maps, rendered by the engine this frame.
layout(set = 0, binding = 0) uniform sampler2D reflection_map;       // rgb: the mirrored scene, filtered
layout(set = 0, binding = 1) uniform sampler2D reflection_distance;  // the same image, NEAREST: a = d
layout(set = 0, binding = 2) uniform sampler2D refraction_map;       // rgb: the scene under the water, filtered
layout(set = 0, binding = 3) uniform sampler2D refraction_path;      // the same image, NEAREST: a = s
layout(set = 0, binding = 4) uniform sampler2D normal_map;           // xyz: the wave normal N', unit, y up

layout(set = 0, binding = 5, std140) uniform Water {
    mat4 view_proj;             // the main view, eye-relative
    mat4 reflection_view_proj;  // the widened reflection view, for mirrored eye-relative points
    vec4 deep_colour;           // rgb: the colour of deep water, a: its density (1/m)
    float inverse_ior;          // 1 / 1.33
} water;

// From an ordinary water mesh: each varying is P's own (weight 1).
layout(location = 0) in vec3 in_eye_vector;       // P - C, metres
layout(location = 1) in vec2 in_wave_uv;          // where P reads the normal map
layout(location = 2) in vec4 in_reflection_clip;  // water.reflection_view_proj * vec4(P - C, 1)
layout(location = 3) in vec4 in_view_clip;        // water.view_proj * vec4(P - C, 1)
layout(location = 0) out vec4 out_colour;

void main() {
    const float weight = 1.0;
    vec3 eye_dir = normalize(in_eye_vector);
    vec3 wave_normal = normalize(texture(normal_map, in_wave_uv).xyz);
    vec3 reflect_dir = reflect(eye_dir, wave_normal);

    // DBS: AP = P + d R', d read unfiltered at P's own coordinate.
    float d = wl_mirror_distance(reflection_distance, in_reflection_clip);
    vec2 reflection_uv = wl_reflection_dbs(water.reflection_view_proj, in_reflection_clip, weight, reflect_dir, d);
    vec3 reflection = texture(reflection_map, reflection_uv).rgb;

    vec2 refraction_uv = wl_refraction(refraction_path, water.view_proj, in_view_clip, weight, eye_dir, wave_normal,
                                       water.inverse_ior);
    vec4 refraction = texture(refraction_map, refraction_uv);
    vec3 underwater = mix(water.deep_colour.rgb, refraction.rgb, exp(-water.deep_colour.a * refraction.a));

    float cos_alpha = clamp(dot(-eye_dir, wave_normal), 0.0, 1.0);
    float fresnel = 0.02 + 0.98 * pow(1.0 - cos_alpha, 5.0);
    out_colour = vec4(mix(underwater, reflection, fresnel), 1.0);
}
