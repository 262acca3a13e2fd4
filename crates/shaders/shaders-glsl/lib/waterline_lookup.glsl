// waterline_lookup.glsl: where water looks up its reflection and its
// refraction, after "Solving Local Reflections: a Direct Methodology"
// (Jeremias et al.). waterline's lookups, portable; docs/ADOPTING.md is the
// contract. GLSL 450, ASCII only; this file includes nothing and declares
// no uniform block, sampler, input or output: the maps and matrices are
// function parameters. Every name it declares starts with wl_ (WL_ for
// macros and constants, WlMapRay for its one struct).
//
// Conventions, for every function below:
// - Eye-relative coordinates: world space translated so the camera is at
//   the origin, Y up, in metres. The water's rest plane is y = water_height,
//   which is h - C.y: negative, the eye is above the water.
// - Vulkan's clip space: a point is in front of the eye where clip w > 0,
//   and its map coordinate is uv = clip.xy / clip.w * 0.5 + 0.5.
// - The reflection map is the scene mirrored in the water plane, clipped to
//   what stands above it, seen through reflection_view_proj (Pr V: the
//   camera's own view V and a projection Pr widened by twice the waves'
//   steepest tilt). Its rgb is the mirrored scene; its alpha is d, the
//   distance from the water plane to the mirrored geometry along the eye ray
//   (wl_distance_beyond_plane of the mirrored point). Where nothing is hit it
//   holds the sky with alpha d_sky ("sky"), a distance beyond every object;
//   a d within 0.1 % of d_sky reads as the sky (wl_is_sky).
// - The refraction map is the scene below the water through the main view's
//   view_proj; its alpha is s, the same distance measured under the plane.
// - reflection_clip is the clip position of the water point P in the
//   reflection map (reflection_view_proj * vec4(P, 1): M P = P on the plane),
//   view_clip the one in the main view, each multiplied by a positive weight,
//   the same for both: 1 for an ordinary water mesh (interpolate the clip
//   positions from the vertex shader, or compute them per pixel), W for
//   varyings of a homogeneous projected grid whose points are (P W, W).
//   weight is that factor; only offsets added to the clip position need it.
// - Distances that steer a lookup (d, s) are read with the sampler passed as
//   reflection_distance or refraction_path, which must filter NEAREST (and
//   need no mipmaps): between an object and the sky behind it a filtered
//   distance would be neither. Colours may be read filtered; the functions
//   return coordinates and leave the colour reads to the caller.
//
// The loops with a fixed count (wl_reflection_dbs_iterative, the probes of
// wl_reflection_adaptive) unroll when WL_UNROLL is defined as [[unroll]]
// before this file is included, which needs
// "#extension GL_EXT_control_flow_attributes : require" at the top of the
// including shader; otherwise they stay loops. (In waterline's water
// shader, dbs_iterative unrolled with one iteration fits pixel shader 2.0;
// a loop never does.)

#ifndef WL_LOOKUP_GLSL
#define WL_LOOKUP_GLSL

#ifndef WL_UNROLL
#define WL_UNROLL
#endif

// ---------------------------------------------------------------------------
// The optics the lookups are built of.

// The distance from the water plane y = plane_height to point along the eye
// ray through it (eye at the origin, point below the plane), in the point's
// units. It is d for a mirrored point of the reflection map and s, the
// underwater path length, for a point of the refraction map: the value the
// maps hold in alpha. A point that is not below the plane (clip-distance
// interpolation can put one a hair above) gets 0.
float wl_distance_beyond_plane(vec3 point, float plane_height) {
    float below = min(point.y, plane_height);
    return length(point) * (1.0 - plane_height / below);
}

// M: the mirror in the plane y = plane_height, of a point or a direction.
vec3 wl_mirror_point(vec3 p, float plane_height) { return vec3(p.x, 2.0 * plane_height - p.y, p.z); }
vec3 wl_mirror_direction(vec3 v) { return vec3(v.x, -v.y, v.z); }

// The map coordinate of a clip-space position. A point behind the eye
// (w <= 0, possible for a perturbed ray) shows nowhere in the map: its
// coordinate is put far outside it, finite (a select, not a branch).
vec2 wl_clip_to_uv(vec4 clip) {
    vec2 uv = clip.xy / max(clip.w, 1e-6) * 0.5 + 0.5;
    return clip.w > 1e-6 ? uv : vec2(-1.0e6);
}

// Whether a distance read from a map is the sky's: within 0.1 % of sky (d_sky).
bool wl_is_sky(float distance, float sky) { return distance >= 0.999 * sky; }

// DBP's distance along R': where R' (reflect_dir) meets the vertical plane
// through P + d R (R = mirror_dir, the mirror ray) whose normal is R's
// horizontal part, t = d (R.n) / (R'.n). The denominator is held at 1e-4 or
// more (R' parallel to the plane, or turning away from it), so t grows large
// but stays continuous and finite, and t is held at sky. Looking straight
// down the plane (|R.xz| < 1e-3) is undefined and DBP falls back to DBS (d).
// Metres in, metres out.
float wl_dbp_distance(vec3 mirror_dir, vec3 reflect_dir, float mirror_distance, float sky) {
    float horizontal = length(mirror_dir.xz);
    vec3 n = vec3(mirror_dir.x, 0.0, mirror_dir.z) / max(horizontal, 1e-6);
    float along_mirror = dot(mirror_dir, n);
    float along_reflect = dot(reflect_dir, n);
    float t = mirror_distance * along_mirror / max(along_reflect, 1e-4);
    t = min(t, sky);
    return horizontal > 1e-3 ? t : mirror_distance;
}

// The typical lookup's shift (Lombard 2004): uv0 + k N'.xz, with k in the
// reflection map's uv per unit of N'.xz, per axis.
vec2 wl_typical_uv(vec2 uv0, vec3 wave_normal, vec2 k) { return uv0 + k * wave_normal.xz; }

// three.js's Water shifts its mirror lookup by N.xz (0.001 + 1 / distance)
// distortionScale, the distance from the eye to P in metres: near water is
// distorted more, far water less. Its default distortionScale, 20, read as
// metres, is the eye distance where the shift is typical's k N'.xz (2 %
// more, from the 0.001 floor), so that the scene's k serves both.
const float WL_TYPICAL_EYE_REFERENCE = 20.0;

