#version 460
#extension GL_GOOGLE_include_directive : require
// Skinned, instanced character: vertices pulled from an SSBO, 4-bone linear-blend skinning
// with per-instance skin matrices.
#include "shared/render_layout.h"

layout(set = 0, binding = kBindingFrameUniforms) uniform FrameBlock { FrameUniforms frame; };
layout(std430, set = 0, binding = kBindingVertices) readonly buffer Vertices { SkinVertex vertices[]; };
layout(std430, set = 0, binding = kBindingSkinMatrices) readonly buffer Skins { SkinMatrix skins[]; };
layout(std430, set = 0, binding = kBindingInstances) readonly buffer Instances { InstanceData instances[]; };
layout(push_constant) uniform Push { CharacterPush push; };

layout(location = 0) out vec3 out_world_pos;
layout(location = 1) out vec3 out_normal;
layout(location = 2) out vec3 out_albedo;

#include "skinning.glsl"

layout(constant_id = 1) const int kShadowPass = 0;  // 1: the sun's shadow pass (depth only)

void main() {
  SkinVertex v = vertices[gl_VertexIndex];
  vec3 world, n;
  skin_vertex(v, uint(gl_InstanceIndex) * push.joint_count, 4, world, n);
  out_world_pos = world;
  out_normal = n;
  out_albedo = tinted_albedo(v, instances[gl_InstanceIndex]);
  gl_Position = (kShadowPass != 0 ? frame.light_view_proj : frame.view_proj) * vec4(world, 1.0);
}
