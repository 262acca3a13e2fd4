#version 450
// Runs the functions of lib/optics.glsl (most of them those of the portable
// lib/waterline_lookup.glsl it includes), and the GLSL reflect and refract
// that crates/scene/src/optics.rs copies, on a list of input records: one output record
// per input record, so that tests/optics_gpu.rs can hold the GLSL to the Rust.
#include "lib/optics.glsl"
// The march's boxes, as specialization constants: the test sets harbor's, eye-relative.
#include "lib/reflected_bounds.glsl"
#include "lib/waves.glsl"
#include "lib/picture.glsl"
layout(local_size_x = 64) in;

// Every member is a vec4, so std430 and the test's #[repr(C)] structs agree
// without padding: 24 and 20 vec4s.
struct OpticsInput {
    vec4 surface;      // xyz: P on the water plane, w: plane height h
    vec4 eye;          // xyz: E, w: d
    vec4 wave_normal;  // xyz: N', w: the sky distance
    vec4 mirror;       // xyz: R, w: eta for refract
    vec4 perturbed;    // xyz: R'
    vec4 beyond;       // xyz: a point for distance_beyond_plane and mirror_point
    vec4 clip;         // a clip-space position for clip_to_uv
    vec4 typical;      // xy: uv0, zw: k
    vec4 fresnel;      // x: cos of the incidence angle, y: n1, z: n2
    vec4 segment;      // x: s, y: far_t, z: w0, w: far_w for segment_t; segment_s of t = eye.w (d)
    vec4 stand;        // a box standing on the water for standing_box_interval: min x, min z, max x, max z
    vec4 stand_top;    // x: its top; the ray is P (surface) along R' (perturbed)
    vec4 moments;      // slope moments (dh/dx, dh/dz, (dh/dx)^2, (dh/dz)^2) of filtered waves
    vec4 lod;          // x: t, yzw: du.x, dv.x, dv.y (du.y = 0), for wl_reflection_gradients
    vec4 lod_level;    // x: t, y: the footprint's squared texels, zw: the map's size, for wl_reflection_lod
    vec4 wave;         // one Gerstner wave: kx, kz, amplitude, angular frequency
    vec4 gerstner;     // xy: the rest position, z: the time, w: the choppiness
    vec4 sun;          // xyz: towards the sun, for wl_sun_glint (the eye's direction is -E)
    vec4 glint;        // xy: the mean slope, zw: the slopes' variance along x and z
    vec4 picture;      // xyz: linear radiance, w: the exposure's multiplier
    mat4 lod_view_proj;  // the reflection map's Pr V; the gradients' P is surface, their E eye
};

struct OpticsOutput {
    vec4 scalars;         // x: distance_beyond_plane, y: R from n1 into n2, z: R from n2 into n1,
                          // w: the water-to-air transmittance at the matching angle, as fresnel.comp does it
    vec4 dbs;             // xyz: dbs_approx_point
    vec4 dbp;             // xyz: dbp_approx_point
    vec4 uv;              // xy: typical_uv, zw: clip_to_uv
    vec4 mirrored_point;  // xyz: wl_mirror_point(beyond, h)
    vec4 mirrored_dir;    // xyz: wl_mirror_direction(E)
    vec4 reflected;       // xyz: reflect(E, N')
    vec4 refracted;       // xyz: refract(E, N', eta)
    vec4 segment;         // x: segment_t, y: segment_s, zw: wl_typical_eye_uv(uv0, N', k, |surface|)
    vec4 inverse;         // xyz: wl_safe_inverse_direction(R')
    vec4 stand;           // xy: standing_box_interval, zw: reflected_span of P along R'
    vec4 refraction;      // xyz: wl_refracted_down(E, N', eta), w: wl_depth_of_path(beyond, segment.x)
    vec4 filtered_normal; // xyz: wl_mean_slope_normal(moments), w: wl_slope_variance_along(variance, E)
    vec4 filtered;        // xy: wl_slope_variance(moments), z: mean_fresnel_reflectance(cos, fresnel.w, n1, n2),
                          // w: wl_reflection_lod
    vec4 gradients;       // wl_reflection_gradients
    vec4 gerstner;        // xyz: wl_gerstner
    vec4 glint;           // x: wl_sun_glint, y: wl_erfc(|glint.x| * 4), z: wl_cos_times_smith_lambda(-E.y, glint.z)
    vec4 half_vector;     // xyz: wl_glint_half_vector
    vec4 picture_clamp;   // xyz: wl_picture with the clamp
    vec4 picture_aces;    // xyz: wl_picture with ACES
};

