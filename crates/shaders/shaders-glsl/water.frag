#version 450
#extension GL_EXT_control_flow_attributes : require
// The water surface, per pixel (paper section 4, "render the water surface").
// One METHOD_* macro picks where the reflection is looked up. The paper's
// three (METHOD_TYPICAL, METHOD_DBS, METHOD_DBP) stay within what shader
// model 2 allowed: no loops, no branches, six texture reads at most two
// dependent levels deep. The refined lookups (METHOD_DBS_ITERATIVE with
// ITERATIONS, METHOD_SECANT with LINEAR_STEPS and REFINE_STEPS,
// METHOD_ADAPTIVE with those and ADAPTIVE_THRESHOLD, METHOD_MARCH with
// the MARCH_* constants) loop and need shader model 3; METHOD_DIRECTION,
// METHOD_GLOBAL, METHOD_TYPICAL_FADE (with FADE_DEPTH) and METHOD_TYPICAL_EYE
// are the lookups of public engines (distance at infinity; one distance for
// the scene; typical faded where the water is shallow; typical scaled by the
// eye's distance, as three.js's Water). METHOD_SSR and METHOD_SSR_DBS
// (with SSR_STRIDE_PX, SSR_MAX_STEPS and SSR_THICKNESS) march R' through the
// main view's opaque depth (lib/ssr.glsl, McGuire and Mara 2014), drawn
// after the objects and the sky, which they sample; where the march has no
// answer, SSR takes the sky along R' and SSR_DBS the DBS lookup.
// Every lookup, the refraction's too, is a function of the portable
// include lib/waterline_lookup.glsl (docs/ADOPTING.md), called here with
// the frame's maps and matrices.
// ANALYSIS: instead of a colour, write what the lookup used
// (uv.x, uv.y, the distance found at uv, d at the unperturbed coordinate);
// with ANALYSIS_REFRACTION too, what the refraction lookup used (uv.x, uv.y
// in the refraction map, the path length attenuated over, s at P).
// The screen-space methods write (uv, t, +1) where the march hit: uv the hit
// texel's centre in the main view, t the distance along R' from P to the
// ray there, in metres; and (uv, distance, -1) where it did not: uv and the
// distance of the fallback, in the reflection map (SSR_DBS: DBS's uv and
// the distance found there; SSR: where R''s direction shows, and d_sky).
#include "lib/frame.glsl"
// The include's loops of a fixed count (the iterative DBS) unroll.
#define WL_UNROLL [[unroll]]
#include "lib/waterline_lookup.glsl"

// Set 1's binding numbers are WaterBinding's (src/water_bindings.rs), which
// build.rs defines as WATER_BINDING_* for every shader.
layout(set = 1, binding = WATER_BINDING_REFLECTION_MAP) uniform sampler2D reflection_map;  // rgb: mirrored scene, a: d
layout(set = 1, binding = WATER_BINDING_REFRACTION_MAP) uniform sampler2D refraction_map;  // rgb: underwater scene, a: s
layout(set = 1, binding = WATER_BINDING_NORMAL_MAP) uniform sampler2D normal_map;      // xyz: wave normal N', w: height
layout(set = 1, binding = WATER_BINDING_FRESNEL_TABLE) uniform sampler2D fresnel_table;   // r: air-to-water R, g: water-to-air T
// The same two maps with nearest filtering, for reading a distance: between
// an object and the sky behind it a filtered distance would be neither.
layout(set = 1, binding = WATER_BINDING_REFLECTION_DISTANCE) uniform sampler2D reflection_distance;
layout(set = 1, binding = WATER_BINDING_REFRACTION_PATH) uniform sampler2D refraction_path;

// The filtered waves (WAVES_MEAN, WAVES_LEAN: the wave filter table in
// crates/shaders/src/method_table.rs): the slope moments' mip chain, read trilinearly over
// the pixel's footprint; and for WAVES_LEAN the reflection map's colour
// with a mip chain, read as the slope lobe blurs it.
#if defined(WAVES_MEAN) || defined(WAVES_LEAN)
#define FILTERED_WAVES 1
layout(set = 1, binding = WATER_BINDING_SLOPE_MOMENTS) uniform sampler2D slope_moments;  // (dh/dx, dh/dz, (dh/dx)^2, (dh/dz)^2)
#endif
#if defined(WAVES_ANISOTROPIC)
// The same through an anisotropic sampler.
layout(set = 1, binding = WATER_BINDING_REFLECTION_MIPS_ANISOTROPIC) uniform sampler2D reflection_mips;  // rgb: the reflection map's, mipmapped
#elif defined(WAVES_LEAN)
layout(set = 1, binding = WATER_BINDING_REFLECTION_MIPS) uniform sampler2D reflection_mips;  // rgb: the reflection map's, mipmapped
#endif

