#version 460
#extension GL_GOOGLE_include_directive : require
// Cull, pass 2 of 3: one workgroup turns the per-workgroup counts of pass 1 into exclusive
// prefix sums over the workgroups, one column per invocation (a few thousand workgroups at most:
// a serial loop per column is a small part of the cull), and writes the totals: the instance
// counts of the vertex-skinned draws and of the contact discs. With the pool, it hands this
// cull's vertices out of the pool's cursor in one piece (the view's cull runs first, then the
// sun's) and notes where this cull's vertices and skin jobs start (group_base.xy).
#include "anim_cull.glsl"

layout(local_size_x = kCullWorkgroup) in;

void main() {
  const uint n_lists = cull_lists(), columns = cull_columns();
  const uint groups = (P.characters + kCullWorkgroup - 1u) / kCullWorkgroup;
  for (uint column = gl_LocalInvocationID.x; column < columns; column += kCullWorkgroup) {
    uint running = 0u;
    for (uint g = 0u; g < groups; ++g) {
      const uint n = group_counts[g * columns + column];
      group_counts[g * columns + column] = running;
      running += n;
    }
    if (column < n_lists) {
      draws[column].instance_count = running;
    } else if (column == n_lists + kCullColumnDiscs) {
      if (P.discs.x != 0u) disc_draw.instance_count = running;
    } else if (column == n_lists + kCullColumnListed) {
      if (P.pool_capacity > 0u) group_base.y = counters.groups_x;
    } else if (P.pool_capacity > 0u) {  // kCullColumnVertices
      // The cursor only grows (requests that find no room stay handed out); a frame's requests
      // (two per character at most) sum to far below 2^32, so it cannot wrap.
      group_base.x = counters.pool_cursor;
      counters.pool_cursor += running;
    }
  }
}
