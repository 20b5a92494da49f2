#version 460
#extension GL_GOOGLE_include_directive : require
// Contact shadow: a soft dark disc on the ground (shared/cull_layout.h, kContactRadius) under the
// character disc_characters[gl_InstanceIndex], the view's cull's list (six vertices, two
// triangles), centred below its bounding centre (the FK pass's bounds). The discs are drawn
// before the ground, into the colour target's alpha only (the smaller value wins, so the order of
// overlapping discs does not matter); the ground then multiplies its colour by that alpha.
#include "shared/render_layout.h"
#include "shared/cull_layout.h"

layout(set = 0, binding = kBindingFrameUniforms) uniform FrameBlock { FrameUniforms frame; };
layout(std430, set = 0, binding = kDrawBindingBounds) readonly buffer Bounds { vec4 bounds[]; };
layout(std430, set = 0, binding = kDrawBindingDiscs) readonly buffer Discs { DrawCommand disc_draw; uint disc_characters[]; };

layout(location = 0) out vec2 out_local;
layout(location = 1) out vec3 out_world_pos;

void main() {
  const vec2 corners[6] = vec2[](vec2(-1, -1), vec2(-1, 1), vec2(1, 1), vec2(-1, -1), vec2(1, 1), vec2(1, -1));
  const vec2 c = corners[gl_VertexIndex];
  const vec3 centre = bounds[disc_characters[gl_InstanceIndex]].xyz;
  const vec3 world = vec3(centre.x + c.x * kContactRadius, kContactLift, centre.z + c.y * kContactRadius);
  out_local = c;
  out_world_pos = world;
  gl_Position = frame.view_proj * vec4(world, 1.0);
}
