#version 460
#extension GL_GOOGLE_include_directive : require
// Pass d: frustum culling and LOD selection of every character into the per-LOD visible lists
// (one set of lists per mesh type, the character's body type in bounds[c].w) and the instance counts of the indirect draws (CPU twin: classify_character in
// src/anim/crowd_visibility.cpp). The order within a list depends on the atomics' order; the
// image does not (opaque geometry, depth test).
#include "shared/cull_layout.h"

layout(local_size_x = kCullWorkgroup) in;
layout(std140, set = 0, binding = kCullBindingParams) uniform ParamBlock { CullParams P; };
layout(std430, set = 0, binding = kCullBindingBounds) readonly buffer Bounds { vec4 bounds[]; };
layout(std430, set = 0, binding = kCullBindingDraws) buffer Draws { DrawIndexedCommand draws[]; };
layout(std430, set = 0, binding = kCullBindingVisible) writeonly buffer Visible { uint visible[]; };

void main() {
  const uint c = gl_GlobalInvocationID.x;
  if (c >= P.characters) return;
  const vec3 centre = bounds[c].xyz;
  const float radius = P.lod.w;
  for (int i = 0; i < 6; ++i)
    if (dot(P.planes[i].xyz, centre) + P.planes[i].w < -radius) return;
  const float height_px = P.lod.z * P.camera.w / max(distance(P.camera.xyz, centre), 1e-3);
  const uint lod = height_px >= P.lod.x ? 0u : (height_px >= P.lod.y ? 1u : 2u);
  const uint list = min(uint(bounds[c].w), P.meshes - 1u) * kLodLevels + lod;
  const uint k = atomicAdd(draws[list].instance_count, 1u);
  visible[list * P.characters + k] = c;
}