layout(std430, set = 0, binding = 0) readonly buffer Inputs { OpticsInput inputs[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Outputs { OpticsOutput outputs[]; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= uint(inputs.length())) return;
    OpticsInput r = inputs[i];
    float h = r.surface.w;
    float d = r.eye.w;
    float sky = r.wave_normal.w;
    float eta = r.mirror.w;

    // The two Fresnel terms of the lookup table (fresnel.comp), at cos(alpha).
    float cos_alpha = r.fresnel.x;
    float n1 = r.fresnel.y;
    float n2 = r.fresnel.z;
    float clamped = clamp(cos_alpha, 0.0, 1.0);

    OpticsOutput o;
    o.scalars = vec4(wl_distance_beyond_plane(r.beyond.xyz, h), fresnel_reflectance(cos_alpha, n1, n2),
                     fresnel_reflectance(cos_alpha, n2, n1), 1.0 - fresnel_reflectance(clamped, 1.0, n2));
    o.dbs = vec4(dbs_approx_point(r.surface.xyz, r.perturbed.xyz, d), 0.0);
    o.dbp = vec4(dbp_approx_point(r.surface.xyz, r.mirror.xyz, r.perturbed.xyz, d, sky), 0.0);
    o.uv = vec4(wl_typical_uv(r.typical.xy, r.wave_normal.xyz, r.typical.zw), wl_clip_to_uv(r.clip));
    o.mirrored_point = vec4(wl_mirror_point(r.beyond.xyz, h), 0.0);
    o.mirrored_dir = vec4(wl_mirror_direction(r.eye.xyz), 0.0);
    o.reflected = vec4(reflect(r.eye.xyz, r.wave_normal.xyz), 0.0);
    o.refracted = vec4(refract(r.eye.xyz, r.wave_normal.xyz, eta), 0.0);
    vec4 g = r.segment;
    o.segment = vec4(wl_segment_t(g.x, g.y, g.z, g.w), wl_segment_s(d, g.y, g.z, g.w),
                     wl_typical_eye_uv(r.typical.xy, r.wave_normal.xyz, r.typical.zw, length(r.surface.xyz)));
    vec3 inv = wl_safe_inverse_direction(r.perturbed.xyz);
    o.inverse = vec4(inv, 0.0);
    o.stand = vec4(wl_standing_box_interval(r.surface.xyz, inv, r.stand, r.stand_top.x),
                   reflected_span(r.surface.xyz, r.perturbed.xyz, sky));
    o.refraction = vec4(wl_refracted_down(r.eye.xyz, r.wave_normal.xyz, eta), wl_depth_of_path(r.beyond.xyz, g.x));
    vec2 variance = wl_slope_variance(r.moments);
    o.filtered_normal = vec4(wl_mean_slope_normal(r.moments), wl_slope_variance_along(variance, r.eye.xyz));
    vec4 lod_clip = r.lod_view_proj * vec4(r.surface.xyz, 1.0);
    o.filtered = vec4(variance, mean_fresnel_reflectance(cos_alpha, r.fresnel.w, n1, n2),
                      wl_reflection_lod(r.lod_view_proj, lod_clip, 1.0, r.eye.xyz, r.moments, r.lod_level.x,
                                        r.lod_level.y, r.lod_level.zw));
    o.gradients = wl_reflection_gradients(r.lod_view_proj, lod_clip, 1.0, r.eye.xyz, r.moments, r.lod.x,
                                          vec2(r.lod.y, 0.0), r.lod.zw);
    o.gerstner = vec4(wl_gerstner(r.wave, r.gerstner.w, r.gerstner.xy, r.gerstner.z), 0.0);
    vec3 to_eye = -r.eye.xyz;
    o.glint = vec4(wl_sun_glint(to_eye, r.sun.xyz, r.glint.xy, r.glint.zw), wl_erfc(abs(r.glint.x) * 4.0),
                   wl_cos_times_smith_lambda(max(to_eye.y, 0.0), r.glint.z), 0.0);
    o.half_vector = vec4(wl_glint_half_vector(to_eye, r.sun.xyz), 0.0);
    o.picture_clamp = vec4(wl_picture(r.picture.xyz, r.picture.w, 0.0), 0.0);
    o.picture_aces = vec4(wl_picture(r.picture.xyz, r.picture.w, 1.0), 0.0);
    outputs[i] = o;
}
