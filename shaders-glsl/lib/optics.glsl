// The optics of docs/DESIGN.md, once in GLSL. The same functions are in
// src/optics.rs; tests run these on the GPU and compare.

// Distance from the water plane to `point` along the eye ray through it
// (eye at the origin, plane y = plane_height < 0, point below the plane).
// This is d for a mirrored point in the reflection map and s, the
// underwater path length, in the refraction map. A point that is not below
// the plane (clip-distance interpolation can put one a hair above) gets 0.
float distance_beyond_plane(vec3 point, float plane_height) {
    float below = min(point.y, plane_height);
    return length(point) * (1.0 - plane_height / below);
}

// M: mirror a point or a direction in the plane y = plane_height.
vec3 mirror_point(vec3 p, float plane_height) { return vec3(p.x, 2.0 * plane_height - p.y, p.z); }
vec3 mirror_direction(vec3 v) { return vec3(v.x, -v.y, v.z); }

// Projective texture coordinate of a clip-space position. A point behind the
// eye (w <= 0, possible for a perturbed ray) shows nowhere in the map: its
// coordinate is put far outside it, finite (a select, not a branch).
vec2 clip_to_uv(vec4 clip) {
    vec2 uv = clip.xy / max(clip.w, 1e-6) * 0.5 + 0.5;
    return clip.w > 1e-6 ? uv : vec2(-1.0e6);
}

// Exact unpolarised dielectric Fresnel reflectance for light arriving at
// cos_incidence from a medium n1 into a medium n2; 1 under total internal
// reflection. The denominators are kept off zero so grazing angles stay finite.
float fresnel_reflectance(float cos_incidence, float n1, float n2) {
    float cos_i = clamp(cos_incidence, 0.0, 1.0);
    float eta = n1 / n2;
    float sin_t2 = eta * eta * (1.0 - cos_i * cos_i);
    float cos_t = sqrt(max(1.0 - sin_t2, 0.0));
    float rs = (n1 * cos_i - n2 * cos_t) / max(n1 * cos_i + n2 * cos_t, 1e-20);
    float rp = (n2 * cos_i - n1 * cos_t) / max(n2 * cos_i + n1 * cos_t, 1e-20);
    float r = 0.5 * (rs * rs + rp * rp);
    return sin_t2 >= 1.0 ? 1.0 : min(r, 1.0);
}

// DBS: the hit along R' is as far as the hit along R.  AP = P + d R'.
vec3 dbs_approx_point(vec3 surface_point, vec3 reflect_dir, float mirror_distance) {
    return surface_point + mirror_distance * reflect_dir;
}

// DBP: intersect R' with the vertical plane through RP = P + d R whose normal
// is the horizontal part of R: AP = P + t R' with t = d (R.n) / (R'.n)
// (dbp_distance). The denominator is held at 1e-4 or more (R' parallel to
// the plane, or turning away from it), so t grows large but stays
// continuous and finite, and t is held at the sky distance. Looking
// straight down the plane is undefined and DBP falls back to DBS.
float dbp_distance(vec3 mirror_dir, vec3 reflect_dir, float mirror_distance, float sky) {
    float horizontal = length(mirror_dir.xz);
    vec3 n = vec3(mirror_dir.x, 0.0, mirror_dir.z) / max(horizontal, 1e-6);
    float along_mirror = dot(mirror_dir, n);
    float along_reflect = dot(reflect_dir, n);
    float t = mirror_distance * along_mirror / max(along_reflect, 1e-4);
    t = min(t, sky);
    return horizontal > 1e-3 ? t : mirror_distance;
}

vec3 dbp_approx_point(vec3 surface_point, vec3 mirror_dir, vec3 reflect_dir, float mirror_distance, float sky) {
    return surface_point + dbp_distance(mirror_dir, reflect_dir, mirror_distance, sky) * reflect_dir;
}

// Typical (Lombard 2004): a constant shift of the projective coordinate.
vec2 typical_uv(vec2 uv0, vec3 wave_normal, vec2 k) { return uv0 + k * wave_normal.xz; }

// The march's parameter (src/optics.rs `segment_t`): the point a fraction s
// along the reflected ray's image in the reflection map (uv(P) at 0,
// uv(P + far_t R') at 1, uniform in map pixels) lies t along R'.
// Perspective-correct: t/w and 1/w are linear in s, with w0 and far_w the
// clip w at the two ends.
float segment_t(float s, float far_t, float w0, float far_w) {
    return s * far_t * w0 / max((1.0 - s) * far_w + s * w0, 1e-20);
}

// The inverse: the fraction at which the point t along R' shows (two
// positive terms below for t in [0, far_t]: nothing cancels).
float segment_s(float t, float far_t, float w0, float far_w) {
    return t * far_w / max((far_t - t) * w0 + t * far_w, 1e-20);
}

// 1 / dir for a ray leaving the water, every component finite
// (src/optics.rs `safe_inverse_direction`): x and z under 1e-20 in size are
// taken as 1e-20, and y under 1e-20 (along or into the water) as 1e-20, a
// ray rising that slowly.
vec3 safe_inverse_direction(vec3 dir) {
    return 1.0 / vec3(abs(dir.x) > 1e-20 ? dir.x : 1e-20, dir.y > 1e-20 ? dir.y : 1e-20,
                      abs(dir.z) > 1e-20 ? dir.z : 1e-20);
}

// The part of the ray origin + t dir, t >= 0, from a point on the water
// (inv_dir = safe_inverse_direction(dir)) inside a box standing on the
// water, xz = (min x, min z, max x, max z) across, up to top
// (src/optics.rs `standing_box_interval`): the slab test less the floor's
// slab. (t_enter, t_exit), a miss where t_exit < t_enter.
vec2 standing_box_interval(vec3 origin, vec3 inv_dir, vec4 xz, float top) {
    vec2 a = (xz.xy - origin.xz) * inv_dir.xz;
    vec2 b = (xz.zw - origin.xz) * inv_dir.xz;
    vec2 near = min(a, b);
    vec2 far = max(a, b);
    return vec2(max(max(near.x, near.y), 0.0), min(min(far.x, far.y), (top - origin.y) * inv_dir.y));
}

// One secant step towards the root of g between (t0, g0) and (t1, g1), held
// within [0, sky]; where the two residuals are equal the step stays put.
float secant_step(float t0, float g0, float t1, float g1, float sky) {
    float slope = g1 - g0;
    float t = abs(slope) > 1e-6 ? t1 - g1 * (t1 - t0) / slope : t1;
    return clamp(t, 0.0, sky);
}
