// Screen-space reflection (water.frag's METHOD_SSR and METHOD_SSR_DBS): a
// ray marched through the main view's depth buffer as McGuire and Mara
// (2014), "Efficient GPU Screen-Space Ray Tracing" (JCGT 3(4)), march it:
// a digital differential analyser in screen pixels along the ray's image,
// perspective-correct (1/w and t/w are linear in screen space, w the clip
// w), each depth texel taken as a surface `thickness` metres deep, one
// step of `stride` pixels at a time for at most `max_steps` steps, ending
// at the first pixel whose surface the ray passes behind.
//
// Conventions are lib/waterline_lookup.glsl's: eye-relative coordinates,
// Vulkan's clip space, uv = clip.xy / clip.w * 0.5 + 0.5. The depth is the
// main view's, reverse Z with an infinite far plane: a texel holds
// near / w, and 0 where nothing was drawn (the sky), which no ray passes
// behind. Such a projection's clip z is `near` for every point, which is
// how the march learns near from the matrix.
// Where McGuire and Mara leave it open: the segment ends where the ray
// leaves the screen (clipped to it before the march, as their later code
// does), at max_distance, or just in front of the near plane; the march
// starts one step away from the ray's origin, whose own texel shows what
// lies behind the water there (the part of an object under it), not
// what the ray meets.

struct SsrHit {
    bool hit;
    // The centre of the texel where the march stopped, in pixels.
    vec2 pixel;
    // The distance along dir from origin to the ray where it stopped, in metres.
    float t;
};

SsrHit ssr_trace(sampler2D depth, mat4 view_proj, vec3 origin, vec3 dir, float max_distance, float thickness,
                 float stride, int max_steps) {
    SsrHit result = SsrHit(false, vec2(0.0), 0.0);
    vec2 size = vec2(textureSize(depth, 0));
    vec4 h0 = view_proj * vec4(origin, 1.0);
    vec4 dh = view_proj * vec4(dir, 0.0);
    float near = h0.z;
    // In front of the near plane (with a margin) all the way.
    float t_end = max_distance;
    if (dh.w < 0.0) {
        t_end = min(t_end, (h0.w - 1.01 * near) / -dh.w);
    }
    if (!(t_end > 0.0) || !(h0.w > near)) {
        return result;
    }
    vec4 h1 = h0 + dh * t_end;
    float k0 = 1.0 / h0.w;
    float k1 = 1.0 / h1.w;
    vec2 p0 = clamp((h0.xy * k0 * 0.5 + 0.5) * size, vec2(0.0), size - 1e-3);
    vec2 p1 = (h1.xy * k1 * 0.5 + 0.5) * size;
    float q1 = t_end * k1;  // t / w at the end; 0 at the origin
    // Clip the segment to the screen: k and t / w are linear along it.
    vec2 delta = p1 - p0;
    float f = 1.0;
    for (int axis = 0; axis < 2; ++axis) {
        float hi = size[axis] - 1e-3;
        if (p1[axis] > hi) f = min(f, (hi - p0[axis]) / delta[axis]);
        if (p1[axis] < 0.0) f = min(f, -p0[axis] / delta[axis]);
    }
    f = max(f, 0.0);
    p1 = p0 + delta * f;
    k1 = mix(k0, k1, f);
    q1 *= f;
    // A segment shorter than a pixel still takes one step.
    delta = p1 - p0;
    if (dot(delta, delta) < 1e-4) {
        delta += vec2(0.01);
    }
    // March along the longer axis.
    bool permute = abs(delta.x) < abs(delta.y);
    if (permute) {
        delta = delta.yx;
        p0 = p0.yx;
        p1 = p1.yx;
    }
    float step_dir = sign(delta.x);
    float inv_dx = step_dir / delta.x;
    vec2 dp = vec2(step_dir, delta.y * inv_dx) * stride;
    float dk = (k1 - k0) * inv_dx * stride;
    float dq = q1 * inv_dx * stride;
    float k_low = min(k0, k1);  // 1 / w never passes the segment's far end
    vec2 p = p0 + dp;
    float k = k0 + dk;
    float q = dq;
    float end = p1.x * step_dir;
    // The ray's w over each step's pixel, from half a step before it to
    // half a step after (McGuire and Mara's pixels as solid voxels).
    float previous_w = 1.0 / (k0 + 0.5 * dk);
    ivec2 last_texel = ivec2(size) - 1;
    for (int i = 0; i < max_steps; ++i) {
        if (p.x * step_dir > end) {
            break;
        }
        float w_min = previous_w;
        float w_max = 1.0 / max(k + 0.5 * dk, k_low);
        previous_w = w_max;
        if (w_min > w_max) {
            float swap = w_min;
            w_min = w_max;
            w_max = swap;
        }
        vec2 pixel = permute ? p.yx : p;
        float scene_depth = texelFetch(depth, clamp(ivec2(pixel), ivec2(0), last_texel), 0).r;
        if (scene_depth > 0.0) {
            float scene_w = near / scene_depth;
            if (w_max >= scene_w && w_min <= scene_w + thickness) {
                result = SsrHit(true, floor(pixel) + 0.5, q / k);
                break;
            }
        }
        p += dp;
        k += dk;
        q += dq;
    }
    return result;
}
