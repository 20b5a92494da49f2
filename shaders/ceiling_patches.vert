#version 460
#extension GL_GOOGLE_include_directive : require
// Triangle ceilings (shared/ceiling_layout.h): instance gl_InstanceIndex of the patch grid, its
// vertex pulled from a storage buffer as the crowd's draws do, no other work (no skinning, no
// varyings). Used depth-only and with ceiling_constant.frag.
#include "shared/ceiling_layout.h"

layout(std430, set = 0, binding = kCeilingBindingVertices) readonly buffer Vertices { vec4 vertices[]; };
layout(push_constant) uniform Push { CeilingDrawPush push; };

void main() {
  const uint i = uint(gl_InstanceIndex);
  const vec2 cell = vec2(i % push.columns, (i / push.columns) % push.rows);
  const vec2 p = vec2(-1.0) + (cell + vertices[gl_VertexIndex].xy) * push.patch_size;
  gl_Position = vec4(p, 0.5, 1.0);
}
