#version 450
#extension GL_EXT_control_flow_attributes : require
// The water surface, per pixel (paper section 4, "render the water surface").
// One METHOD_* macro picks where the reflection is looked up. The paper's
// three (METHOD_TYPICAL, METHOD_DBS, METHOD_DBP) stay within what shader
// model 2 allowed: no loops, no branches, six texture reads at most two
// dependent levels deep. The refined lookups (METHOD_DBS_ITERATIVE with
// ITERATIONS, METHOD_SECANT with LINEAR_STEPS and REFINE_STEPS,
// METHOD_ADAPTIVE with those and ADAPTIVE_THRESHOLD, METHOD_MARCH with
// the MARCH_* constants) loop and need shader model 3; METHOD_DIRECTION
// and METHOD_GLOBAL are the lookups of public engines (distance at
// infinity; one distance for the scene).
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

const float FRESNEL_TABLE_SIZE = 256.0;

// uv(AP) for AP = P + t dir: Pr V M AP = Pr V P + t Pr V M dir. The clip
// position of P comes interpolated from the vertex shader (times W); only
// a direction is projected per pixel.
vec2 reflection_uv_along(vec3 dir, float t) {
    return clip_to_uv(in_reflection_clip + frame.reflection_view_proj * vec4(mirror_direction(dir) * (t * in_eye_vector.w), 0.0));
}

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
        vec3 inv = safe_inverse_direction(dir);
#define ADD_MOVED(n) span = add_to_span(span, standing_box_interval(surface_point, inv, frame.moved_box[n], frame.moved_top[n]));
        ADD_MOVED(0) ADD_MOVED(1) ADD_MOVED(2) ADD_MOVED(3)
    }
    return span;
}

// The march: R' walked through the reflection map in steps measured in map
// pixels. The ray P + t R', mirrored, is C(t) = C0 + t D in the map's clip
// space; its image is a straight segment from uv(P) to uv(P + T R'), and a
// point a fraction s along that segment (in map pixels) is, by
// perspective-correct interpolation (t/w and 1/w are linear in s),
//   t(s) = s T w0 / ((1 - s) wT + s w0).
// uv is linear in s, so the lookup's coordinate is taken from s directly.
struct MapRay {
    vec3 mirrored_point;      // M(P)
    vec3 mirrored_dir;        // M(R')
    float far_t;              // T: the end of the segment along R'
    float w0;                 // C(0).w
    float far_w;              // C(T).w
    float begin_s;            // where R' first enters a box around the reflected geometry
    float end_s;              // where it leaves the map or the last box, a pixel on
    bool meets_a_box;         // false: R' meets nothing the map shows
    float last_s;             // a pixel past where R' leaves the last box
    float px;                 // one map pixel, in s
    vec2 map_size;
    vec2 start_px;            // uv_start in map pixels
    vec2 delta_px;            // uv_end - uv_start in map pixels
};

float map_ray_t(MapRay ray, float s) { return segment_t(s, ray.far_t, ray.w0, ray.far_w); }
float map_ray_s(MapRay ray, float t) { return segment_s(t, ray.far_t, ray.w0, ray.far_w); }

MapRay map_ray(vec3 surface_point, vec3 reflect_dir) {
    MapRay ray;
    ray.mirrored_point = mirror_point(surface_point, water_height());
    ray.mirrored_dir = mirror_direction(reflect_dir);
    vec4 c0 = in_reflection_clip / in_eye_vector.w;
    vec4 dir = frame.reflection_view_proj * vec4(ray.mirrored_dir, 0.0);
    // A ray turning towards the mirrored eye's back plane ends where its w
    // has fallen to half of P's (w must stay positive); otherwise at the sky
    // distance.
    ray.far_t = dir.w < 0.0 ? min(sky_distance(), 0.5 * c0.w / -dir.w) : sky_distance();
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
    // And to the boxes around what the map shows.
    vec2 span = march_span(surface_point, reflect_dir);
    ray.meets_a_box = span.x <= span.y;
    ray.begin_s = ray.meets_a_box ? map_ray_s(ray, min(span.x, ray.far_t)) : 1.0;
    ray.last_s = map_ray_s(ray, min(span.y, ray.far_t)) + ray.px;
    ray.end_s = ray.meets_a_box ? clamp(min(min(exit.x, exit.y), ray.last_s), 0.0, 1.0) : 0.0;
    return ray;
}

