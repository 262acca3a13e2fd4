#version 450
// The window's picture: a rectangle of the renderer's linear colour target,
// exposed and tone mapped as the scene asks (lib/picture.glsl, as
// crates/scene/src/picture.rs does it for the PNG output) and encoded to 8-bit sRGB
// exactly as the PNG output encodes it (crates/scene/src/picture.rs `srgb8`: the sRGB
// curve, then the nearest of the 256 levels), into an RGBA8 image that is
// blitted to the swapchain unchanged.
// A blit to an sRGB swapchain would encode too, but with the driver's own
// approximation, which on lavapipe left values one level off (measured:
// docs/measurements-2026-12-16.md, "The window").
#include "lib/picture.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D colour;
layout(set = 0, binding = 1, rgba8) uniform writeonly image2D encoded;
layout(push_constant) uniform Encode {
    ivec4 rect;     // x, y, width, height
    vec4 picture;   // x: the exposure's multiplier, y: the tone mapping (0 clamp, 1 ACES)
} p;

float srgb8(float linear) {
    float c = clamp(linear, 0.0, 1.0);
    float s = c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
    return floor(s * 255.0 + 0.5) / 255.0;
}

void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    if (q.x >= p.rect.z || q.y >= p.rect.w) return;
    ivec2 at = p.rect.xy + q;
    vec3 c = wl_picture(texelFetch(colour, at, 0).rgb, p.picture.x, p.picture.y);
    imageStore(encoded, at, vec4(srgb8(c.r), srgb8(c.g), srgb8(c.b), 1.0));
}