// typical-eye's shift: uv0 + k N'.xz 20 m (0.001 / m + 1 / |P - C|).
// eye_distance: |P - C|, metres.
vec2 wl_typical_eye_uv(vec2 uv0, vec3 wave_normal, vec2 k, float eye_distance) {
    return wl_typical_uv(uv0, wave_normal, k * (WL_TYPICAL_EYE_REFERENCE * (0.001 + 1.0 / eye_distance)));
}

// The march's parameter: the point a fraction s along the reflected ray's
// image in the reflection map (uv(P) at 0, uv(P + far_t R') at 1, uniform in
// map pixels) lies t along R'. Perspective-correct: t/w and 1/w are linear
// in s, with w0 and far_w the clip w at the two ends (both positive).
float wl_segment_t(float s, float far_t, float w0, float far_w) {
    return s * far_t * w0 / max((1.0 - s) * far_w + s * w0, 1e-20);
}

// The inverse: the fraction s at which the point t along R' shows (two
// positive terms below for t in [0, far_t]: nothing cancels).
float wl_segment_s(float t, float far_t, float w0, float far_w) {
    return t * far_w / max((far_t - t) * w0 + t * far_w, 1e-20);
}

// 1 / dir for a ray leaving the water, every component finite: x and z
// under 1e-20 in size are taken as 1e-20, and y under 1e-20 (along or into
// the water) as 1e-20, a ray rising that slowly.
vec3 wl_safe_inverse_direction(vec3 dir) {
    return 1.0 / vec3(abs(dir.x) > 1e-20 ? dir.x : 1e-20, dir.y > 1e-20 ? dir.y : 1e-20,
                      abs(dir.z) > 1e-20 ? dir.z : 1e-20);
}

// The part of the ray origin + t dir, t >= 0 (inv_dir =
// wl_safe_inverse_direction(dir)), inside a box standing on the water:
// xz = (min x, min z, max x, max z) across, from the water up to y = top, in
// the same space as origin (eye-relative, or any space translated from it).
// The slab test less the floor's slab. Returns (t_enter, t_exit) in metres
// along dir; a miss where t_exit < t_enter.
vec2 wl_standing_box_interval(vec3 origin, vec3 inv_dir, vec4 xz, float top) {
    vec2 a = (xz.xy - origin.xz) * inv_dir.xz;
    vec2 b = (xz.zw - origin.xz) * inv_dir.xz;
    vec2 near = min(a, b);
    vec2 far = max(a, b);
    return vec2(max(max(near.x, near.y), 0.0), min(min(far.x, far.y), (top - origin.y) * inv_dir.y));
}

// A span (t_enter, t_exit) widened to hold the interval t, unless t is a
// miss. Start from vec2(sky, 0.0), the empty span, for wl_reflection_march.
vec2 wl_add_to_span(vec2 span, vec2 t) { return t.x <= t.y ? vec2(min(span.x, t.x), max(span.y, t.y)) : span; }

// One secant step towards the root of g between (t0, g0) and (t1, g1), held
// within [0, sky]; where the two residuals are equal the step stays put.
float wl_secant_step(float t0, float g0, float t1, float g1, float sky) {
    float slope = g1 - g0;
    float t = abs(slope) > 1e-6 ? t1 - g1 * (t1 - t0) / slope : t1;
    return clamp(t, 0.0, sky);
}

// The search both distance-map marches make (as GPU Gems 3 chapter 17
// searches distance maps), along a ray whose point is origin + t dir and
// whose clip position is clip_origin + t clip_step: the root of
// g(t) = the map's alpha at the ray's coordinate minus the point's own
// distance beyond the plane (positive while the ray is in front of what
// the map shows, negative behind it), by linear_steps geometric steps from
// sky / 10^4 to sky for the first sign change, refine_steps bisections of
// that bracket in log t (the steps are geometric; g jumps where the map
// goes from sky to an object, where a secant step would barely move), and
// a secant step. g_start is g at t = 0. Returns (t, 1) at a crossing and
// (0, 0) without one (the ray passes a thin surface between two steps, or
// misses everything). distance_map: NEAREST; linear_steps >= 1 and
// refine_steps >= 0, constants; each step is one read.
vec2 wl_distance_map_search(sampler2D distance_map, vec4 clip_origin, vec4 clip_step, vec3 origin, vec3 dir,
                            float g_start, float water_height, float sky, int linear_steps, int refine_steps) {
    // The last point before the first sign change (t0) and the first after it (t1).
    float t0 = 0.0;
    float g0 = g_start;
    float t1 = sky;
    float g1 = -1.0;
    bool found = false;
    float ratio = pow(1.0e4, 1.0 / float(linear_steps));
    float t = sky * 1.0e-4;
    for (int i = 0; i < linear_steps; ++i) {
        float g = texture(distance_map, wl_clip_to_uv(clip_origin + t * clip_step)).a
                  - wl_distance_beyond_plane(origin + t * dir, water_height);
        bool crossing = !found && g < 0.0;
        t1 = crossing ? t : t1;
        g1 = crossing ? g : g1;
        found = found || crossing;
        t0 = found ? t0 : t;
        g0 = found ? g0 : g;
        t *= ratio;
    }
    for (int i = 0; i < refine_steps; ++i) {
        float tm = t0 > 0.0 ? sqrt(t0 * t1) : 0.5 * t1;
        float gm = texture(distance_map, wl_clip_to_uv(clip_origin + tm * clip_step)).a
                   - wl_distance_beyond_plane(origin + tm * dir, water_height);
        bool before = gm > 0.0;
        t0 = before ? tm : t0;
        g0 = before ? gm : g0;
        t1 = before ? t1 : tm;
        g1 = before ? g1 : gm;
    }
    return found ? vec2(wl_secant_step(t0, g0, t1, g1, sky), 1.0) : vec2(0.0);
}

