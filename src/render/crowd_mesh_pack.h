#pragma once
// The animated crowd's meshes packed for the GPU, in plain C++ (AnimatedCrowdRenderer uploads
// the result): every mesh type's kLodLevels levels in one vertex and one index array, one list
// per level of each type (list = mesh * kLodLevels + level) with its indexed draw and its span of
// vertices, and what the draws need to know per type.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "anim/mesh_lod.h"
#include "anim/texture_image.h"
#include "shared/cull_layout.h"
#include "shared/render_layout.h"

namespace crowdsynth {

// One mesh type of the crowd: what the characters of one body type (CrowdBodies) look like.
struct CrowdMesh {
  std::vector<MeshLod> lods;             // kLodLevels levels bound to the canonical skeleton
  const TextureImage* texture = nullptr; // base colour x texture->factor (needs lods' uvs); null or empty: vertex colours
};

struct PackedCrowdMeshes {
  std::vector<gpu::PackedSkinVertex> vertices;  // every list's vertices, list after list
  std::vector<uint32_t> indices;                // every list's triangles, into its own vertices
  std::vector<gpu::ListInfo> lists;             // per list: its span of `vertices`
  std::vector<gpu::DrawIndexedCommand> draws;   // per list: its indexed draw (no instances yet)
  std::vector<uint8_t> textured;                // per mesh type: 1 when shaded from its texture
  std::vector<glm::vec4> base_color_factors;    // per mesh type: TextureImage::factor (white if untextured)
  std::vector<std::array<uint32_t, gpu::kLodLevels>> lod_triangles;  // per mesh type and level
  uint32_t influences = 1;  // weight slots in use by any vertex (the vertex shader skips the rest)
};

// Packs `meshes` (PackedSkinVertex: uvs instead of colours for a textured type). Throws
// std::invalid_argument for no meshes, too many for the cull's list index, a type without
// kLodLevels levels, a textured type without texture coordinates, or a joint index past 255.
PackedCrowdMeshes pack_crowd_meshes(std::span<const CrowdMesh> meshes);

}  // namespace crowdsynth
