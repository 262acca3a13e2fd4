#version 450
// A full-screen triangle at the far plane (depth 0 with reverse Z), with the
// eye-relative view direction of each corner. For a fixed depth the inverse
// projection is linear in screen position, so the direction interpolates
// exactly (without perspective division) and the fragment shader needs no
// matrix. MIRRORED: the reflection map's view, its directions mirrored back
// into the real sky.
#include "lib/frame.glsl"

layout(location = 0) noperspective out vec3 out_direction;

void main() {
    vec2 ndc = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2) * 2.0 - 1.0;
#if defined(MIRRORED)
    vec4 near = frame.inverse_reflection_view_proj * vec4(ndc, 1.0, 1.0);
    vec3 dir = near.xyz / near.w;
    out_direction = vec3(dir.x, -dir.y, dir.z);
#else
    vec4 near = frame.inverse_view_proj * vec4(ndc, 1.0, 1.0);
    out_direction = near.xyz / near.w;
#endif
    gl_Position = vec4(ndc, 0.0, 1.0);
}
