// The three passes of the cull (shaders/anim_cull.comp, anim_cull_scan.comp,
// anim_cull_scatter.comp): their bindings, the classification of one character and the columns
// of the per-workgroup counts (shaders/shared/cull_layout.h). CPU twin of the classification:
// classify_character in src/anim/crowd_visibility.cpp.
#include "shared/cull_layout.h"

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
layout(std430, set = 0, binding = kCullBindingClasses) buffer Classes { uint classes[]; };
layout(std430, set = 0, binding = kCullBindingGroups) buffer Groups { uvec4 group_base; uint group_counts[]; };

uint cull_lists() { return P.meshes * kLodLevels; }
uint cull_columns() { return cull_lists() + kCullExtraColumns; }
bool cull_listed(uint cls) { return (cls & kCullListMask) != 0u; }
uint cull_list(uint cls) { return (cls & kCullListMask) - 1u; }
bool cull_disc(uint cls) { return (cls & kCullDiscBit) != 0u; }

// Character c's class: its list + 1 (0: outside the frustum) and kCullDiscBit when this cull
// lists the contact discs and c's disc is in view (it can show while the character's sphere is
// out).
uint cull_classify(uint c) {
  const vec3 centre = bounds[c].xyz;
  const float radius = P.lod.w;
  uint cls = 0u;
  if (P.discs.x != 0u) {
    const vec3 disc = vec3(centre.x, kContactLift, centre.z);
    bool inside = true;
    for (int i = 0; i < 6; ++i) inside = inside && dot(P.planes[i].xyz, disc) + P.planes[i].w >= -kContactRadius;
    if (inside) cls |= kCullDiscBit;
  }
  for (int i = 0; i < 6; ++i)
    if (dot(P.planes[i].xyz, centre) + P.planes[i].w < -radius) return cls;
  const float height_px = P.lod.z * P.camera.w / max(distance(P.camera.xyz, centre), 1e-3);
  const uint lod = height_px >= P.lod.x ? 0u : (height_px >= P.lod.y ? 1u : (height_px >= P.lod2_px ? 2u : 3u));
  const uint list = min(uint(bounds[c].w), P.meshes - 1u) * kLodLevels + lod;
  return cls | (list + 1u);
}

// What a character of class `cls` adds to column `column` of its workgroup's counts.
uint cull_column(uint cls, uint column) {
  const uint n_lists = cull_lists();
  if (column < n_lists) return uint(cull_listed(cls) && cull_list(cls) == column);
  if (column == n_lists + kCullColumnDiscs) return uint(cull_disc(cls));
  if (column == n_lists + kCullColumnListed) return uint(cull_listed(cls));
  // kCullColumnVertices: the pool's vertices the character asks for.
  return cull_listed(cls) && P.pool_capacity > 0u ? lists[cull_list(cls)].vertex_count : 0u;
}