// ---------------------------------------------------------------------------
// The reflection lookups. Each returns a coordinate into the reflection map,
// where the caller reads the reflected colour (filtered as it likes). The
// inputs they share:
//   reflection_view_proj  Pr V, the matrix the reflection pass applies to
//                         mirrored eye-relative points (see the conventions)
//   reflection_clip       P's clip position in the reflection map, times weight
//   weight                the positive factor reflection_clip carries (1 for
//                         an ordinary mesh)
//   reflect_dir           R' = reflect(E, N'), unit, N' the wave normal
//   mirror_distance       d, read at uv(P) with wl_mirror_distance, metres

// d: the reflection map's distance at P's own coordinate uv0, in metres
// (the unit the reflection pass wrote). reflection_distance: the reflection
// map through a NEAREST sampler.
float wl_mirror_distance(sampler2D reflection_distance, vec4 reflection_clip) {
    return texture(reflection_distance, wl_clip_to_uv(reflection_clip)).a;
}

// uv(P + t R'): where the point t metres along R' from P shows in the
// reflection map. Pr V M (P + t R') = Pr V P + t Pr V M R', so only a
// direction is projected per pixel. This is the lookup at one distance: the
// "global" method passes one distance for the whole scene.
vec2 wl_reflection_along(mat4 reflection_view_proj, vec4 reflection_clip, float weight, vec3 reflect_dir, float t) {
    return wl_clip_to_uv(reflection_clip
                         + reflection_view_proj * vec4(wl_mirror_direction(reflect_dir) * (t * weight), 0.0));
}

// Typical (Lombard 2004): uv(P) shifted by k N'.xz, whatever the distance.
// k: per axis, in reflection-map uv per unit of N'.xz. wave_normal: N', unit.
// No distance read.
vec2 wl_reflection_typical(vec4 reflection_clip, vec3 wave_normal, vec2 k) {
    return wl_typical_uv(wl_clip_to_uv(reflection_clip), wave_normal, k);
}

// Typical scaled by the eye's distance, as three.js's Water does
// (wl_typical_eye_uv). No distance read; the eye distance is P's own.
vec2 wl_reflection_typical_eye(vec4 reflection_clip, vec3 wave_normal, vec2 k, float eye_distance) {
    return wl_typical_eye_uv(wl_clip_to_uv(reflection_clip), wave_normal, k, eye_distance);
}

// Typical with the edge fade engines ship: the shift scaled down where the
// water in front of the scene is shallow, uv0 + k N'.xz min(s0 / fade, 1),
// with s0 the underwater path length behind P (from the refraction map,
// read NEAREST at P's own coordinate: wl_refraction's path0) and fade the
// path length over which the shift grows to its full size, in metres. At
// the base of an object standing in the water s0 -> 0 and the lookup stays
// on the object's own reflection; over deep water it is typical's.
vec2 wl_reflection_typical_fade(vec4 reflection_clip, vec3 wave_normal, vec2 k, float depth_behind, float fade) {
    return wl_typical_uv(wl_clip_to_uv(reflection_clip), wave_normal, k * min(depth_behind / fade, 1.0));
}

// Direction only: the distance taken as infinite, so only R' counts (what
// engines that reflect a probe or a far planar map do). No distance read,
// and no reflection_clip: at infinity P's own position does not matter.
vec2 wl_reflection_direction(mat4 reflection_view_proj, vec3 reflect_dir) {
    return wl_clip_to_uv(reflection_view_proj * vec4(wl_mirror_direction(reflect_dir), 0.0));
}

// DBS, the paper's distance-based sphere: AP = P + d R', uv = uv(AP). The
// hit along R' is taken as far as the hit along R; as d -> 0 at an object's
// base the distortion vanishes and the reflection meets the object.
vec2 wl_reflection_dbs(mat4 reflection_view_proj, vec4 reflection_clip, float weight, vec3 reflect_dir,
                       float mirror_distance) {
    return wl_reflection_along(reflection_view_proj, reflection_clip, weight, reflect_dir, mirror_distance);
}

// DBP, the paper's distance-based plane: R' meets the vertical plane through
// P + d R facing the eye (wl_dbp_distance). eye_dir: E = normalize(P), unit
// (R = E mirrored). sky: d_sky, metres.
vec2 wl_reflection_dbp(mat4 reflection_view_proj, vec4 reflection_clip, float weight, vec3 eye_dir, vec3 reflect_dir,
                       float mirror_distance, float sky) {
    float t = wl_dbp_distance(wl_mirror_direction(eye_dir), reflect_dir, mirror_distance, sky);
    return wl_reflection_along(reflection_view_proj, reflection_clip, weight, reflect_dir, t);
}

// The paper's iterative DBS: d_{i+1} = the map's distance at uv_i, starting
// from DBS (uv_0 = uv(P + d R')), iterations re-reads. reflection_distance:
// the reflection map through a NEAREST sampler. Each re-read is one more
// dependent texture read; with WL_UNROLL [[unroll]], a constant count
// unrolls into straight code.
vec2 wl_reflection_dbs_iterative(sampler2D reflection_distance, mat4 reflection_view_proj, vec4 reflection_clip,
                                 float weight, vec3 reflect_dir, float mirror_distance, int iterations) {
    float t = mirror_distance;
    vec2 uv = wl_reflection_along(reflection_view_proj, reflection_clip, weight, reflect_dir, t);
    WL_UNROLL for (int i = 0; i < iterations; ++i) {
        t = texture(reflection_distance, uv).a;
        uv = wl_reflection_along(reflection_view_proj, reflection_clip, weight, reflect_dir, t);
    }
    return uv;
}

// g(t) for the searches: the map's distance at uv (the coordinate of
// P + t R'), minus the ray point's own distance beyond the plane: positive
// while the ray is in front of what the map shows, negative behind it.
// reflection_distance: NEAREST. surface_point: P, eye-relative metres.
float wl_secant_residual(sampler2D reflection_distance, vec3 surface_point, vec3 reflect_dir, float t, vec2 uv,
                         float water_height) {
    vec3 ray_point = surface_point + t * reflect_dir;
    return texture(reflection_distance, uv).a
           - wl_distance_beyond_plane(wl_mirror_point(ray_point, water_height), water_height);
}

