// The optics of docs/DESIGN.md, once in GLSL. The same functions are in
// crates/scene/src/optics.rs; tests run these on the GPU and compare. Most of them, and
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

// The reflectance averaged over Gaussian slopes of standard deviation sigma
// on each axis about a mean normal that makes cos_alpha with the direction
// to the eye: the Fresnel term of a footprint of filtered waves. Each slope
// s is weighted by its probability alone: the water is a flat plane with
// normals in a map, so every slope covers the same share of the footprint
// whatever the eye's angle (there are no facets to foreshorten or hide).
// Gauss-Hermite quadrature of 8 points per axis; a slope that turns the
// normal from the eye counts as grazing (reflectance 1), as the lookup's
// clamp at cos 0 does.
const float WL_HERMITE_X[4] = float[4](0.38118699, 1.15719371, 1.98165676, 2.93063742);
const float WL_HERMITE_W[4] = float[4](0.66114701, 0.20780233, 0.01707798, 0.00019960);
float mean_fresnel_reflectance(float cos_alpha, float sigma, float n1, float n2) {
    float c = clamp(cos_alpha, 0.0, 1.0);
    if (sigma <= 0.0) return fresnel_reflectance(c, n1, n2);
    vec3 to_eye = vec3(sqrt(1.0 - c * c), c, 0.0);
    float sum = 0.0;
    for (int i = 0; i < 8; ++i) {
        float sx = (i < 4 ? -1.0 : 1.0) * WL_HERMITE_X[i % 4] * sqrt(2.0) * sigma;
        for (int j = 0; j < 8; ++j) {
            float sz = (j < 4 ? -1.0 : 1.0) * WL_HERMITE_X[j % 4] * sqrt(2.0) * sigma;
            vec3 n = normalize(vec3(-sx, 1.0, -sz));
            sum += WL_HERMITE_W[i % 4] * WL_HERMITE_W[j % 4] * fresnel_reflectance(dot(to_eye, n), n1, n2);
        }
    }
    // The weights sum to sqrt(pi) per axis.
    return sum / 3.14159265;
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
