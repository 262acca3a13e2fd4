#version 450
// The sun's glint (lib/waterline_lookup.glsl's wl_sun_glint, after Cox and
// Munk), added over the shaded water: the projected grid drawn a second
// time, with the water's vertex shader, additive blending and the depth the
// water left (biased a little towards the eye, so that it passes there). A draw of its own, so that the paper's water
// shaders keep their ps_2_0 budget; its time is the water pass's.
// The sun is not hidden where an object stands between the water and it
// (the reference hides it, with a shadow ray). DBS's lookup along the sun's
// direction in the reflection map was tried and dropped: it reads at the
// distance of what P reflects to the eye, not where the sun's ray meets
// anything, so it missed the low sun's long shadows and hid the sun behind
// walls it rose above: it helped harbor-sunset a little and made
// marina-sunset much worse (docs/measurements-2026-12-17.md, "The decision
// on shadows").
// The slopes' lobe is the unresolved ripples' (frame.sun_direction.w, from
// the scene's wind) around the mean slope the water shader reads: the
// normal map's bilinear normal, or (WAVES_MEAN, WAVES_LEAN) the slope
// moments' mean over the footprint; WAVES_LEAN adds the footprint's own
// variance, so that far water's glint widens as its waves blur.
#include "lib/frame.glsl"
#include "lib/waterline_lookup.glsl"
#include "lib/fresnel_table.glsl"

// The water pass's set 1 (src/water_bindings.rs, defined by build.rs).
layout(set = 1, binding = WATER_BINDING_NORMAL_MAP) uniform sampler2D normal_map;     // xyz: wave normal N'
layout(set = 1, binding = WATER_BINDING_FRESNEL_TABLE) uniform sampler2D fresnel_table;  // r: air-to-water R
#if defined(WAVES_MEAN) || defined(WAVES_LEAN)
layout(set = 1, binding = WATER_BINDING_SLOPE_MOMENTS) uniform sampler2D slope_moments;  // (dh/dx, dh/dz, (dh/dx)^2, (dh/dz)^2)
#endif

layout(location = 0) in vec4 in_eye_vector;  // (P - C) W, W
layout(location = 1) in vec3 in_wave_uv;     // (normal-map coordinate) W, W
layout(location = 0) out vec4 out_colour;


void main() {
    vec3 to_eye = -normalize(in_eye_vector.xyz);
#if defined(WAVES_MEAN) || defined(WAVES_LEAN)
    vec4 moments = textureProj(slope_moments, in_wave_uv);
    vec2 mean_slope = moments.xy;
#else
    vec3 normal = normalize(textureProj(normal_map, in_wave_uv).xyz);
    vec2 mean_slope = -normal.xz / max(normal.y, 1e-4);
#endif
    vec2 variance = vec2(frame.sun_direction.w);
#if defined(WAVES_LEAN)
    variance += wl_slope_variance(moments);
#endif
    vec3 to_sun = frame.sun_direction.xyz;
    float cos_h = clamp(dot(to_eye, wl_glint_half_vector(to_eye, to_sun)), 0.0, 1.0);
    // The still mirror's row of the Fresnel table, at V.H: each facet is a mirror.
    float fresnel = texture(fresnel_table, fresnel_table_uv(cos_h, 0.0)).r;
    // The sun's irradiance is pi times its colour: the objects are lit as
    // albedo (ambient + colour N.L) (scene.frag), a Lambertian albedo / pi
    // under an irradiance of pi colour.
    float glint = wl_sun_glint(to_eye, to_sun, mean_slope, variance);
    out_colour = vec4(3.14159265 * frame.sun_colour.rgb * (fresnel * glint), 0.0);
}