// The secant search: the root of g(t) along R' (wl_distance_map_search,
// g as wl_secant_residual reads it: the map's d at the ray point's
// coordinate minus the mirrored point's distance beyond the plane). Without
// a crossing DBS's d stands. linear_steps >= 1 and refine_steps >= 0,
// constants; each step is one read of reflection_distance (NEAREST).
// surface_point: P; water_height: the plane's y; sky: d_sky; all
// eye-relative metres.
vec2 wl_reflection_secant(sampler2D reflection_distance, mat4 reflection_view_proj, vec4 reflection_clip, float weight,
                          vec3 surface_point, vec3 reflect_dir, float mirror_distance, float water_height, float sky,
                          int linear_steps, int refine_steps) {
    // The mirrored ray M(P + t R') = M P + t M R', whose clip position in
    // the map is reflection_clip plus t times M R''s.
    vec3 mirrored_dir = wl_mirror_direction(reflect_dir);
    vec4 clip_step = reflection_view_proj * vec4(mirrored_dir * weight, 0.0);
    vec2 hit = wl_distance_map_search(reflection_distance, reflection_clip, clip_step,
                                      wl_mirror_point(surface_point, water_height), mirrored_dir, mirror_distance,
                                      water_height, sky, linear_steps, refine_steps);
    float t_hit = hit.y > 0.5 ? hit.x : mirror_distance;
    return wl_reflection_along(reflection_view_proj, reflection_clip, weight, reflect_dir, t_hit);
}

// Adaptive: DBS, refined by wl_reflection_secant only where DBS is in doubt:
// the paper's error estimate (the distance found at the DBS point differs
// from d by more than threshold times d, d at least 5 cm; where R sees the
// sky, the DBS point does not show sky), or one of three probes along R', at
// 0.2, 1 and 5 times probe_distance (metres: the scene's median d), that is
// already behind a surface nearer than d. Inputs as wl_reflection_secant's.
vec2 wl_reflection_adaptive(sampler2D reflection_distance, mat4 reflection_view_proj, vec4 reflection_clip,
                            float weight, vec3 surface_point, vec3 reflect_dir, float mirror_distance,
                            float water_height, float sky, float probe_distance, float threshold, int linear_steps,
                            int refine_steps) {
    vec2 uv = wl_reflection_along(reflection_view_proj, reflection_clip, weight, reflect_dir, mirror_distance);
    float dbs_residual = wl_secant_residual(reflection_distance, surface_point, reflect_dir, mirror_distance, uv,
                                            water_height);
    bool sky_assumed = wl_is_sky(mirror_distance, sky);
    bool sky_found = wl_is_sky(texture(reflection_distance, uv).a, sky);
    bool doubtful = sky_assumed ? !sky_found : abs(dbs_residual) > threshold * max(mirror_distance, 0.05);
    WL_UNROLL for (int i = 0; i < 3; ++i) {
        float probe = probe_distance * (i == 0 ? 0.2 : (i == 1 ? 1.0 : 5.0));
        float probe_residual = wl_secant_residual(
            reflection_distance, surface_point, reflect_dir, probe,
            wl_reflection_along(reflection_view_proj, reflection_clip, weight, reflect_dir, probe), water_height);
        doubtful = doubtful || (probe < mirror_distance && probe_residual < 0.0);
    }
    if (doubtful) {
        uv = wl_reflection_secant(reflection_distance, reflection_view_proj, reflection_clip, weight, surface_point,
                                  reflect_dir, mirror_distance, water_height, sky, linear_steps, refine_steps);
    }
    return uv;
}

// ---------------------------------------------------------------------------
// The march: R' walked through the reflection map in steps measured in map
// pixels. The ray P + t R', mirrored, is C(t) = C0 + t D in the map's clip
// space; its image is a straight segment from uv(P) to uv(P + T R'), and a
// point a fraction s along it lies t(s) = s T w0 / ((1 - s) wT + s w0) along
// R' (wl_segment_t). uv is linear in s.

struct WlMapRay {
    vec3 mirrored_point;  // M(P)
    vec3 mirrored_dir;    // M(R')
    float far_t;          // T: the end of the segment along R'
    float w0;             // C(0).w
    float far_w;          // C(T).w
    float begin_s;        // where R' first enters the span
    float end_s;          // where it leaves the map or the span, a pixel on
    bool meets_a_box;     // false: R' meets nothing the map shows
    float last_s;         // a pixel past where R' leaves the span
    float px;             // one map pixel, in s
    vec2 map_size;
    vec2 start_px;        // uv_start in map pixels
    vec2 delta_px;        // uv_end - uv_start in map pixels
};

float wl_map_ray_t(WlMapRay ray, float s) { return wl_segment_t(s, ray.far_t, ray.w0, ray.far_w); }
float wl_map_ray_s(WlMapRay ray, float t) { return wl_segment_s(t, ray.far_t, ray.w0, ray.far_w); }

// The segment of R' in the map, clipped to the map and to span (see
// wl_reflection_march).
WlMapRay wl_map_ray(sampler2D reflection_distance, mat4 reflection_view_proj, vec4 reflection_clip, float weight,
                    vec3 surface_point, vec3 reflect_dir, float water_height, float sky, vec2 span) {
    WlMapRay ray;
    ray.mirrored_point = wl_mirror_point(surface_point, water_height);
    ray.mirrored_dir = wl_mirror_direction(reflect_dir);
    vec4 c0 = reflection_clip / weight;
    vec4 dir = reflection_view_proj * vec4(ray.mirrored_dir, 0.0);
    // A ray turning towards the mirrored eye's back plane ends where its w
    // has fallen to half of P's (w must stay positive); otherwise at sky.
    ray.far_t = dir.w < 0.0 ? min(sky, 0.5 * c0.w / -dir.w) : sky;
    vec4 c1 = c0 + ray.far_t * dir;
    ray.w0 = c0.w;
    ray.far_w = c1.w;
    vec2 uv_start = c0.xy / c0.w * 0.5 + 0.5;
    vec2 uv_end = c1.xy / c1.w * 0.5 + 0.5;
    // Clip the segment to the map: uv is linear in s, so each axis is a slab.
    vec2 delta = uv_end - uv_start;
    vec2 safe = vec2(abs(delta.x) > 1e-9 ? delta.x : 1e-9, abs(delta.y) > 1e-9 ? delta.y : 1e-9);
    vec2 exit = max((vec2(0.0) - uv_start) / safe, (vec2(1.0) - uv_start) / safe);
    ray.map_size = vec2(textureSize(reflection_distance, 0));
    ray.start_px = uv_start * ray.map_size;
    ray.delta_px = delta * ray.map_size;
    ray.px = 1.0 / max(length(ray.delta_px), 1e-6);
    // And to the span of what the map can show.
    ray.meets_a_box = span.x <= span.y;
    ray.begin_s = ray.meets_a_box ? wl_map_ray_s(ray, min(span.x, ray.far_t)) : 1.0;
    ray.last_s = wl_map_ray_s(ray, min(span.y, ray.far_t)) + ray.px;
    ray.end_s = ray.meets_a_box ? clamp(min(min(exit.x, exit.y), ray.last_s), 0.0, 1.0) : 0.0;
    return ray;
}

