#pragma once
// A joint hierarchy in metres: the static part of a character, shared by the BVH loader, forward
// kinematics, mesh generation and (later) the model file. Joints are stored parent-before-child
// (parents[i] < i), so one forward pass over the arrays evaluates the hierarchy.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace crowdsynth {

struct Skeleton {
  // One entry per joint, all arrays the same length.
  std::vector<std::string> names;
  std::vector<int32_t> parents;          // -1 for the root; otherwise < own index
  std::vector<glm::vec3> offsets;        // rest translation from the parent joint, metres
  std::vector<uint8_t> is_end_site;      // 1 for BVH End Site leaves (no rotation channels)

  int joint_count() const { return static_cast<int>(names.size()); }
  // Index of the joint called `name`, or -1.
  int find(std::string_view name) const;
  // Throws std::invalid_argument when the arrays disagree in length or parents are not ordered.
  void validate() const;
};

}  // namespace crowdsynth
