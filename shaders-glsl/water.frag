#version 450
// The water surface, per pixel (paper section 4, "render the water surface").
// One of METHOD_TYPICAL, METHOD_DBS, METHOD_DBP picks where the reflection is
// looked up. These variants stay within what shader model 2 allowed: no loops,
// no branches, six texture reads at most two dependent levels deep.
// ANALYSIS: instead of a colour, write what the lookup used
// (uv.x, uv.y, the distance found at uv, d at the unperturbed coordinate).
#include "lib/frame.glsl"
#include "lib/optics.glsl"

layout(set = 1, binding = 0) uniform sampler2D reflection_map;  // rgb: mirrored scene, a: d
layout(set = 1, binding = 1) uniform sampler2D refraction_map;  // rgb: underwater scene, a: s
layout(set = 1, binding = 2) uniform sampler2D normal_map;      // xyz: wave normal N', w: height
layout(set = 1, binding = 3) uniform sampler2D fresnel_table;   // r: air-to-water R, g: water-to-air T
// The same two maps with nearest filtering, for reading a distance: between
// an object and the sky behind it a filtered distance would be neither.
layout(set = 1, binding = 4) uniform sampler2D reflection_distance;
layout(set = 1, binding = 5) uniform sampler2D refraction_path;

layout(location = 0) in vec3 in_eye_vector;
layout(location = 1) in vec2 in_wave_uv;
layout(location = 2) in vec4 in_reflection_clip;
layout(location = 3) in vec4 in_view_clip;
layout(location = 0) out vec4 out_colour;

const float FRESNEL_TABLE_SIZE = 256.0;

void main() {
    vec3 surface_point = in_eye_vector;
    vec3 eye_dir = normalize(in_eye_vector);
    vec3 wave_normal = normalize(texture(normal_map, in_wave_uv).xyz);
    vec3 mirror_dir = mirror_direction(eye_dir);         // R = reflect(E, N)
    vec3 reflect_dir = reflect(eye_dir, wave_normal);     // R' = reflect(E, N')

    // The perturbed reflection lookup.
    vec2 uv0 = clip_to_uv(in_reflection_clip);
    float mirror_distance = texture(reflection_distance, uv0).a;  // d, from the alpha channel
#if defined(METHOD_TYPICAL)
    vec2 reflection_uv = typical_uv(uv0, wave_normal, frame.typical.xy);
#else
#if defined(METHOD_DBS)
    vec3 approx_point = dbs_approx_point(surface_point, reflect_dir, mirror_distance);
#elif defined(METHOD_DBP)
    vec3 approx_point = dbp_approx_point(surface_point, mirror_dir, reflect_dir, mirror_distance, sky_distance());
#endif
    // uv(AP) = Pr V M AP = Pr V P + |AP - P| Pr V M R': the clip position of P
    // comes interpolated from the vertex shader; only a direction is
    // projected per pixel.
    vec3 offset = mirror_direction(approx_point - surface_point);
    vec2 reflection_uv = clip_to_uv(in_reflection_clip + frame.reflection_view_proj * vec4(offset, 0.0));
#endif
    vec4 reflection = texture(reflection_map, reflection_uv);

#if defined(ANALYSIS)
    out_colour = vec4(reflection_uv, reflection.a, mirror_distance);
#else
    // The refraction lookup: the underwater point along the straight eye ray
    // at path length s, moved by how much the wave turns the refracted ray
    // (the distance-based idea applied to s; it vanishes on flat water).
    vec2 refraction_uv0 = clip_to_uv(in_view_clip);
    float path0 = texture(refraction_path, refraction_uv0).a;
    vec3 bend = refract(eye_dir, wave_normal, frame.wave_params.z) - refract(eye_dir, vec3(0.0, 1.0, 0.0), frame.wave_params.z);
    vec4 refraction = texture(refraction_map, clip_to_uv(in_view_clip + frame.view_proj * vec4(path0 * bend, 0.0)));

    // Both Fresnel terms with one read, at the eye's incidence angle.
    float cos_alpha = clamp(dot(-eye_dir, wave_normal), 0.0, 1.0);
    vec2 fresnel = texture(fresnel_table, vec2((cos_alpha * (FRESNEL_TABLE_SIZE - 1.0) + 0.5) / FRESNEL_TABLE_SIZE, 0.5)).rg;

    // Exponential attenuation of the refracted light (the fog equation).
    float transmitted = exp(-frame.water_colour.a * refraction.a);
    vec3 underwater = mix(frame.water_colour.rgb, refraction.rgb, transmitted);

    out_colour = vec4(fresnel.r * reflection.rgb + fresnel.g * underwater, 1.0);
#endif
}
