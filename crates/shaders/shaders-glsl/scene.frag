#version 450
// Scene shading: albedo (colour times the vertex colour, optionally times a
// texture) lit by the sun and an ambient term, or unlit (glTF's
// KHR_materials_unlit: the albedo is the colour). DISTANCE_IN_ALPHA (the
// reflection and refraction maps) writes in alpha the distance from the
// water plane along the eye ray: d for the mirrored geometry, s for the
// underwater geometry.
#include "lib/frame.glsl"
#include "lib/optics.glsl"

layout(set = 1, binding = 0) uniform sampler2D albedo_texture;

layout(push_constant) uniform Draw {
    mat4 model;
    mat3 normal_matrix;
    vec4 colour;  // rgb: albedo, a: 1 when textured + 2 when unlit
} draw;

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_texcoord;
layout(location = 3) in vec3 in_vertex_colour;
layout(location = 0) out vec4 out_colour;

void main() {
    vec3 albedo = draw.colour.rgb * in_vertex_colour;
    float flags = draw.colour.a;
    bool unlit = flags > 1.5;
    if (flags - (unlit ? 2.0 : 0.0) > 0.5) {
        albedo *= texture(albedo_texture, in_texcoord).rgb;
    }
    vec3 n = normalize(in_normal);
    float sun = max(dot(n, frame.sun_direction.xyz), 0.0);
    vec3 colour = unlit ? albedo : albedo * (frame.ambient.rgb + frame.sun_colour.rgb * sun);
#if defined(DISTANCE_IN_ALPHA)
    out_colour = vec4(colour, wl_distance_beyond_plane(in_position, water_height()));
#else
    out_colour = vec4(colour, 1.0);
#endif
}
