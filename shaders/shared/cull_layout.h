// Culling and level-of-detail selection (shaders/anim_cull*.comp), compute skinning of the visible
// characters into the skinned-vertex pool (shaders/anim_skin.comp) and the draw of the animated
// crowd (shaders/character_gpu.vert), shared with src/render/animated_crowd_renderer.cpp and
// the CPU twin src/anim/crowd_visibility.cpp.
//
// A list is one level of one mesh type: list = mesh * kLodLevels + lod. Each list has two draws:
// every visible character is in the vertex-skinned one, and those that got room in the pool are
// also in the pooled one (their vertices skinned once per frame by anim_skin.comp, the draw only
// fetches them). anim_skin_select.comp then keeps one of the two per frame: the pooled draws if
// every request of the frame (view and shadow) fitted, the vertex-skinned ones otherwise (and
// anim_skin.comp does nothing). Both paths use skin_vertex() (shaders/skinning.glsl).
//
// The cull is three passes (shaders/anim_cull.glsl): pass 1 classifies every character and
// counts, per workgroup, what it adds to each column below; pass 2 turns the counts into offsets
// (a prefix sum over the workgroups); pass 3 ranks each character within its workgroup and
// writes it at its offset. Every list, the contact discs, the pool's vertices and the skin jobs
// are thus in ascending character order, whatever the order the threads ran in.
#ifndef CROWDSYNTH_CULL_LAYOUT_H
#define CROWDSYNTH_CULL_LAYOUT_H
#include "shared/glsl_cpp.h"

GPU_NAMESPACE_BEGIN

GPU_CONST(uint, kLodLevels, 4);
// The levels lit per vertex, bit k for level k (character_gpu_lit.vert): level 2 (figures 24 to
// 60 px tall, VisibilityRule). Its 84 triangles cover a few pixels each, and on a software
// rasterizer at 4x MSAA their per-pixel shading cost more than the rest of the frame's character
// work; level 3 (36 triangles under 24 px) has so few pixels that lighting its vertices, on
// lavapipe's one vertex thread, costs more than it saves (README "Benchmark").
GPU_CONST(uint, kVertexLitLevels, 1u << 2);
GPU_CONST(uint, kCullWorkgroup, 64);

GPU_CONST(uint, kCullBindingParams, 0);    // CullParams (UBO)
GPU_CONST(uint, kCullBindingBounds, 1);    // vec4 bounds[c] (GpuCrowdAnimation)
GPU_CONST(uint, kCullBindingDraws, 2);     // DrawIndexedCommand draws[mesh * kLodLevels + lod]
GPU_CONST(uint, kCullBindingVisible, 3);   // uint visible[list * characters + k] = character (vertex-shader skinning)
GPU_CONST(uint, kCullBindingSkinCounters, 4);  // SkinCounters (skinning dispatch and pool cursor)
GPU_CONST(uint, kCullBindingPooledDraws, 5);   // DrawIndexedCommand pooled_draws[list] (vertex offset 0)
GPU_CONST(uint, kCullBindingPooled, 6);        // PooledInstance pooled[list * characters + k]
GPU_CONST(uint, kCullBindingSkinJobs, 7);      // SkinJob jobs[j]: every pooled character of both culls
GPU_CONST(uint, kCullBindingListInfo, 8);      // ListInfo lists[list]
GPU_CONST(uint, kCullBindingDiscs, 9);         // DrawCommand, then uint characters[k]: the view's contact discs
GPU_CONST(uint, kCullBindingClasses, 10);      // uint classes[c]: pass 1's class of each character
GPU_CONST(uint, kCullBindingGroups, 11);       // uvec4 base, then uint counts[group * columns + column]

// A character's class (pass 1): its list + 1 in the low bits (0: not in the frustum), and
// kCullDiscBit when its contact disc is listed.
GPU_CONST(uint, kCullListMask, 0xffffu);
GPU_CONST(uint, kCullDiscBit, 0x80000000u);
// The columns of a workgroup's counts: one per list (list = mesh * kLodLevels + lod), then these
// kCullExtraColumns, at lists + kCullColumn*.
GPU_CONST(uint, kCullColumnDiscs, 0);     // contact discs
GPU_CONST(uint, kCullColumnListed, 1);    // characters in any list (the skin jobs' ranks)
GPU_CONST(uint, kCullColumnVertices, 2);  // pool vertices asked for (0 with the pool off)
GPU_CONST(uint, kCullExtraColumns, 3);

