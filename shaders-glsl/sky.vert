#version 450
// A full-screen triangle at the far plane (depth 0 with reverse Z).
layout(location = 0) out vec2 out_ndc;
void main() {
    vec2 ndc = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2) * 2.0 - 1.0;
    out_ndc = ndc;
    gl_Position = vec4(ndc, 0.0, 1.0);
}