// Each varying is P's times W, the homogeneous weight of the projected
// grid's points (water.vert): in_eye_vector.w. Directions and projective
// coordinates do not mind the weight; an offset added to a clip position
// is multiplied by it, and P itself is divided by it only where a lookup
// needs P.
layout(location = 0) in vec4 in_eye_vector;     // (P - C) W, W
layout(location = 1) in vec3 in_wave_uv;        // (normal-map coordinate) W, W
layout(location = 2) in vec4 in_reflection_clip;
layout(location = 3) in vec4 in_view_clip;
layout(location = 0) out vec4 out_colour;

#include "lib/fresnel_table.glsl"

#if defined(METHOD_SSR) || defined(METHOD_SSR_DBS)
#define SCREEN_SPACE 1
#include "lib/sky.glsl"
#include "lib/ssr.glsl"
// Copies of the main view's objects and sky and of its depth, made before
// the water is drawn (passes/screen_space.rs).
layout(set = 1, binding = WATER_BINDING_OPAQUE_COLOUR) uniform sampler2D opaque_colour;
layout(set = 1, binding = WATER_BINDING_OPAQUE_DEPTH) uniform sampler2D opaque_depth;
#endif

#if defined(METHOD_MARCH)
#include "lib/reflected_bounds.glsl"

// Whether the pipeline reads the boxes around what a frame moved: the
// renderer makes the march's pipeline twice, without them for frames that
// move nothing and with them for frames that do.
layout(constant_id = 120) const float READ_MOVED_BOXES = 0.0;

// The span of R' over the fixed boxes (specialization constants) and, in
// the variant for frames that move something, the boxes around what moved
// (uniforms; unused ones stand under the water, where no rising ray enters).
vec2 march_span(vec3 surface_point, vec3 dir) {
    vec2 span = reflected_span(surface_point + frame.eye_from_origin.xyz, dir, sky_distance());
    if (READ_MOVED_BOXES > 0.5) {
        vec3 inv = wl_safe_inverse_direction(dir);
#define ADD_MOVED(n) span = wl_add_to_span(span, wl_standing_box_interval(surface_point, inv, frame.moved_box[n], frame.moved_top[n]));
        ADD_MOVED(0) ADD_MOVED(1) ADD_MOVED(2) ADD_MOVED(3)
    }
    return span;
}
#endif

