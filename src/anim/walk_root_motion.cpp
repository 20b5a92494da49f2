#include "anim/walk_root_motion.h"

#include <stdexcept>
#include <string>
#include <vector>

#include "anim/forward_kinematics.h"

namespace crowdsynth {
namespace {

// 5 mm: above the frame-to-frame jitter of two planted ankles in double support (< 2 mm in the
// synthesized styles), far below a swing foot's lift (> 5 cm), so the planted foot changes once
// per step, when the landing foot has settled.
constexpr float kPlantSwitchMargin = 0.005f;

int joint_of(const Skeleton& s, const char* name) {
  for (int j = 0; j < s.joint_count(); ++j)
    if (s.names[j] == name) return j;
  throw std::invalid_argument(std::string("plant_walk_feet: the skeleton has no joint \"") + name + "\"");
}

}  // namespace

void plant_walk_feet(const SynergyModel& model, SynthesizedWalk& walk) {
  const Skeleton& sk = model.skeleton;
  const int joints = sk.joint_count();
  if (walk.local_rotations.size() != size_t(walk.frame_count) * size_t(joints) ||
      walk.root_positions.size() != size_t(walk.frame_count))
    throw std::invalid_argument("plant_walk_feet: the walk does not match the model's skeleton");
  const int feet[2] = {joint_of(sk, "lfoot"), joint_of(sk, "rfoot")};
  std::vector<glm::vec3> translations = sk.offsets;
  std::vector<glm::mat4> world(static_cast<size_t>(joints));
  glm::vec2 prev_rel[2]{};
  int planted = -1;
  for (int f = 0; f < walk.frame_count; ++f) {
    glm::vec3& root = walk.root_positions[size_t(f)];
    translations[0] = glm::vec3(0.0f, root.y, 0.0f);
    const std::span<const glm::quat> rotations(walk.local_rotations.data() + size_t(f) * size_t(joints), size_t(joints));
    forward_kinematics(sk, rotations, translations, glm::mat4(1.0f), world);
    glm::vec2 rel[2];
    float height[2];
    for (int k = 0; k < 2; ++k) {
      rel[k] = glm::vec2(world[size_t(feet[k])][3].x, world[size_t(feet[k])][3].z);
      height[k] = world[size_t(feet[k])][3].y;
    }
    if (planted < 0) planted = height[0] <= height[1] ? 0 : 1;
    else if (height[1 - planted] < height[planted] - kPlantSwitchMargin) planted = 1 - planted;
    if (f > 0) {
      const glm::vec3& before = walk.root_positions[size_t(f - 1)];
      const glm::vec2 xz = glm::vec2(before.x, before.z) + prev_rel[planted] - rel[planted];
      root.x = xz.x;
      root.z = xz.y;
    }
    prev_rel[0] = rel[0];
    prev_rel[1] = rel[1];
  }
}

}  // namespace crowdsynth
