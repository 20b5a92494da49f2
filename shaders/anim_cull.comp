#version 460
#extension GL_GOOGLE_include_directive : require
// Pass d: frustum culling and LOD selection of every character into the per-LOD visible lists
// (one set of lists per mesh type, the character's body type in bounds[c].w) and the instance
// counts of the indirect draws (CPU twin: classify_character in src/anim/crowd_visibility.cpp).
// A visible character joins its list's vertex-skinned draw and, with the pool on, asks the
// skinned-vertex pool for room for its level's vertices: if it gets it, it also joins the list's
// pooled draw and the compute-skinning dispatch (anim_skin_select.comp then keeps one kind of
// draw for the whole frame: shaders/shared/cull_layout.h). The order within a list depends on
// the atomics' order; the image does not (opaque geometry, depth test; the contact discs blend
// with MIN, which does not depend on the order either).
#include "shared/cull_layout.h"

layout(local_size_x = kCullWorkgroup) in;
layout(std140, set = 0, binding = kCullBindingParams) uniform ParamBlock { CullParams P; };
layout(std430, set = 0, binding = kCullBindingBounds) readonly buffer Bounds { vec4 bounds[]; };
layout(std430, set = 0, binding = kCullBindingDraws) buffer Draws { DrawIndexedCommand draws[]; };
layout(std430, set = 0, binding = kCullBindingVisible) writeonly buffer Visible { uint visible[]; };
layout(std430, set = 0, binding = kCullBindingSkinCounters) buffer Counters { SkinCounters counters; };
layout(std430, set = 0, binding = kCullBindingPooledDraws) buffer PooledDraws { DrawIndexedCommand pooled_draws[]; };
layout(std430, set = 0, binding = kCullBindingPooled) writeonly buffer Pooled { PooledInstance pooled[]; };
layout(std430, set = 0, binding = kCullBindingSkinJobs) writeonly buffer Jobs { SkinJob jobs[]; };
layout(std430, set = 0, binding = kCullBindingListInfo) readonly buffer Lists { ListInfo lists[]; };
layout(std430, set = 0, binding = kCullBindingDiscs) buffer Discs { DrawCommand disc_draw; uint disc_characters[]; };

void main() {
  const uint c = gl_GlobalInvocationID.x;
  if (c >= P.characters) return;
  const vec3 centre = bounds[c].xyz;
  const float radius = P.lod.w;
  if (P.discs.x != 0u) {
    // The contact disc, culled on its own (it can show while the character's sphere is out).
    const vec3 disc = vec3(centre.x, kContactLift, centre.z);
    bool inside = true;
    for (int i = 0; i < 6; ++i) inside = inside && dot(P.planes[i].xyz, disc) + P.planes[i].w >= -kContactRadius;
    if (inside) disc_characters[atomicAdd(disc_draw.instance_count, 1u)] = c;
  }
  for (int i = 0; i < 6; ++i)
    if (dot(P.planes[i].xyz, centre) + P.planes[i].w < -radius) return;
  const float height_px = P.lod.z * P.camera.w / max(distance(P.camera.xyz, centre), 1e-3);
  const uint lod = height_px >= P.lod.x ? 0u : (height_px >= P.lod.y ? 1u : (height_px >= P.lod2_px ? 2u : 3u));
  const uint list = min(uint(bounds[c].w), P.meshes - 1u) * kLodLevels + lod;
  if (P.pool_capacity > 0u) {
    // The cursor only grows (a request that finds no room stays handed out); a frame's requests
    // (two per character at most) sum to far below 2^32, so it cannot wrap. The capacity keeps
    // the jobs within kMaxSkinJobs (AnimatedCrowdRenderer).
    const uint n = lists[list].vertex_count;
    const uint first = atomicAdd(counters.pool_cursor, n);
    if (first + n <= P.pool_capacity) {
      jobs[atomicAdd(counters.groups_x, 1u)] = SkinJob(c, first, list, 0u);
      const uint k = atomicAdd(pooled_draws[list].instance_count, 1u);
      pooled[list * P.characters + k] = PooledInstance(c, first);
    }
  }
  const uint k = atomicAdd(draws[list].instance_count, 1u);
  visible[list * P.characters + k] = c;
}
