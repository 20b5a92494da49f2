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

void main() {
  SkinVertex v = vertices[gl_VertexIndex];
  uint base = uint(gl_InstanceIndex) * push.joint_count;
  vec4 r0 = vec4(0.0), r1 = vec4(0.0), r2 = vec4(0.0);
  for (int k = 0; k < 4; ++k) {
    float w = v.weights[k];
    SkinMatrix m = skins[base + v.joints[k]];
    r0 += w * m.rows[0];
    r1 += w * m.rows[1];
    r2 += w * m.rows[2];
  }
  vec4 p = vec4(v.position.xyz, 1.0);
  vec3 world = vec3(dot(r0, p), dot(r1, p), dot(r2, p));
  vec3 n = vec3(dot(r0.xyz, v.normal.xyz), dot(r1.xyz, v.normal.xyz), dot(r2.xyz, v.normal.xyz));
  out_world_pos = world;
  out_normal = n;
  InstanceData inst = instances[gl_InstanceIndex];
  vec3 tint = v.color.a > 0.75 ? inst.tint_upper.rgb : (v.color.a > 0.25 ? inst.tint_lower.rgb : vec3(1.0));
  out_albedo = v.color.rgb * tint;
  gl_Position = frame.view_proj * vec4(world, 1.0);
}
