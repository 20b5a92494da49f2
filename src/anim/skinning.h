#pragma once
// Linear-blend skinning on the CPU: skin matrices from world joint matrices, and skinned vertex
// positions (the reference for the GPU skinning passes).
#include <span>

#include <glm/glm.hpp>

#include "anim/skinned_mesh.h"
#include "shared/render_layout.h"

namespace crowdsynth {

// skin[j] = world[j] * inverse_bind[j]. All spans have the same length.
void skin_matrices(std::span<const glm::mat4> world, std::span<const glm::mat4> inverse_bind,
                   std::span<glm::mat4> skin);

// Skinned positions and normals of every vertex of `mesh` under `skin` (one matrix per joint).
void skin_vertices(const SkinnedMesh& mesh, std::span<const glm::mat4> skin,
                   std::span<glm::vec3> positions, std::span<glm::vec3> normals);

// The affine part of `m` as the three rows of a GPU SkinMatrix (shaders/shared/render_layout.h).
inline gpu::SkinMatrix to_skin_matrix(const glm::mat4& m) {
  gpu::SkinMatrix s;
  for (int r = 0; r < 3; ++r) s.rows[r] = glm::vec4(m[0][r], m[1][r], m[2][r], m[3][r]);
  return s;
}

}  // namespace crowdsynth
