#version 460
#extension GL_GOOGLE_include_directive : require
// Cull, pass 3 of 3: every character of a workgroup finds its rank among the workgroup's
// earlier characters (shared memory) and adds its workgroup's offset (pass 2), so each list, the
// contact discs, the pool's vertices and the skin jobs come out in ascending character order,
// the same on every run and with any number of threads: where two figures' fragments tie
// exactly in depth, the same one wins every time.
//
// With the pool on, a listed character's vertices start at its cull's base plus the vertices
// its earlier listed characters asked for; it is pooled if they end within the pool. The
// pooled characters of a cull are thus its first listed ones in character order, those of one
// list that list's first entries: k is the same in the visible and the pooled list, and the
// pooled draw's count is the largest k + 1 (atomicMax, which does not depend on the order).
#include "anim_cull.glsl"

layout(local_size_x = kCullWorkgroup) in;

shared uint s_class[kCullWorkgroup];

void main() {
  const uint c = gl_GlobalInvocationID.x, me = gl_LocalInvocationID.x;
  const uint cls = c < P.characters ? classes[c] : 0u;
  s_class[me] = cls;
  barrier();
  if (cls == 0u) return;
  const bool pooling = P.pool_capacity > 0u;
  const uint n_lists = cull_lists(), row = gl_WorkGroupID.x * cull_columns();
  const uint list = cull_list(cls);
  uint same_list = 0u, listed = 0u, discs = 0u, vertices = 0u;
  for (uint i = 0u; i < me; ++i) {
    const uint other = s_class[i];
    discs += uint(cull_disc(other));
    if (!cull_listed(other)) continue;
    ++listed;
    same_list += uint(cull_list(other) == list);
    if (pooling) vertices += lists[cull_list(other)].vertex_count;
  }
  if (cull_disc(cls)) disc_characters[group_counts[row + n_lists + kCullColumnDiscs] + discs] = c;
  if (!cull_listed(cls)) return;
  const uint k = group_counts[row + list] + same_list;
  visible[list * P.characters + k] = c;
  if (pooling) {
    const uint n = lists[list].vertex_count;
    const uint first = group_base.x + group_counts[row + n_lists + kCullColumnVertices] + vertices;
    if (first + n <= P.pool_capacity) {
      const uint job = group_base.y + group_counts[row + n_lists + kCullColumnListed] + listed;
      jobs[job] = SkinJob(c, first, list, 0u);
      pooled[list * P.characters + k] = PooledInstance(c, first);
      atomicMax(pooled_draws[list].instance_count, k + 1u);
      atomicMax(counters.groups_x, job + 1u);
    }
  }
}
