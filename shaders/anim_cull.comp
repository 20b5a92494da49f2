#version 460
#extension GL_GOOGLE_include_directive : require
// Cull, pass 1 of 3: frustum culling and LOD selection of every character (its class, one per
// character, for pass 3) and, per workgroup of kCullWorkgroup characters, how many it puts into
// each list, how many contact discs, listed characters and pool vertices (the columns of
// group_counts, shaders/shared/cull_layout.h). Pass 2 (anim_cull_scan.comp) turns the counts
// into offsets, pass 3 (anim_cull_scatter.comp) writes every list in ascending character order.
#include "anim_cull.glsl"

layout(local_size_x = kCullWorkgroup) in;

shared uint s_class[kCullWorkgroup];

void main() {
  const uint c = gl_GlobalInvocationID.x;
  const uint cls = c < P.characters ? cull_classify(c) : 0u;
  if (c < P.characters) classes[c] = cls;
  s_class[gl_LocalInvocationID.x] = cls;
  barrier();
  if (gl_WorkGroupID.x * kCullWorkgroup >= P.characters) return;
  const uint columns = cull_columns();
  for (uint column = gl_LocalInvocationID.x; column < columns; column += kCullWorkgroup) {
    uint sum = 0u;
    for (uint i = 0u; i < kCullWorkgroup; ++i) sum += cull_column(s_class[i], column);
    group_counts[gl_WorkGroupID.x * columns + column] = sum;
  }
}
