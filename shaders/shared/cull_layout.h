// Culling and level-of-detail selection (shaders/anim_cull.comp) and the draw of the animated
// crowd (shaders/character_gpu.vert), shared with src/render/animated_crowd_renderer.cpp and
// the CPU twin src/anim/crowd_visibility.cpp.
#ifndef CROWDSYNTH_CULL_LAYOUT_H
#define CROWDSYNTH_CULL_LAYOUT_H
#include "shared/glsl_cpp.h"

GPU_NAMESPACE_BEGIN

GPU_CONST(uint, kLodLevels, 3);
GPU_CONST(uint, kCullWorkgroup, 64);

GPU_CONST(uint, kCullBindingParams, 0);    // CullParams (UBO)
GPU_CONST(uint, kCullBindingBounds, 1);    // vec4 bounds[c] (GpuCrowdAnimation)
GPU_CONST(uint, kCullBindingDraws, 2);     // DrawIndexedCommand draws[mesh * kLodLevels + lod]
GPU_CONST(uint, kCullBindingVisible, 3);   // uint visible[(mesh * kLodLevels + lod) * characters + k] = character

// Draw-pass bindings (set 0 of character_gpu.vert, after the renderer's own 0..3).
GPU_CONST(uint, kDrawBindingVisible, 4);   // the visible list above
GPU_CONST(uint, kDrawBindingBounds, 6);    // vec4 bounds[c] for the contact shadows

struct CullParams {
  vec4 planes[6];     // frustum planes (xyz unit normal pointing inside, w offset)
  vec4 camera;        // xyz camera position, w = pixels per metre at 1 m distance (|P11| H / 2)
  vec4 lod;           // x = LOD 0 min height (px), y = LOD 1 min height (px), z = character height (m), w = bounding radius (m)
  uint characters;
  uint meshes;        // mesh types; a character's is bounds[c].w (its body type), clamped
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
  uint visible_base;   // (mesh * kLodLevels + lod) * characters
  uint pad0;
  uint pad1;
};

GPU_NAMESPACE_END

#endif
