#pragma once
// Levels of detail of a skinned character: reduced meshes made by meshoptimizer's
// edge-collapse simplifier (meshopt_simplify, which keeps UV and colour seams, i.e. duplicated
// vertices, intact), then meshopt_simplifySloppy where the first stalls more than 25 % above the
// target, each compacted to the vertices it uses. The sloppy simplifier welds by position only;
// for a textured mesh its triangles that join different UV charts get one UV each
// (anim/lod_uv_charts.h), so no level shows texture colours the model does not have (the Knight:
// level 1 is edge collapse only, level 2 is sloppy). All levels keep the source vertices' skin
// weights and bind pose, so they follow the same joint matrices: switching level changes the
// silhouette detail, never the pose.
#include <cstdint>
#include <span>
#include <vector>

#include "anim/skinned_mesh.h"

namespace crowdsynth {

struct MeshLod {
  SkinnedMesh mesh;          // compacted: only the vertices the level's triangles use
  float target_ratio = 1.0f; // requested triangle share of level 0
  float error = 0.0f;        // meshoptimizer's relative error of the level (0 for level 0)
};

// Level 0 is `mesh` itself (vertex-cache optimized); level k > 0 targets ratios[k - 1] of its
// triangles. Throws std::invalid_argument for an empty mesh or ratios outside (0, 1].
std::vector<MeshLod> build_mesh_lods(const SkinnedMesh& mesh, std::span<const float> ratios);

// The default chain: level 1 at 30 %, level 2 at 3.5 % (84 of 2448 triangles for the humanoid:
// enough for a figure under 60 px), level 3 at 1.5 % (36: a figure under 24 px; triangles are what
// bounds a frame on a CPU rasteriser, see the README's ceiling table).
std::vector<MeshLod> build_mesh_lods(const SkinnedMesh& mesh);

}  // namespace crowdsynth