// g(s): the map's distance where the ray point at s shows, minus that
// point's own distance beyond the plane: positive while the ray is in front
// of what the map shows, negative once it has passed behind it. The sky is
// behind every ray point. Returns (g, r), r the ray point's own distance.
vec2 wl_map_ray_residual(sampler2D reflection_distance, WlMapRay ray, float s, float water_height, float sky) {
    vec2 texel = clamp(ray.start_px + s * ray.delta_px, vec2(0.0), ray.map_size - 1.0);
    float shown = texelFetch(reflection_distance, ivec2(texel), 0).a;
    float own = wl_distance_beyond_plane(ray.mirrored_point + wl_map_ray_t(ray, s) * ray.mirrored_dir, water_height);
    return vec2(wl_is_sky(shown, sky) ? sky : shown - own, own);
}

// The march's states.
const int WL_IN_FRONT = 0;  // marching; the ray is in front of what the map shows
const int WL_HALVING = 1;   // a crossing is bracketed and being halved
const int WL_BEHIND = 2;    // marching behind a nearer surface whose edge the ray passed
const int WL_HIT = 3;       // the crossing is found
const int WL_MISSED = 4;    // the segment ended without one

// The first crossing of g along the segment, as s: from DBS's guess, or
// where R sees the sky from where R' enters the span, in steps of one map
// pixel doubling up to step_px, until a pixel past the span. A bracket is
// halved to bracket_px; it is a hit only if the surface behind it is no
// nearer than (1 - depth_tolerance) times the ray's own distance before it,
// else the ray passed an object's edge and marches on behind it. A secant
// step closes a hit; without one, DBS's d stands. At most max_reads reads.
float wl_march_s(sampler2D reflection_distance, WlMapRay ray, float mirror_distance, float water_height, float sky,
                 float step_px, int max_reads, float depth_tolerance, float bracket_px) {
    float px = ray.px;
    bool sky_assumed = wl_is_sky(mirror_distance, sky);
    float dbs_s = wl_map_ray_s(ray, min(mirror_distance, ray.far_t));
    // The last point in front of the map's surface (s, g, the ray's own r)
    // and the first behind it (s, g, the map's d there). Before the span
    // the ray meets nothing, so the front starts a pixel before it.
    float first_s = max(ray.begin_s - px, 0.0);
    float front_s = first_s, front_g = mirror_distance;
    float front_r =
        wl_distance_beyond_plane(ray.mirrored_point + wl_map_ray_t(ray, first_s) * ray.mirrored_dir, water_height);
    float back_s = 0.0, back_g = 0.0, back_d = 0.0;
    // The guess first (a zero step; if it lies before the span, the span's
    // start), then steps from a pixel up.
    float s = sky_assumed ? first_s : max(min(dbs_s, ray.end_s), first_s);
    float step_s = sky_assumed ? px : 0.0;
    int state = ray.end_s > 0.0 ? WL_IN_FRONT : WL_MISSED;
    // One loop does the marching and the halving, with little state: a SIMD
    // rasteriser runs its body for a whole group of pixels at once.
    for (int i = 0; i < max_reads && state < WL_HIT; ++i) {
        bool halving = state == WL_HALVING;
        float s_next = halving ? 0.5 * (front_s + back_s) : min(s + step_s, ray.end_s);
        vec2 g = wl_map_ray_residual(reflection_distance, ray, s_next, water_height, sky);
        bool behind = g.x < 0.0;
        bool to_back = behind && state != WL_BEHIND;
        back_s = to_back ? s_next : back_s;
        back_g = to_back ? g.x : back_g;
        back_d = to_back ? g.x + g.y : back_d;
        front_s = behind ? front_s : s_next;
        front_g = behind ? front_g : g.x;
        front_r = behind ? front_r : g.y;
        s = halving ? s : s_next;
        step_s = halving ? step_s : clamp(2.0 * step_s, px, step_px * px);
        state = behind ? (state == WL_IN_FRONT ? WL_HALVING : state) : (state == WL_BEHIND ? WL_IN_FRONT : state);
        bool narrow = state == WL_HALVING && back_s - front_s <= bracket_px * px;
        bool through = back_d >= front_r * (1.0 - depth_tolerance);
        state = narrow ? (through ? WL_HIT : WL_BEHIND) : state;
        s = narrow && !through ? back_s : s;
        state = state != WL_HIT && state != WL_HALVING && s >= ray.end_s ? WL_MISSED : state;
    }
    // Out of reads while halving: the bracket stands if it passes the same
    // depth test.
    bool through = back_d >= front_r * (1.0 - depth_tolerance);
    bool hit = state == WL_HIT || (state == WL_HALVING && through);
    // front_g >= 0 > back_g: the secant point lies inside the bracket (in s).
    // Against the sky front_g is d_sky and the point is the far end.
    float s_hit = front_s + (back_s - front_s) * front_g / max(front_g - back_g, 1e-20);
    return hit ? s_hit : (ray.meets_a_box ? dbs_s : 1.0);
}

