#version 460
#extension GL_GOOGLE_include_directive : require
// Pass e: compute skinning. Workgroup j skins every vertex of skin job j (a character that
// shaders/anim_cull.comp gave room in the pool, for the view or the sun's shadow map: the mesh
// level of its list) with the FK pass's skin matrices, one dispatch for the whole frame; the
// draws then only fetch the results (character_gpu.vert, kPooled). The same skin_vertex() as the
// vertex-shader path, so both kinds of draw give the same positions and normals.
#include "shared/render_layout.h"
#include "shared/cull_layout.h"

layout(local_size_x = kSkinWorkgroup) in;
layout(std430, set = 0, binding = kSkinBindingVertices) readonly buffer Vertices { PackedSkinVertex vertices[]; };
layout(std430, set = 0, binding = kSkinBindingSkins) readonly buffer Skins { SkinMatrix skins[]; };
layout(std430, set = 0, binding = kSkinBindingJobs) readonly buffer Jobs { SkinJob jobs[]; };
layout(std430, set = 0, binding = kSkinBindingListInfo) readonly buffer Lists { ListInfo lists[]; };
layout(std430, set = 0, binding = kSkinBindingPool) writeonly buffer Pool { float skinned[]; };
layout(std430, set = 0, binding = kSkinBindingCounters) readonly buffer Counters { SkinCounters counters; };
layout(push_constant) uniform Push { SkinPush push; };

layout(constant_id = 0) const int kInfluences = 4;  // weight slots the meshes use

#include "skinning.glsl"

void main() {
  if (counters.pool_cursor > push.pool_capacity) return;  // overflowed: the draws skin this frame
  const SkinJob job = jobs[gl_WorkGroupID.x];
  const ListInfo list = lists[job.list];
  const uint base = job.character * push.joint_count;
  for (uint v = gl_LocalInvocationID.x; v < list.vertex_count; v += kSkinWorkgroup) {
    vec3 world, n;
    skin_vertex(unpack_vertex(vertices[list.vertex_offset + v]), base, kInfluences, world, n);
    const uint o = (job.first_vertex + v) * kSkinnedFloats;
    skinned[o + 0] = world.x;
    skinned[o + 1] = world.y;
    skinned[o + 2] = world.z;
    skinned[o + 3] = n.x;
    skinned[o + 4] = n.y;
    skinned[o + 5] = n.z;
  }
}