// The compute skinning pass (shaders/anim_skin.comp): one workgroup per skin job.
GPU_CONST(uint, kSkinWorkgroup, 64);
GPU_CONST(uint, kSkinBindingVertices, 0);  // PackedSkinVertex[] of every mesh level
GPU_CONST(uint, kSkinBindingSkins, 1);     // SkinMatrix[character * joint_count + joint]
GPU_CONST(uint, kSkinBindingJobs, 2);      // SkinJob jobs[]
GPU_CONST(uint, kSkinBindingListInfo, 3);  // ListInfo lists[]
GPU_CONST(uint, kSkinBindingPool, 4);      // float skinned[vertex * kSkinnedFloats]
GPU_CONST(uint, kSkinBindingCounters, 5);  // SkinCounters (the overflow test)
// A pooled vertex: world position xyz, then the skinned (unnormalised) normal xyz.
GPU_CONST(uint, kSkinnedFloats, 6);
// Skin jobs per frame at most: the guaranteed minimum of maxComputeWorkGroupCount[0] (the
// pool's capacity is chosen so that the jobs cannot exceed it).
GPU_CONST(uint, kMaxSkinJobs, 65535);

// Draw-pass bindings (set 0 of character_gpu.vert, after the renderer's own 0..3).
GPU_CONST(uint, kDrawBindingVisible, 4);   // the visible list above
GPU_CONST(uint, kDrawBindingBounds, 6);    // vec4 bounds[c] for the contact shadows
GPU_CONST(uint, kDrawBindingPooled, 7);    // the pooled lists above
GPU_CONST(uint, kDrawBindingSkinned, 8);   // the skinned-vertex pool
GPU_CONST(uint, kDrawBindingDiscs, 9);     // the contact discs above (shaders/contact_shadow.vert)

// The contact disc under a character (shaders/contact_shadow.*): a circle of kContactRadius
// metres (about the stance width plus a stride, so both feet sit inside it), centred below the
// character's bounding centre, kContactLift metres above the ground (above the depth precision of
// a 0.1 m near plane at 100 m, about 6 mm with D32F; below the shoe soles' visible sides). The
// view's cull lists a character's disc when that circle's bounding sphere is in the frustum.
GPU_CONST(float, kContactRadius, 0.6);
GPU_CONST(float, kContactLift, 0.02);

struct CullParams {
  vec4 planes[6];     // frustum planes (xyz unit normal pointing inside, w offset)
  vec4 camera;        // xyz camera position, w = pixels per metre at 1 m distance (|P11| H / 2)
  vec4 lod;           // x = LOD 0 min height (px), y = LOD 1 min height (px), z = character height (m), w = bounding radius (m)
  uint characters;
  uint meshes;        // mesh types; a character's is bounds[c].w (its body type), clamped
  uint pool_capacity; // vertices of the skinned-vertex pool (0: every character skinned in the vertex shader)
  float lod2_px;      // LOD 2 min height (px); below it LOD 3
  uvec4 discs;        // x = 1: this cull also lists the contact discs (the view's), yzw unused
};

// VkDrawIndirectCommand.
struct DrawCommand {
  uint vertex_count;
  uint instance_count;
  uint first_vertex;
  uint first_instance;
};

// The skinning pass's indirect dispatch (groups_*: a VkDispatchIndirectCommand, groups_x = skin
// jobs) and the pool's cursor (vertices handed out this frame), reset every frame.
struct SkinCounters {
  uint groups_x;
  uint groups_y;
  uint groups_z;
  uint pool_cursor;
};

// A character given room in the pool: its list's vertices are skinned to first_vertex onwards.
struct PooledInstance {
  uint character;
  uint first_vertex;
};

struct SkinJob {
  uint character;
  uint first_vertex;
  uint list;
  uint pad;
};

// The mesh level of a list: its vertices in the PackedSkinVertex buffer.
struct ListInfo {
  uint vertex_offset;
  uint vertex_count;
};

struct SkinPush {
  uint joint_count;
  uint pool_capacity;  // vertices; the frame overflowed when pool_cursor exceeds it
  uint pad1;
  uint pad2;
};

// VkDrawIndexedIndirectCommand.
struct DrawIndexedCommand {
  uint index_count;
  uint instance_count;
  uint first_index;
  int vertex_offset;
  uint first_instance;
};

struct AnimatedDrawPush {
  uint joint_count;
  uint visible_base;   // list * characters
  uint vertex_offset;  // the list's first vertex in the PackedSkinVertex buffer (pooled draws)
  uint pad1;
  vec4 base_color_factor;  // textured meshes: rgb multiplies the texture (TextureImage::factor)
};

GPU_NAMESPACE_END

#endif
