#version 450
// Scene geometry for the three passes that draw it:
//   PASS_MAIN        the scene as the camera sees it;
//   PASS_REFLECTION  mirrored in the water plane, only what stands above it;
//   PASS_REFRACTION  only what lies below the water plane.
#include "lib/frame.glsl"
#include "lib/optics.glsl"

layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 texcoord;
layout(location = 3) in vec3 vertex_colour;  // linear; white without vertex colours

layout(push_constant) uniform Draw {
    mat4 model;          // object to eye-relative world
    mat3 normal_matrix;  // inverse transpose of the model's linear part
    vec4 colour;         // rgb: albedo, a: 1 when textured + 2 when unlit
} draw;

layout(location = 0) out vec3 out_position;  // eye-relative; mirrored in the reflection pass
layout(location = 1) out vec3 out_normal;    // world normal (of the real, unmirrored surface)
layout(location = 2) out vec2 out_texcoord;
layout(location = 3) out vec3 out_vertex_colour;

#if defined(PASS_REFLECTION) || defined(PASS_REFRACTION)
out gl_PerVertex { vec4 gl_Position; float gl_ClipDistance[1]; };
#endif

void main() {
    vec3 world = (draw.model * vec4(position, 1.0)).xyz;
    out_normal = draw.normal_matrix * normal;
    out_texcoord = texcoord;
    out_vertex_colour = vertex_colour;
#if defined(PASS_REFLECTION)
    // The clip plane keeps what stands above the water; M mirrors it below.
    // Over displaced water it stays the rest plane, as the paper's: keeping
    // what stands above the lowest trough instead put the objects' wet
    // parts into the map, which the lookups then read around every water
    // line (measured on harbor-swell: docs/measurements-2026-12-17.md).
    gl_ClipDistance[0] = world.y - water_height();
    vec3 mirrored = wl_mirror_point(world, water_height());
    out_position = mirrored;
    gl_Position = frame.reflection_view_proj * vec4(mirrored, 1.0);
#elif defined(PASS_REFRACTION)
    // Over displaced water this too stays the rest plane: keeping what is
    // under the highest crest instead put the objects' dry parts into the
    // map, seen through every trough before them (the same measurement).
    gl_ClipDistance[0] = water_height() - world.y;
    out_position = world;
    gl_Position = frame.view_proj * vec4(world, 1.0);
#else
    out_position = world;
    gl_Position = frame.view_proj * vec4(world, 1.0);
#endif
}