// The march (waterline's most accurate lookup): the first point along R'
// where the ray passes behind what the reflection map shows, found by
// walking R''s image in the map in steps of one map pixel doubling up to
// step_px pixels, from DBS's guess (or, where R sees the sky, from where R'
// enters span), halving a crossing to bracket_px pixels, checking the
// surface's depth, and closing with a secant step. Without a hit, DBS's d
// stands.
//   reflection_distance  the reflection map through a NEAREST sampler (read
//                        with texelFetch at mip 0; its size sets the steps)
//   surface_point        P, eye-relative metres (reflection_clip / weight's P)
//   water_height         the plane's y, eye-relative metres (negative)
//   sky                  d_sky, metres
//   span                 (t_enter, t_exit): the part of R' that can meet
//                        anything the map shows, in metres along R' from P.
//                        Build it from vec2(sky, 0.0) with wl_add_to_span of
//                        wl_standing_box_interval for each box standing on
//                        the water around what the map can show (a miss,
//                        x > y, where R' enters none: the lookup is then
//                        R' at the segment's end, the sky). The boxes are
//                        what keep the march short over open water.
//   step_px, max_reads, depth_tolerance, bracket_px: waterline uses 8.0, 16,
//                        0.5 and 2.0 (constants; max_reads bounds the loop)
vec2 wl_reflection_march(sampler2D reflection_distance, mat4 reflection_view_proj, vec4 reflection_clip, float weight,
                         vec3 surface_point, vec3 reflect_dir, float mirror_distance, float water_height, float sky,
                         vec2 span, float step_px, int max_reads, float depth_tolerance, float bracket_px) {
    WlMapRay ray = wl_map_ray(reflection_distance, reflection_view_proj, reflection_clip, weight, surface_point,
                              reflect_dir, water_height, sky, span);
    float s = wl_march_s(reflection_distance, ray, mirror_distance, water_height, sky, step_px, max_reads,
                         depth_tolerance, bracket_px);
    return (ray.start_px + s * ray.delta_px) / ray.map_size;
}

// ---------------------------------------------------------------------------
// The refraction lookup: the underwater point along the straight eye ray at
// path length s, moved by how much the wave turns the refracted ray,
// uv = uv_main(P + s (E + T' - T)) with T' = refract(E, N', 1/n) and
// T = refract(E, up, 1/n): the distance-based idea applied to s. It vanishes
// on flat water. Returns the coordinate into the refraction map.
//   refraction_path  the refraction map through a NEAREST sampler (s, metres,
//                    read at P's own coordinate)
//   view_proj        the main view's matrix (eye-relative), which the
//                    refraction pass renders through
//   view_clip        P's clip position in the main view, times weight
//   weight           as for the reflection lookups
//   eye_dir          E = normalize(P), unit
//   wave_normal      N', unit
//   inverse_ior      1/n: the index of air over the water's (1/1.33)
vec2 wl_refraction(sampler2D refraction_path, mat4 view_proj, vec4 view_clip, float weight, vec3 eye_dir,
                   vec3 wave_normal, float inverse_ior) {
    float path0 = texture(refraction_path, wl_clip_to_uv(view_clip)).a;
    vec3 bend = refract(eye_dir, wave_normal, inverse_ior) - refract(eye_dir, vec3(0.0, 1.0, 0.0), inverse_ior);
    // The clip position of P + s E is (1 + s/|P|) times P's (the same eye
    // ray), plus the projected bend.
    return wl_clip_to_uv(view_clip + view_proj * vec4((path0 * weight) * (eye_dir + bend), 0.0));
}

// The typical refraction lookup, as the paper perturbs its refraction map
// ("change texture coordinates according to the perturbation scheme"): the
// typical reflection's constant offset, uv0 + k N'.xz, at P's coordinate in
// the main view. The attenuation then reads s where it lands.
vec2 wl_refraction_typical(vec4 view_clip, vec3 wave_normal, vec2 k) {
    return wl_clip_to_uv(view_clip) + k * wave_normal.xz;
}

// The steepest descent the refracted-ray lookups allow: a wave facing away
// from the eye can turn T' up to the horizontal, where a path to a depth
// would be unbounded. Air to water bends every other ray to at least 0.66.
const float WL_MIN_DESCENT = 0.05;

// T' = refract(E, N', 1/n), held at least WL_MIN_DESCENT downwards.
vec3 wl_refracted_down(vec3 eye_dir, vec3 wave_normal, float inverse_ior) {
    vec3 t = refract(eye_dir, wave_normal, inverse_ior);
    t.y = min(t.y, -WL_MIN_DESCENT);
    return t;
}

// The depth below the plane of the underwater point that the refraction
// map shows with path s at the coordinate of the eye-relative point q: the
// eye ray through q descends at -normalize(q).y.
float wl_depth_of_path(vec3 q, float s) {
    return s * max(-normalize(q).y, 0.0);
}

// The refraction lookup along the true refracted ray T' (Snell's law with
// N'), distance-based as DBS is for the reflection: the geometry under P is
// taken as a floor at the depth the map shows behind P, then, rereads
// times, at the depth it shows where the last point lands. Returns
// (uv, path): the coordinate into the refraction map, and the path length
// along T' that the attenuation uses, not the straight eye ray's.
//   refraction_path  the refraction map through a NEAREST sampler
//   surface_point    P, eye-relative
//   rereads          0 or more, a constant (each one dependent read more;
//                    with WL_UNROLL the loop unrolls)
//   the others as for wl_refraction
vec3 wl_refraction_snell(sampler2D refraction_path, mat4 view_proj, vec4 view_clip, float weight, vec3 surface_point,
                         vec3 eye_dir, vec3 wave_normal, float inverse_ior, int rereads) {
    vec3 refract_dir = wl_refracted_down(eye_dir, wave_normal, inverse_ior);
    // The clip position of P + t T' is P's plus t times T''s, projected once.
    vec4 clip_step = view_proj * vec4(weight * refract_dir, 0.0);
    // Behind P itself the eye ray is E (below the horizon, as the water
    // is): the depth is s (-E.y), and t = depth / -T'.y.
    float t = texture(refraction_path, wl_clip_to_uv(view_clip)).a * (eye_dir.y / refract_dir.y);
    vec2 uv = wl_clip_to_uv(view_clip + t * clip_step);
    WL_UNROLL for (int i = 0; i < rereads; ++i) {
        t = wl_depth_of_path(surface_point + t * refract_dir, texture(refraction_path, uv).a) / -refract_dir.y;
        uv = wl_clip_to_uv(view_clip + t * clip_step);
    }
    return vec3(uv, t);
}

