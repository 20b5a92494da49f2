// Foot-contact root motion of a synthesized walk: the planted ankle stays put between switches,
// the walk covers the style's distance, the planted toe slides less than with the
// constant-speed root (export-bvh / export-gltf --root), and the pelvis moves on steadily (the
// legs, not the root, take up the stance foot's uneven motion).
#include "anim/walk_root_motion.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "anim/forward_kinematics.h"
#include "anim/humanoid_mesh.h"
#include "anim/walk_ground.h"
#include "io/model_file.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

const SynergyModel& model() {
  static const SynergyModel m = load_model(test::source_dir() / "assets" / "default_model.csm");
  return m;
}

std::vector<float> one_hot(const char* style) {
  std::vector<float> b(model().styles.size(), 0.0f);
  for (size_t s = 0; s < b.size(); ++s) b[s] = model().styles[s].name == style ? 1.0f : 0.0f;
  return b;
}

TEST(WalkRootMotion, PlantedAnkleStaysAndTheWalkCoversItsDistance) {
  const SynergyModel& m = model();
  for (const char* style : {"straight", "angry"}) {
    SynthesizedWalk walk =
        synthesize_walk(m, one_hot(style), 600, 1.0 / 60.0, SynergyCrowd::Drive::Oscillators);
    const SynthesizedWalk constant = walk;
    plant_walk_feet(m, walk);
    const Skeleton& sk = m.skeleton;
    const int joints = sk.joint_count();
    int lfoot = -1, rfoot = -1;
    for (int j = 0; j < joints; ++j) {
      if (sk.names[j] == "lfoot") lfoot = j;
      if (sk.names[j] == "rfoot") rfoot = j;
    }
    std::vector<glm::vec3> translations = sk.offsets;
    std::vector<glm::mat4> world(static_cast<size_t>(joints));
    std::vector<glm::vec2> left, right;
    for (int f = 0; f < walk.frame_count; ++f) {
      translations[0] = walk.root_positions[size_t(f)];
      forward_kinematics(
          sk, std::span<const glm::quat>(walk.local_rotations).subspan(size_t(f) * joints, joints),
          translations, glm::mat4(1.0f), world);
      left.push_back({world[size_t(lfoot)][3].x, world[size_t(lfoot)][3].z});
      right.push_back({world[size_t(rfoot)][3].x, world[size_t(rfoot)][3].z});
    }
    // In every frame one ankle, the planted one, stays where it was the frame before.
    for (int f = 1; f < walk.frame_count; ++f) {
      const float still =
          std::min(glm::length(left[f] - left[f - 1]), glm::length(right[f] - right[f - 1]));
      EXPECT_LT(still, 1e-4f) << style << " frame " << f;
    }
    // The walk covers the style's distance: its path is as long as the constant-speed root's
    // (which moves at the style's speed) within 5 %.
    double path = 0.0, style_path = 0.0;
    for (int f = 1; f < walk.frame_count; ++f) {
      const glm::vec3 a = walk.root_positions[size_t(f)] - walk.root_positions[size_t(f - 1)];
      const glm::vec3 b =
          constant.root_positions[size_t(f)] - constant.root_positions[size_t(f - 1)];
      path += glm::length(glm::vec2(a.x, a.z));
      style_path += glm::length(glm::vec2(b.x, b.z));
    }
    EXPECT_NEAR(path, style_path, 0.05 * style_path) << style;
    const SkinnedMesh mesh = make_humanoid_mesh(sk);
    const StyleGroundReport planted = measure_walk_ground(m, mesh, walk, style);
    const StyleGroundReport gliding = measure_walk_ground(m, mesh, constant, style);
    EXPECT_LT(planted.slide_mean, 0.7 * gliding.slide_mean) << style;
    // The mocap's steady walks ripple 0.19-0.30 (CMU 16) and 0.39-0.65 (100STYLE) at 30-60 fps
    // (docs/feet.md); the ankle-anchored root alone rippled 1.0-1.6.
    EXPECT_LT(planted.pelvis_ripple, 0.3) << style;
    EXPECT_GT(planted.windows, 5) << style;
  }
}

}  // namespace
}  // namespace crowdsynth
