#version 460
#extension GL_GOOGLE_include_directive : require
// After both culls (view and sun): keeps one kind of draw per list for the whole frame
// (shaders/shared/cull_layout.h). If every request of the frame fitted into the skinned-vertex
// pool, the vertex-skinned draws are emptied (their characters are all in the pooled ones);
// otherwise the pooled draws are (and anim_skin.comp does nothing). Run once per cull's set.
#include "shared/cull_layout.h"

layout(local_size_x = kCullWorkgroup) in;
layout(std140, set = 0, binding = kCullBindingParams) uniform ParamBlock { CullParams P; };
layout(std430, set = 0, binding = kCullBindingDraws) buffer Draws { DrawIndexedCommand draws[]; };
layout(std430, set = 0, binding = kCullBindingSkinCounters) readonly buffer Counters { SkinCounters counters; };
layout(std430, set = 0, binding = kCullBindingPooledDraws) buffer PooledDraws { DrawIndexedCommand pooled_draws[]; };

void main() {
  const bool fitted = counters.pool_cursor <= P.pool_capacity;
  for (uint list = gl_LocalInvocationID.x; list < P.meshes * kLodLevels; list += kCullWorkgroup) {
    if (fitted)
      draws[list].instance_count = 0u;
    else
      pooled_draws[list].instance_count = 0u;
  }
}
