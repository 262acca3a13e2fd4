#version 450
// The sky where no geometry was drawn. MIRRORED: in the reflection map, the
// direction of a pixel is mirrored back into the real sky and alpha holds
// d_sky, the distance the water shader reads as "sky".
#include "lib/frame.glsl"
#include "lib/sky.glsl"

layout(location = 0) in vec2 in_ndc;
layout(location = 0) out vec4 out_colour;

void main() {
#if defined(MIRRORED)
    vec4 near = frame.inverse_reflection_view_proj * vec4(in_ndc, 1.0, 1.0);
    vec3 dir = near.xyz / near.w;
    out_colour = vec4(sky_radiance(vec3(dir.x, -dir.y, dir.z)), sky_distance());
#else
    vec4 near = frame.inverse_view_proj * vec4(in_ndc, 1.0, 1.0);
    out_colour = vec4(sky_radiance(near.xyz / near.w), 1.0);
#endif
}
