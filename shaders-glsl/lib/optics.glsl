// The optics of docs/DESIGN.md, once in GLSL. The same functions are in
// src/optics.rs; tests run these on the GPU and compare. Most of them, and
// every lookup, are the portable include's (lib/waterline_lookup.glsl, wl_
// before the Rust name); the rest, which no lookup needs, are here.
#include "lib/waterline_lookup.glsl"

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

// The paper's approximated points, for the tests (the lookups project them
// without forming them: wl_reflection_dbs, wl_reflection_dbp).
// DBS: the hit along R' is as far as the hit along R.  AP = P + d R'.
vec3 dbs_approx_point(vec3 surface_point, vec3 reflect_dir, float mirror_distance) {
    return surface_point + mirror_distance * reflect_dir;
}

// DBP: AP = P + t R', t = wl_dbp_distance: where R' meets the vertical plane
// through P + d R facing the eye.
vec3 dbp_approx_point(vec3 surface_point, vec3 mirror_dir, vec3 reflect_dir, float mirror_distance, float sky) {
    return surface_point + wl_dbp_distance(mirror_dir, reflect_dir, mirror_distance, sky) * reflect_dir;
}
