#version 450
// The sky where no geometry was drawn. MIRRORED: in the reflection map,
// alpha holds d_sky, the distance the water shader reads as "sky".
#include "lib/frame.glsl"
#include "lib/sky.glsl"

layout(location = 0) noperspective in vec3 in_direction;
layout(location = 0) out vec4 out_colour;

void main() {
#if defined(MIRRORED)
    out_colour = vec4(sky_radiance(in_direction, 1.0 - frame.sun_colour.w), sky_distance());
#else
    out_colour = vec4(sky_radiance(in_direction, 1.0), 1.0);
#endif
}
