#version 460
#extension GL_GOOGLE_include_directive : require
// Contact shadow: a soft dark disc on the ground under character gl_VertexIndex / 6 (six vertices,
// two triangles each, all discs in one non-instanced draw; on lavapipe within the run noise of
// one instance per disc),
// centred below its bounding centre (the FK pass's bounds), drawn blended over the ground
// before the characters. Every character gets one; those outside the view are clipped.
#include "shared/render_layout.h"
#include "shared/cull_layout.h"

layout(set = 0, binding = kBindingFrameUniforms) uniform FrameBlock { FrameUniforms frame; };
layout(std430, set = 0, binding = kDrawBindingBounds) readonly buffer Bounds { vec4 bounds[]; };

layout(location = 0) out vec2 out_local;
layout(location = 1) out vec3 out_world_pos;

// Disc radius (m): about the stance width plus a stride, so both feet sit inside it.
const float kContactRadius = 0.6;
// Height above the ground (m): above the depth precision of a 0.1 m near plane at 100 m
// (about 6 mm with D32F), below the shoe soles' visible sides.
const float kContactLift = 0.02;

void main() {
  const vec2 corners[6] = vec2[](vec2(-1, -1), vec2(-1, 1), vec2(1, 1), vec2(-1, -1), vec2(1, 1), vec2(1, -1));
  const vec2 c = corners[gl_VertexIndex % 6];
  const vec3 centre = bounds[gl_VertexIndex / 6].xyz;
  const vec3 world = vec3(centre.x + c.x * kContactRadius, kContactLift, centre.z + c.y * kContactRadius);
  out_local = c;
  out_world_pos = world;
  gl_Position = frame.view_proj * vec4(world, 1.0);
}