// The refraction march: the first crossing along T' of what the refraction
// map shows, g(t) = s at uv(P + t T') minus the point's own path beyond the
// plane along its eye ray (positive in front of the geometry), searched by
// wl_distance_map_search as wl_reflection_secant searches the reflection map.
// Without a crossing the Snell lookup's floor stands. Returns (uv, path)
// as wl_refraction_snell. linear_steps >= 1, refine_steps >= 0: constants.
vec3 wl_refraction_march(sampler2D refraction_path, mat4 view_proj, vec4 view_clip, float weight, vec3 surface_point,
                         vec3 eye_dir, vec3 wave_normal, float inverse_ior, float water_height, float sky,
                         int linear_steps, int refine_steps) {
    vec3 refract_dir = wl_refracted_down(eye_dir, wave_normal, inverse_ior);
    vec4 clip_step = view_proj * vec4(weight * refract_dir, 0.0);
    float path_here = texture(refraction_path, wl_clip_to_uv(view_clip)).a;
    vec2 hit = wl_distance_map_search(refraction_path, view_clip, clip_step, surface_point, refract_dir, path_here,
                                      water_height, sky, linear_steps, refine_steps);
    float floor_t = wl_depth_of_path(surface_point, path_here) / -refract_dir.y;
    float t_hit = hit.y > 0.5 ? hit.x : floor_t;
    return vec3(wl_clip_to_uv(view_clip + t_hit * clip_step), t_hit);
}

// ---------------------------------------------------------------------------
// Filtered waves, after LEAN mapping (Olano and Baker 2010): a map of the
// slopes' moments m = (dh/dx, dh/dz, (dh/dx)^2, (dh/dz)^2), mipmapped and
// read through a trilinear sampler, holds at every level the footprint's
// mean slope (xy) and mean squared slopes (zw), from which the slopes'
// variance follows. The cross moment is not kept: the slope lobe is taken
// to be aligned with x and z.

// The normal of the mean slope, unit: N' = normalize(-m.x, 1, -m.y).
vec3 wl_mean_slope_normal(vec4 moments) { return normalize(vec3(-moments.x, 1.0, -moments.y)); }

// The slopes' variance along x and along z, kept off negative values that
// rounding of the moments can give where the footprint is one texel.
vec2 wl_slope_variance(vec4 moments) { return max(moments.zw - moments.xy * moments.xy, vec2(0.0)); }

// The slopes' variance along the eye's horizontal direction, the tilt that
// changes the incidence angle to first order (the other only to second);
// looking straight down, the mean of the two. Without a branch: the mean
// is blended in with a weight of 1e-12 of the horizontal part's square.
float wl_slope_variance_along(vec2 variance, vec3 eye_dir) {
    vec2 along = eye_dir.xz * eye_dir.xz;
    return (dot(along, variance) + 0.5e-12 * (variance.x + variance.y)) / (along.x + along.y + 1e-12);
}

// R' with the mean slope moved by one standard deviation along x (axis 0)
// or z (axis 1): an axis of the slope lobe. A ray that dips into the water
// counts as mirrored back up, as the reference takes it (it meets the
// water again at a grazing angle), not as one shooting across the map.
vec3 wl_lobe_ray(vec3 eye_dir, vec4 moments, int axis) {
    vec2 slope = moments.xy + (axis == 0 ? vec2(1.0, 0.0) : vec2(0.0, 1.0)) * sqrt(wl_slope_variance(moments));
    vec3 ray = reflect(eye_dir, normalize(vec3(-slope.x, 1.0, -slope.y)));
    return vec3(ray.x, abs(ray.y), ray.z);
}

// The mip level of the reflection map at which a lookup is blurred by the
// slope lobe as well as by the pixel's footprint. The lobe's axes in the
// map are where DBS would look with the mean slope moved by one standard
// deviation along x and along z, at the distance t (d at P); they are
// added to the footprint as variances. A level's bilinear read spreads a
// texel of level 0 over a standard deviation of about 2^(lod - 1) texels,
// so lod = log2(2 sqrt(footprint^2 / 4 + lobe^2)), at least 0.
// footprint_texels2: the squared length, in level-0 texels, of the longer
// screen derivative of the unperturbed coordinate; map_size: level 0's
// size in texels.
float wl_reflection_lod(mat4 reflection_view_proj, vec4 reflection_clip, float weight, vec3 eye_dir, vec4 moments,
                        float t, float footprint_texels2, vec2 map_size) {
    vec2 centre = wl_reflection_along(reflection_view_proj, reflection_clip, weight,
                                      reflect(eye_dir, wl_mean_slope_normal(moments)), t);
    vec2 lobe_x = (wl_reflection_along(reflection_view_proj, reflection_clip, weight, wl_lobe_ray(eye_dir, moments, 0),
                                       t) - centre) * map_size;
    vec2 lobe_z = (wl_reflection_along(reflection_view_proj, reflection_clip, weight, wl_lobe_ray(eye_dir, moments, 1),
                                       t) - centre) * map_size;
    float lobe2 = dot(lobe_x, lobe_x) + dot(lobe_z, lobe_z);
    return 0.5 * log2(max(footprint_texels2 + 4.0 * lobe2, 1.0));
}

