#version 460
#extension GL_GOOGLE_include_directive : require
// Ground plane y = 0: one quad of half extent ground_params.z centred under the camera's
// target, generated from gl_VertexIndex (6 vertices, no buffers).
#include "shared/render_layout.h"

layout(set = 0, binding = kBindingFrameUniforms) uniform FrameBlock { FrameUniforms frame; };
layout(location = 0) out vec3 out_world_pos;

void main() {
  const vec2 corners[6] = vec2[](vec2(-1, -1), vec2(-1, 1), vec2(1, 1), vec2(-1, -1), vec2(1, 1), vec2(1, -1));
  vec2 c = corners[gl_VertexIndex] * frame.ground_params.z;
  vec3 world = vec3(c.x, 0.0, c.y);
  out_world_pos = world;
  gl_Position = frame.view_proj * vec4(world, 1.0);
}
