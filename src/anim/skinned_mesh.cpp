#include "anim/skinned_mesh.h"

#include <cmath>
#include <stdexcept>

namespace crowdsynth {
namespace {

bool finite(const glm::vec4& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}
bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("skinned mesh: " + what);
}

}  // namespace

void SkinnedMesh::validate(int joint_count) const {
  const size_t n = positions.size();
  if (normals.size() != n || joints.size() != n || weights.size() != n || colors.size() != n)
    fail("positions (" + std::to_string(n) + "), normals (" + std::to_string(normals.size()) +
         "), joints (" + std::to_string(joints.size()) + "), weights (" +
         std::to_string(weights.size()) + ") and colors (" + std::to_string(colors.size()) +
         ") differ in length");
  if (!uvs.empty() && uvs.size() != n)
    fail("uvs (" + std::to_string(uvs.size()) + ") and positions (" + std::to_string(n) + ") differ in length");
  if (joint_count <= 0) fail("joint count " + std::to_string(joint_count) + " is not positive");
  if (inverse_bind.size() != static_cast<size_t>(joint_count))
    fail("inverse_bind has " + std::to_string(inverse_bind.size()) + " matrices for " +
         std::to_string(joint_count) + " joints");
  if (indices.size() % 3 != 0)
    fail("index count " + std::to_string(indices.size()) + " is not a multiple of 3");
  for (size_t i = 0; i < indices.size(); ++i)
    if (indices[i] >= n)
      fail("index " + std::to_string(i) + " is " + std::to_string(indices[i]) + " but there are " +
           std::to_string(n) + " vertices");
  for (size_t v = 0; v < n; ++v) {
    if (!finite(positions[v]) || !finite(normals[v]) || !finite(weights[v]) || !finite(colors[v]) ||
        (!uvs.empty() && !(std::isfinite(uvs[v].x) && std::isfinite(uvs[v].y))))
      fail("vertex " + std::to_string(v) + " has a non-finite attribute");
    float sum = 0.0f;
    for (int k = 0; k < 4; ++k) {
      if (weights[v][k] < 0.0f)
        fail("vertex " + std::to_string(v) + " has negative weight " +
             std::to_string(weights[v][k]));
      if (joints[v][k] >= joint_count)
        fail("vertex " + std::to_string(v) + " refers to joint " + std::to_string(joints[v][k]) +
             " of " + std::to_string(joint_count));
      sum += weights[v][k];
    }
    if (std::abs(sum - 1.0f) > 1e-4f)
      fail("weights of vertex " + std::to_string(v) + " sum to " + std::to_string(sum));
  }
}

}  // namespace crowdsynth
