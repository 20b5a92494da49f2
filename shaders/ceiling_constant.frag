#version 460
// The simplest fragment shader (fill-rate and empty-fragment ceilings): a constant colour.
layout(location = 0) out vec4 out_color;

void main() { out_color = vec4(0.25, 0.5, 0.75, 1.0); }