// g(s): the map's distance where the ray point at s shows, minus that
// point's own distance beyond the plane r(s): positive while the ray is in
// front of what the map shows, negative once it has passed behind it. The
// sky is behind every ray point (d_sky is only where the map holds
// nothing). Returns (g, r).
vec2 map_ray_residual(MapRay ray, float s) {
    vec2 texel = clamp(ray.start_px + s * ray.delta_px, vec2(0.0), ray.map_size - 1.0);
    float shown = texelFetch(reflection_distance, ivec2(texel), 0).a;
    float own = distance_beyond_plane(ray.mirrored_point + map_ray_t(ray, s) * ray.mirrored_dir, water_height());
    return vec2(shown >= 0.999 * sky_distance() ? sky_distance() : shown - own, own);
}

// The march's states.
const int IN_FRONT = 0;  // marching; the ray is in front of what the map shows
const int HALVING = 1;   // a crossing is bracketed and being halved
const int BEHIND = 2;    // marching behind a nearer surface whose edge the ray passed
const int HIT = 3;       // the crossing is found
const int MISSED = 4;    // the segment ended without one

// The first crossing of g along R' (docs/DESIGN.md, "The march"), as s
// along the segment: from DBS's guess, or where R sees the sky from where
// R' enters the first box, in steps of one map pixel doubling up to
// MARCH_STEP_PX, until a pixel past the last box. A bracket is halved to
// MARCH_BRACKET_PX; it is a hit only if the surface behind it is no nearer
// than the ray before it, else the ray passed an object's edge and marches
// on behind it. A secant step closes a hit; without one, DBS's d stands.
// One loop does the marching and the halving, with little state: a SIMD
// rasteriser runs its body for a whole group of pixels at once.
float march(MapRay ray, float mirror_distance) {
    float px = ray.px;
    bool sky_assumed = mirror_distance >= 0.999 * sky_distance();
    float dbs_s = map_ray_s(ray, min(mirror_distance, ray.far_t));
    // The last point in front of the map's surface (s, g, the ray's own r)
    // and the first behind it (s, g, the map's d there). Before the first
    // box the ray meets nothing, so the front starts a pixel before it.
    float first_s = max(ray.begin_s - px, 0.0);
    float front_s = first_s, front_g = mirror_distance;
    float front_r = distance_beyond_plane(ray.mirrored_point + map_ray_t(ray, first_s) * ray.mirrored_dir, water_height());
    float back_s = 0.0, back_g = 0.0, back_d = 0.0;
    // The march: the guess first (a zero step; if it lies before the first
    // box, that box's start), then steps from a pixel up.
    float s = sky_assumed ? first_s : max(min(dbs_s, ray.end_s), first_s);
    float step_s = sky_assumed ? px : 0.0;
    int state = ray.end_s > 0.0 ? IN_FRONT : MISSED;
    for (int i = 0; i < MARCH_MAX_ITERATIONS && state < HIT; ++i) {
        bool halving = state == HALVING;
        float s_next = halving ? 0.5 * (front_s + back_s) : min(s + step_s, ray.end_s);
        vec2 g = map_ray_residual(ray, s_next);
        bool behind = g.x < 0.0;
        bool to_back = behind && state != BEHIND;
        back_s = to_back ? s_next : back_s;
        back_g = to_back ? g.x : back_g;
        back_d = to_back ? g.x + g.y : back_d;
        front_s = behind ? front_s : s_next;
        front_g = behind ? front_g : g.x;
        front_r = behind ? front_r : g.y;
        s = halving ? s : s_next;
        step_s = halving ? step_s : clamp(2.0 * step_s, px, MARCH_STEP_PX * px);
        state = behind ? (state == IN_FRONT ? HALVING : state) : (state == BEHIND ? IN_FRONT : state);
        bool narrow = state == HALVING && back_s - front_s <= MARCH_BRACKET_PX * px;
        bool through = back_d >= front_r * (1.0 - MARCH_DEPTH_TOLERANCE);
        state = narrow ? (through ? HIT : BEHIND) : state;
        s = narrow && !through ? back_s : s;
        state = state != HIT && state != HALVING && s >= ray.end_s ? MISSED : state;
    }
    // Out of iterations while halving: the bracket stands if it passes the
    // same depth test.
    bool through = back_d >= front_r * (1.0 - MARCH_DEPTH_TOLERANCE);
    bool hit = state == HIT || (state == HALVING && through);
    // front_g >= 0 > back_g: the secant point lies inside the bracket (in s,
    // unlike secant_step's in t). Against the sky front_g is d_sky and the
    // point is the far end.
    float s_hit = front_s + (back_s - front_s) * front_g / max(front_g - back_g, 1e-20);
    return hit ? s_hit : (ray.meets_a_box ? dbs_s : 1.0);
}
#endif

