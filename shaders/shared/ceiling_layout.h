// The device's own limits, measured by `crowdsynth bench --ceilings` (src/app/bench_ceilings.cpp):
// the shaders shaders/ceiling_*.{vert,frag,comp} do only what bounds a crowd pass from below
// (triangles, fragments, stores, RK4 + table lookups), so that a pass's time can be read as a
// multiple of what the hardware needs for its work.
#ifndef CROWDSYNTH_CEILING_LAYOUT_H
#define CROWDSYNTH_CEILING_LAYOUT_H
#include "shared/glsl_cpp.h"

GPU_NAMESPACE_BEGIN

GPU_CONST(uint, kCeilingWorkgroup, 64);  // local_size_x of the ceiling kernels, as kAnimWorkgroup

// The triangle ceilings draw one small indexed mesh instanced many times: a grid of
// kCeilingPatchColumns x kCeilingPatchRows quads (2 triangles each) stretched over a patch of
// kCeilingPatchWidthPx x kCeilingPatchHeightPx pixels. 8 x 16 quads = 256 triangles, between the
// humanoid's LOD 1 and LOD 2 meshes (src/anim/mesh_lod.h); a patch of 16 x 40 px is a figure
// 1.8 m tall 40 m from the bench camera (40 degree field of view, 720 lines: 989 px/m at 1 m,
// 44 px at 40 m), the bench's default distance. Each triangle then covers about 2.5 px.
GPU_CONST(uint, kCeilingPatchColumns, 8);
GPU_CONST(uint, kCeilingPatchRows, 16);
GPU_CONST(uint, kCeilingPatchWidthPx, 16);
GPU_CONST(uint, kCeilingPatchHeightPx, 40);

// Set 0 bindings (each kernel binds what it uses).
GPU_CONST(uint, kCeilingBindingVertices, 0);  // vec4 vertices[]: the patch grid, xy in [0, 1]^2
// Output: SkinMatrix out[c * joints + k] (store), vec4 dofs[c * groups + g] (rk4).
GPU_CONST(uint, kCeilingBindingOutput, 1);
GPU_CONST(uint, kCeilingBindingState, 2);  // rk4: float state[]: y[c * sources + j], then v[...]
GPU_CONST(uint, kCeilingBindingLut, 3);    // rk4: sampler2DArray, RGBA32F, layer j * groups + g

// Patch draws (ceiling_patches.vert): instance i sits at column i % columns, row (i / columns) %
// rows of the target, over the earlier layers (same depth: every fragment passes LESS_OR_EQUAL).
struct CeilingDrawPush {
  vec2 patch_size;  // NDC extent of one patch (kCeilingPatch*Px scaled to the target)
  uint columns;     // patches per row of the target
  uint rows;        // rows of patches on the target
};

// Store-only kernel (ceiling_store.comp): invocation c writes its `joints` skin matrices, row r of
// joint k = vec4(c, k, r, 1) (the pattern the unit test checks).
struct CeilingStorePush {
  uint characters;
  uint joints;
  uint pad0;
  uint pad1;
};

// RK4 + LUT kernel (ceiling_rk4_lut.comp): invocation c runs `substeps` classic RK4 substeps of
// its characters' Van der Pol oscillators (the within-character equations of anim_oscillators.comp,
// one w0 for all) and then sums the bilinear samples of every source at (y / A, v / (A w0)) per
// DOF group: dofs[c * groups + g] = sum_j lut(layer j * groups + g). Sources: specialization
// constant 0.
struct CeilingRk4Push {
  uint characters;
  uint substeps;
  uint groups;
  uint pad0;
  float dt;      // s
  float lambda;  // 1/s
  float k;
  float alpha;  // 1/s
  float w0;     // rad/s
  float lut_extent;
  float lut_amplitude;  // A
  float pad1;
};

GPU_NAMESPACE_END

#ifdef __cplusplus
static_assert(sizeof(crowdsynth::gpu::CeilingDrawPush) == 16);
static_assert(sizeof(crowdsynth::gpu::CeilingStorePush) == 16);
static_assert(sizeof(crowdsynth::gpu::CeilingRk4Push) == 48);
static_assert(offsetof(crowdsynth::gpu::CeilingRk4Push, dt) == 16);
#endif

#endif