void main() {
#if defined(METHOD_MARCH) || defined(METHOD_SECANT) || defined(METHOD_ADAPTIVE) || defined(SCREEN_SPACE)
    vec3 surface_point = in_eye_vector.xyz / in_eye_vector.w;
#endif
    vec3 eye_dir = normalize(in_eye_vector.xyz);
#if defined(FILTERED_WAVES)
    // The footprint's mean slope (and variance), filtered by the sampler.
    vec4 moments = textureProj(slope_moments, in_wave_uv);
    vec3 wave_normal = wl_mean_slope_normal(moments);
#else
    vec3 wave_normal = normalize(textureProj(normal_map, in_wave_uv).xyz);
#endif
    vec3 reflect_dir = reflect(eye_dir, wave_normal);     // R' = reflect(E, N')

    // The perturbed reflection lookup (lib/waterline_lookup.glsl). The
    // varyings carry the projected grid's weight W: in_eye_vector.w.
    float weight = in_eye_vector.w;
    float mirror_distance = wl_mirror_distance(reflection_distance, in_reflection_clip);  // d, from alpha
#if defined(METHOD_TYPICAL)
    vec2 reflection_uv = wl_reflection_typical(in_reflection_clip, wave_normal, frame.typical_k);
#elif defined(METHOD_TYPICAL_EYE)
    // |P - C| from the weighted eye vector.
    vec2 reflection_uv = wl_reflection_typical_eye(in_reflection_clip, wave_normal, frame.typical_k,
                                                   length(in_eye_vector.xyz) / in_eye_vector.w);
#elif defined(METHOD_TYPICAL_FADE)
    // s0 behind P, the same texel the refraction lookup reads.
    float depth_behind = texture(refraction_path, wl_clip_to_uv(in_view_clip)).a;
    vec2 reflection_uv =
        wl_reflection_typical_fade(in_reflection_clip, wave_normal, frame.typical_k, depth_behind, FADE_DEPTH);
#elif defined(METHOD_DIRECTION)
    vec2 reflection_uv = wl_reflection_direction(frame.reflection_view_proj, reflect_dir);
#elif defined(METHOD_DBS)
    vec2 reflection_uv =
        wl_reflection_dbs(frame.reflection_view_proj, in_reflection_clip, weight, reflect_dir, mirror_distance);
#elif defined(METHOD_GLOBAL)
    // One distance for the whole scene (frame.global_distance).
    vec2 reflection_uv =
        wl_reflection_along(frame.reflection_view_proj, in_reflection_clip, weight, reflect_dir, frame.global_distance);
#elif defined(METHOD_DBP)
    vec2 reflection_uv = wl_reflection_dbp(frame.reflection_view_proj, in_reflection_clip, weight, eye_dir, reflect_dir,
                                           mirror_distance, sky_distance());
#elif defined(METHOD_DBS_ITERATIVE)
    vec2 reflection_uv = wl_reflection_dbs_iterative(reflection_distance, frame.reflection_view_proj,
                                                     in_reflection_clip, weight, reflect_dir, mirror_distance,
                                                     ITERATIONS);
#elif defined(METHOD_MARCH)
    vec2 reflection_uv = wl_reflection_march(
        reflection_distance, frame.reflection_view_proj, in_reflection_clip, weight, surface_point, reflect_dir,
        mirror_distance, water_height(), sky_distance(), march_span(surface_point, reflect_dir), MARCH_STEP_PX,
        MARCH_MAX_ITERATIONS, MARCH_DEPTH_TOLERANCE, MARCH_BRACKET_PX);
#elif defined(METHOD_SECANT)
    vec2 reflection_uv = wl_reflection_secant(
        reflection_distance, frame.reflection_view_proj, in_reflection_clip, weight, surface_point, reflect_dir,
        mirror_distance, water_height(), sky_distance(), LINEAR_STEPS, REFINE_STEPS);
#elif defined(METHOD_ADAPTIVE)
    // The probes scale with the scene's median distance (frame.global_distance).
    vec2 reflection_uv = wl_reflection_adaptive(
        reflection_distance, frame.reflection_view_proj, in_reflection_clip, weight, surface_point, reflect_dir,
        mirror_distance, water_height(), sky_distance(), frame.global_distance, ADAPTIVE_THRESHOLD, LINEAR_STEPS,
        REFINE_STEPS);
#elif defined(SCREEN_SPACE)
    SsrHit ssr = ssr_trace(opaque_depth, frame.view_proj, surface_point, reflect_dir, sky_distance(), SSR_THICKNESS,
                           SSR_STRIDE_PX, SSR_MAX_STEPS);
    // The fallback's coordinate in the reflection map.
#if defined(METHOD_SSR_DBS)
    vec2 reflection_uv =
        wl_reflection_dbs(frame.reflection_view_proj, in_reflection_clip, weight, reflect_dir, mirror_distance);
#else
    vec2 reflection_uv = wl_reflection_direction(frame.reflection_view_proj, reflect_dir);
#endif
#endif
#if defined(SCREEN_SPACE)
    // rgb: what the reflection shows; a: the distance found (t where the march hit).
    vec4 reflection;
    if (ssr.hit) {
        reflection = vec4(texelFetch(opaque_colour, ivec2(ssr.pixel), 0).rgb, ssr.t);
    } else {
#if defined(METHOD_SSR_DBS)
        reflection = texture(reflection_map, reflection_uv);
#else
        reflection = vec4(sky_radiance(reflect_dir, 1.0 - frame.sun_colour.w), sky_distance());
#endif
    }
#elif defined(WAVES_LEAN) && !defined(ANALYSIS)
    // The lookup blurred by the slope lobe as well as by the pixel's
    // footprint (taken from the unperturbed coordinate, which does not jump
    // where the lookup does): at the mip level of the two's variances
    // together, or (WAVES_ANISOTROPIC) along the lobe, which a grazing view
    // stretches, through the anisotropic sampler.
    vec2 uv0 = wl_clip_to_uv(in_reflection_clip);
#if defined(WAVES_ANISOTROPIC)
    vec4 gradients = wl_reflection_gradients(frame.reflection_view_proj, in_reflection_clip, weight, eye_dir,
                                             moments, mirror_distance, dFdx(uv0), dFdy(uv0));
    vec4 reflection = vec4(textureGrad(reflection_mips, reflection_uv, gradients.xy, gradients.zw).rgb, 0.0);
#else
    vec2 map_size = vec2(textureSize(reflection_mips, 0));
    vec2 du = dFdx(uv0) * map_size;
    vec2 dv = dFdy(uv0) * map_size;
    float lod = wl_reflection_lod(frame.reflection_view_proj, in_reflection_clip, weight, eye_dir, moments,
                                  mirror_distance, max(dot(du, du), dot(dv, dv)), map_size);
    vec4 reflection = vec4(textureLod(reflection_mips, reflection_uv, lod).rgb, 0.0);
#endif
#else
    vec4 reflection = texture(reflection_map, reflection_uv);
#endif

#if !defined(ANALYSIS) || defined(ANALYSIS_REFRACTION)
    // The refraction lookup, one REFRACTION_* macro (the refraction table in
    // crates/shaders/src/method_table.rs): where the refraction map is read, and the
    // underwater path length the attenuation uses. REFRACTION_SNELL (the
    // default) and REFRACTION_MARCH follow the true refracted ray T' and
    // attenuate over the path along it. REFRACTION_BEND takes the point
    // along the straight eye ray at path length s, moved by how much the
    // wave turns the refracted ray, uv(P + s (E + T' - T)) with s read at
    // P's own coordinate, and REFRACTION_TYPICAL the paper's constant
    // offset; both attenuate over the straight eye ray's s (filtered) where
    // they land, which at a grazing view is many times the refracted path.
#if defined(REFRACTION_TYPICAL)
    vec2 refraction_uv = wl_refraction_typical(in_view_clip, wave_normal, frame.typical_k);
#elif defined(REFRACTION_BEND)
    vec2 refraction_uv = wl_refraction(refraction_path, frame.view_proj, in_view_clip, weight, eye_dir, wave_normal,
                                       frame.wave_params.z);
#else
    vec3 view_point = in_eye_vector.xyz / in_eye_vector.w;
#if defined(REFRACTION_SNELL)
    vec3 refraction_hit = wl_refraction_snell(refraction_path, frame.view_proj, in_view_clip, weight, view_point,
                                              eye_dir, wave_normal, frame.wave_params.z, SNELL_REREADS);
#else
    vec3 refraction_hit = wl_refraction_march(refraction_path, frame.view_proj, in_view_clip, weight, view_point,
                                              eye_dir, wave_normal, frame.wave_params.z, water_height(),
                                              sky_distance(), REFRACTION_STEPS, REFRACTION_REFINE_STEPS);
#endif
    vec2 refraction_uv = refraction_hit.xy;
#endif
    vec4 refraction = texture(refraction_map, refraction_uv);
#if defined(REFRACTION_TYPICAL) || defined(REFRACTION_BEND)
    float underwater_path = refraction.a;
#else
    float underwater_path = refraction_hit.z;
#endif
#endif

#if defined(ANALYSIS_REFRACTION)
    // The refraction lookup instead: its coordinate, the path length the
    // attenuation uses, and s at P's own coordinate.
    out_colour = vec4(refraction_uv, underwater_path, texture(refraction_path, wl_clip_to_uv(in_view_clip)).a);
#elif defined(ANALYSIS)
    // The distance where the lookup landed, filtered as the colour is: it is
    // d_sky only where every tap the colour blends is sky, that is where the
    // pixel shows pure sky.
#if defined(SCREEN_SPACE)
    vec2 opaque_size = vec2(textureSize(opaque_colour, 0));
    out_colour = ssr.hit ? vec4(ssr.pixel / opaque_size, ssr.t, 1.0) : vec4(reflection_uv, reflection.a, -1.0);
#else
    out_colour = vec4(reflection_uv, reflection.a, mirror_distance);
#endif
#else
    // Both Fresnel terms with one read, at the eye's incidence angle on the
    // mean normal and, for WAVES_LEAN, averaged over the slopes' spread
    // along the eye's direction (the table's rows); row 0 otherwise.
    float cos_alpha = clamp(dot(-eye_dir, wave_normal), 0.0, 1.0);
#if defined(WAVES_LEAN)
    float sigma = sqrt(wl_slope_variance_along(wl_slope_variance(moments), eye_dir));
    float row = min(sigma / FRESNEL_MAX_SIGMA, 1.0) * (FRESNEL_SLOPE_ROWS - 1.0);
#else
    float row = 0.0;
#endif
    vec2 fresnel = texture(fresnel_table, fresnel_table_uv(cos_alpha, row)).rg;

    // Exponential attenuation of the refracted light (the fog equation).
    float transmitted = exp(-frame.water_colour.a * underwater_path);
    vec3 underwater = mix(frame.water_colour.rgb, refraction.rgb, transmitted);

    out_colour = vec4(fresnel.r * reflection.rgb + fresnel.g * underwater, 1.0);
#endif
}