// The gradients to read the reflection map's colour through a mip chain
// with (textureGrad, best with an anisotropic sampler), so that the read
// is blurred by the slope lobe as well as by the pixel's footprint. The
// lobe's axes are where DBS would look with the mean slope moved by one
// standard deviation along x and along z, at the distance t (d at P). They
// are added to the footprint as covariances, C = du du' + dv dv' +
// 4 (lx lx' + lz lz'): a footprint's gradient g filters with a standard
// deviation of about |g| / 2, so a lobe of standard deviation l counts as
// a gradient 2 l. Returned: C's principal axes, each as long as the square
// root of its variance, xy the major and zw the minor, in map uv. du, dv:
// the screen derivatives of the unperturbed coordinate uv(P), which do
// not jump where the lookup does.
vec4 wl_reflection_gradients(mat4 reflection_view_proj, vec4 reflection_clip, float weight, vec3 eye_dir,
                             vec4 moments, float t, vec2 du, vec2 dv) {
    vec2 centre = wl_reflection_along(reflection_view_proj, reflection_clip, weight,
                                      reflect(eye_dir, wl_mean_slope_normal(moments)), t);
    vec2 lx = wl_reflection_along(reflection_view_proj, reflection_clip, weight, wl_lobe_ray(eye_dir, moments, 0), t) -
              centre;
    vec2 lz = wl_reflection_along(reflection_view_proj, reflection_clip, weight, wl_lobe_ray(eye_dir, moments, 1), t) -
              centre;
    float a = du.x * du.x + dv.x * dv.x + 4.0 * (lx.x * lx.x + lz.x * lz.x);
    float b = du.x * du.y + dv.x * dv.y + 4.0 * (lx.x * lx.y + lz.x * lz.y);
    float c = du.y * du.y + dv.y * dv.y + 4.0 * (lx.y * lx.y + lz.y * lz.y);
    float mean = 0.5 * (a + c);
    float spread = sqrt(0.25 * (a - c) * (a - c) + b * b);
    float major = mean + spread;
    float minor = max(mean - spread, 0.0);
    // The major axis: (b, major - a) or (major - c, b), the longer of the
    // two (they are parallel; one vanishes where C is diagonal).
    vec2 e1 = vec2(b, major - a);
    vec2 e2 = vec2(major - c, b);
    vec2 axis = dot(e1, e1) >= dot(e2, e2) ? e1 : e2;
    float length2 = dot(axis, axis);
    axis = length2 > 0.0 ? axis * inversesqrt(length2) : vec2(1.0, 0.0);
    return vec4(axis * sqrt(major), vec2(-axis.y, axis.x) * sqrt(minor));
}

// ---------------------------------------------------------------------------
// The sun's glint, after Cox and Munk (1954) as Bruneton, Neyret and
// Holzschuch (2010) shade it. The slopes under a pixel are taken to be
// Gaussian, of mean mean_slope and variance `variance` along x and z. The
// sun, the unit direction to_sun, is mirrored to the eye (to_eye, unit) by
// the facets whose normal is the half vector H = normalize(V + L), and the
// radiance is E F(V.H) p(slope of H) G / (4 H.y^4 V.y), with Smith's
// shadowing of Gaussian slopes G = 1 / (1 + Lambda(V) + Lambda(L)). E is
// the sun's irradiance and F the Fresnel reflectance, which the caller
// multiplies in (the water shader reads F from the Fresnel table at V.H).
// Straight code, no branches: finite for every pair of directions, zero
// where the sun is below the horizon.

// The least slope variance of the lobe, per axis: a uniform disc of the
// sky's sun (an angular radius of 0.0095 rad, lib/sky.glsl) is mirrored by
// facets spread over half its angle, a variance of (0.0095 / 2)^2 / 4.
const float WL_MIN_GLINT_VARIANCE = 5.6e-6;

// The most the lobe can give: no spread of facets reflects more than a
// mirror, which shows the sun's radiance E / Omega, Omega the sky's sun
// disc's solid angle, 2 pi (1 - cos 0.0095) = 2.83e-4 sr. It bounds the
// glint where a light wind leaves the lobe at its floor and the view
// grazes (without it, over 1e6 times E: past a half-float target's range).
const float WL_MAX_GLINT_LOBE = 3530.0;

// erfc(x) for x >= 0 (Abramowitz and Stegun 7.1.26, within 1.5e-7).
float wl_erfc(float x) {
    float t = 1.0 / (1.0 + 0.3275911 * x);
    return t * (0.254829592 + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429)))) *
           exp(-x * x);
}

// mu Lambda(mu): Smith's Lambda for Gaussian slopes of variance var along
// the direction, times the direction's cosine to the vertical mu, which
// stays finite as mu goes to 0. Lambda = (exp(-nu^2) / (nu sqrt(pi)) -
// erfc(nu)) / 2 with nu = mu / (sin sqrt(2 var)), and mu / nu = sin sqrt(2 var).
float wl_cos_times_smith_lambda(float mu, float var) {
    float spread = sqrt(max(1.0 - mu * mu, 0.0)) * sqrt(2.0 * var);
    float nu = min(mu / max(spread, 1e-20), 1e4);
    return 0.5 * (spread * exp(-nu * nu) * 0.56418958 - mu * wl_erfc(nu));
}

// The glint's half vector H, both directions kept above the horizontal so
// that it never vanishes; F is read at V.H.
vec3 wl_glint_half_vector(vec3 to_eye, vec3 to_sun) {
    return normalize(vec3(to_eye.x + to_sun.x, max(to_eye.y, 0.0) + max(to_sun.y, 1e-6), to_eye.z + to_sun.z));
}

// The glint's radiance over E F (see above).
float wl_sun_glint(vec3 to_eye, vec3 to_sun, vec2 mean_slope, vec2 variance) {
    vec2 var = max(variance, vec2(WL_MIN_GLINT_VARIANCE));
    // Both kept above the horizontal, so that H never vanishes.
    float vy = max(to_eye.y, 0.0);
    float ly = max(to_sun.y, 1e-6);
    vec3 h = wl_glint_half_vector(to_eye, to_sun);
    float hy = max(h.y, 1e-4);
    vec2 off = -h.xz / hy - mean_slope;
    float density = exp(-0.5 * dot(off * off, 1.0 / var)) / (6.2831853 * sqrt(var.x * var.y));
    float shadowed = vy + wl_cos_times_smith_lambda(vy, wl_slope_variance_along(var, to_eye)) +
                     vy * wl_cos_times_smith_lambda(ly, wl_slope_variance_along(var, to_sun)) / ly;
    float hy2 = hy * hy;
    return step(1e-6, to_sun.y) * min(density / (4.0 * hy2 * hy2 * max(shadowed, 1e-30)), WL_MAX_GLINT_LOBE);
}

#endif  // WL_LOOKUP_GLSL
