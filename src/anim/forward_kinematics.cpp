#include "anim/forward_kinematics.h"

#include <algorithm>
#include <cassert>

namespace crowdsynth {
namespace {

// T(t) * R(q) as one matrix: the rotation in the upper 3x3, the translation in column 3.
glm::mat4 translate_rotate(const glm::vec3& t, const glm::quat& q) {
  glm::mat4 m = glm::mat4_cast(q);
  m[3] = glm::vec4(t, 1.0f);
  return m;
}

}  // namespace

void forward_kinematics(const Skeleton& skeleton, std::span<const glm::quat> local_rotations,
                        std::span<const glm::vec3> local_translations,
                        const glm::mat4& root_transform, std::span<glm::mat4> world) {
  assert(local_rotations.size() == skeleton.parents.size());
  assert(local_translations.size() == skeleton.parents.size());
  assert(world.size() == skeleton.parents.size());
  // Release builds stop at the shortest span instead of reading or writing past one.
  const size_t n = std::min(
      {skeleton.parents.size(), local_rotations.size(), local_translations.size(), world.size()});
  for (size_t i = 0; i < n; ++i) {
    const int32_t parent = skeleton.parents[i];
    assert(parent < static_cast<int32_t>(i));
    // A parent that is not before its child (an invalid skeleton) is treated as the root.
    const bool has_parent = parent >= 0 && static_cast<size_t>(parent) < i;
    const glm::mat4& base = has_parent ? world[parent] : root_transform;
    world[i] = base * translate_rotate(local_translations[i], local_rotations[i]);
  }
}

void rest_pose(const Skeleton& skeleton, std::span<glm::mat4> world) {
  assert(skeleton.offsets.size() == skeleton.parents.size());
  assert(world.size() == skeleton.parents.size());
  const size_t n = std::min({skeleton.parents.size(), skeleton.offsets.size(), world.size()});
  for (size_t i = 0; i < n; ++i) {
    const int32_t parent = skeleton.parents[i];
    assert(parent < static_cast<int32_t>(i));
    glm::mat4 local(1.0f);
    local[3] = glm::vec4(skeleton.offsets[i], 1.0f);
    const bool has_parent = parent >= 0 && static_cast<size_t>(parent) < i;
    world[i] = has_parent ? world[parent] * local : local;
  }
}

std::vector<glm::vec3> rest_positions(const Skeleton& skeleton) {
  std::vector<glm::mat4> world(skeleton.parents.size());
  rest_pose(skeleton, world);
  std::vector<glm::vec3> out;
  for (const glm::mat4& m : world) out.emplace_back(m[3]);
  return out;
}

}  // namespace crowdsynth