#if defined(METHOD_SECANT) || defined(METHOD_ADAPTIVE)
// g(t): the map's distance at uv minus the ray point's own distance beyond the plane.
float secant_residual(vec3 surface_point, vec3 reflect_dir, float t, vec2 uv) {
    vec3 ray_point = surface_point + t * reflect_dir;
    return texture(reflection_distance, uv).a - distance_beyond_plane(mirror_point(ray_point, water_height()), water_height());
}
#endif

void main() {
#if defined(METHOD_MARCH) || defined(METHOD_SECANT) || defined(METHOD_ADAPTIVE)
    vec3 surface_point = in_eye_vector.xyz / in_eye_vector.w;
#endif
    vec3 eye_dir = normalize(in_eye_vector.xyz);
    vec3 wave_normal = normalize(textureProj(normal_map, in_wave_uv).xyz);
    vec3 mirror_dir = mirror_direction(eye_dir);         // R = reflect(E, N)
    vec3 reflect_dir = reflect(eye_dir, wave_normal);     // R' = reflect(E, N')

    // The perturbed reflection lookup.
    vec2 uv0 = clip_to_uv(in_reflection_clip);
    float mirror_distance = texture(reflection_distance, uv0).a;  // d, from the alpha channel
#if defined(METHOD_TYPICAL)
    vec2 reflection_uv = typical_uv(uv0, wave_normal, frame.typical_k);
#elif defined(METHOD_DIRECTION)
    // The distance taken as infinite: only the direction of R' matters.
    vec2 reflection_uv = clip_to_uv(frame.reflection_view_proj * vec4(mirror_direction(reflect_dir), 0.0));
#elif defined(METHOD_DBS)
    // AP = P + d R' (dbs_approx_point).
    vec2 reflection_uv = reflection_uv_along(reflect_dir, mirror_distance);
#elif defined(METHOD_GLOBAL)
    // One distance for the whole scene (frame.global_distance).
    vec2 reflection_uv = reflection_uv_along(reflect_dir, frame.global_distance);
#elif defined(METHOD_DBP)
    // AP = P + t R' (dbp_approx_point).
    vec2 reflection_uv = reflection_uv_along(reflect_dir, dbp_distance(mirror_dir, reflect_dir, mirror_distance, sky_distance()));
#elif defined(METHOD_DBS_ITERATIVE)
    // d_{i+1} = alpha(uv_i): re-read the distance where the last guess landed.
    float t = mirror_distance;
    vec2 reflection_uv = reflection_uv_along(reflect_dir, t);
    // Unrolled: a fixed number of re-reads is a chain of dependent reads,
    // not a loop (1 and 2 iterations fit shader model 2's four levels).
    [[unroll]] for (int i = 0; i < ITERATIONS; ++i) {
        t = texture(reflection_distance, reflection_uv).a;
        reflection_uv = reflection_uv_along(reflect_dir, t);
    }
#elif defined(METHOD_MARCH)
    MapRay ray = map_ray(surface_point, reflect_dir);
    vec2 reflection_uv = (ray.start_px + march(ray, mirror_distance) * ray.delta_px) / ray.map_size;
#elif defined(METHOD_SECANT) || defined(METHOD_ADAPTIVE)
    // Root of g(t) = d_map(uv(P + t R')) - d(P + t R'): the distance the map
    // holds where the ray point shows, minus the ray point's own distance
    // beyond the plane; zero where R' meets the surface the map shows,
    // positive before it. As GPU Gems 3 chapter 17 searches distance maps: a
    // linear search along the ray for the first sign change, then a
    // refinement inside that bracket.
    vec2 reflection_uv = reflection_uv_along(reflect_dir, mirror_distance);
#if defined(METHOD_ADAPTIVE)
    // Refine only where DBS is in doubt: the paper's error estimate (the
    // distance found at the DBS point differs from the one DBS assumed), or
    // probes along R' around the scene's median distance (frame.global_distance)
    // that find geometry nearer than DBS assumed, as where R sees the sky but
    // R' meets a nearby object: there the DBS point lands in the sky and its
    // own estimate cannot tell.
    // Where R sees the sky, DBS is consistent when its point shows sky too.
    float dbs_residual = secant_residual(surface_point, reflect_dir, mirror_distance, reflection_uv);
    bool sky_assumed = mirror_distance >= 0.999 * sky_distance();
    bool sky_found = texture(reflection_distance, reflection_uv).a >= 0.999 * sky_distance();
    bool doubtful = sky_assumed ? !sky_found : abs(dbs_residual) > ADAPTIVE_THRESHOLD * max(mirror_distance, 0.05);
    // Probes at a fifth of, at, and at five times the scene's median distance.
    [[unroll]] for (int i = 0; i < 3; ++i) {
        float probe = frame.global_distance * (i == 0 ? 0.2 : (i == 1 ? 1.0 : 5.0));
        float probe_residual = secant_residual(surface_point, reflect_dir, probe, reflection_uv_along(reflect_dir, probe));
        doubtful = doubtful || (probe < mirror_distance && probe_residual < 0.0);
    }
    if (doubtful)
#endif
    {
        // The linear search: LINEAR_STEPS geometric steps from d_sky / 10^4
        // to d_sky, keeping the last point before the first sign change (t0)
        // and the first point after it (t1).
        float t0 = 0.0;
        float g0 = mirror_distance;
        float t1 = sky_distance();
        float g1 = -1.0;
        bool found = false;
        float ratio = pow(1.0e4, 1.0 / float(LINEAR_STEPS));
        float t = sky_distance() * 1.0e-4;
        for (int i = 0; i < LINEAR_STEPS; ++i) {
            float g = secant_residual(surface_point, reflect_dir, t, reflection_uv_along(reflect_dir, t));
            bool crossing = !found && g < 0.0;
            t1 = crossing ? t : t1;
            g1 = crossing ? g : g1;
            found = found || crossing;
            t0 = found ? t0 : t;
            g0 = found ? g0 : g;
            t *= ratio;
        }
        // Refinement: halve the bracket (in log t, as the steps are
        // geometric; g jumps where the map goes from sky to an object, where
        // a secant step would barely move), then one secant step inside it.
        for (int i = 0; i < REFINE_STEPS; ++i) {
            float tm = t0 > 0.0 ? sqrt(t0 * t1) : 0.5 * t1;
            float gm = secant_residual(surface_point, reflect_dir, tm, reflection_uv_along(reflect_dir, tm));
            bool before = gm > 0.0;
            t0 = before ? tm : t0;
            g0 = before ? gm : g0;
            t1 = before ? t1 : tm;
            g1 = before ? g1 : gm;
        }
        // Without a crossing (the ray passes a thin surface between two
        // steps, or misses everything), DBS's estimate stands.
        float t_hit = found ? secant_step(t0, g0, t1, g1, sky_distance()) : mirror_distance;
        reflection_uv = reflection_uv_along(reflect_dir, t_hit);
    }
#endif
    vec4 reflection = texture(reflection_map, reflection_uv);

#if defined(ANALYSIS)
    // The distance where the lookup landed, filtered as the colour is: it is
    // d_sky only where every tap the colour blends is sky, that is where the
    // pixel shows pure sky.
    out_colour = vec4(reflection_uv, reflection.a, mirror_distance);
#else
    // The refraction lookup: the underwater point along the straight eye ray
    // at path length s, moved by how much the wave turns the refracted ray
    // (the distance-based idea applied to s; it vanishes on flat water).
    vec2 refraction_uv0 = clip_to_uv(in_view_clip);
    float path0 = texture(refraction_path, refraction_uv0).a;
    vec3 bend = refract(eye_dir, wave_normal, frame.wave_params.z) - refract(eye_dir, vec3(0.0, 1.0, 0.0), frame.wave_params.z);
    // uv(P + s (E + T' - T)): the clip position of P + s E is (1 + s/|P|) times
    // P's (the same eye ray), plus the projected bend.
    vec4 refraction = texture(refraction_map, clip_to_uv(in_view_clip + frame.view_proj * vec4((path0 * in_eye_vector.w) * (eye_dir + bend), 0.0)));

    // Both Fresnel terms with one read, at the eye's incidence angle.
    float cos_alpha = clamp(dot(-eye_dir, wave_normal), 0.0, 1.0);
    vec2 fresnel = texture(fresnel_table, vec2((cos_alpha * (FRESNEL_TABLE_SIZE - 1.0) + 0.5) / FRESNEL_TABLE_SIZE, 0.5)).rg;

    // Exponential attenuation of the refracted light (the fog equation).
    float transmitted = exp(-frame.water_colour.a * refraction.a);
    vec3 underwater = mix(frame.water_colour.rgb, refraction.rgb, transmitted);

    out_colour = vec4(fresnel.r * reflection.rgb + fresnel.g * underwater, 1.0);
#endif
}
