#version 450
// The benchmark's floor: the same passes, targets and draws as a real frame,
// with a constant-output fragment shader, so that what remains is the cost of
// rasterising the work on this device.
layout(location = 0) out vec4 out_colour;
void main() { out_colour = vec4(0.5, 0.5, 0.5, 1.0); }
