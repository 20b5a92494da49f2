#include "anim/skinning.h"

#include <cassert>

namespace crowdsynth {

void skin_matrices(std::span<const glm::mat4> world, std::span<const glm::mat4> inverse_bind,
                   std::span<glm::mat4> skin) {
  assert(world.size() == inverse_bind.size() && skin.size() == world.size());
  for (size_t j = 0; j < world.size(); ++j) skin[j] = world[j] * inverse_bind[j];
}

void skin_vertices(const SkinnedMesh& mesh, std::span<const glm::mat4> skin,
                   std::span<glm::vec3> positions, std::span<glm::vec3> normals) {
  assert(positions.size() == mesh.vertex_count() && normals.size() == mesh.vertex_count());
  for (size_t v = 0; v < mesh.vertex_count(); ++v) {
    glm::mat4 m(0.0f);
    for (int k = 0; k < 4; ++k) m += mesh.weights[v][k] * skin[mesh.joints[v][k]];
    positions[v] = glm::vec3(m * glm::vec4(mesh.positions[v], 1.0f));
    glm::vec3 n = glm::mat3(m) * mesh.normals[v];
    float len = glm::length(n);
    normals[v] = len > 0.0f ? n / len : n;
  }
}

}  // namespace crowdsynth
