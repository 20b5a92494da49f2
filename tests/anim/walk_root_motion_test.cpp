// Foot-contact root motion of a synthesized walk: the planted ankle stays put between switches,
// the walk covers the style's distance, the planted toe slides less than with the
// constant-speed root (export-bvh / export-gltf --root), and the pelvis moves on steadily (the
// legs, not the root, take up the stance foot's uneven motion).
#include "anim/walk_root_motion.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "anim/forward_kinematics.h"
#include "anim/humanoid_mesh.h"
#include "anim/skinning.h"
#include "anim/sole_points.h"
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
  for (const char* style : {"straight", "angry", "veer_left"}) {
    SynthesizedWalk walk =
        synthesize_walk(m, one_hot(style), 600, 1.0 / 60.0, SynergyCrowd::Drive::Oscillators);
    const SynthesizedWalk constant = walk;
    plant_walk_feet(m, walk);
    const Skeleton& sk = m.skeleton;
    const int joints = sk.joint_count();
    int lfoot = -1, rfoot = -1, ltoes = -1, rtoes = -1;
    for (int j = 0; j < joints; ++j) {
      if (sk.names[j] == "lfoot") lfoot = j;
      if (sk.names[j] == "rfoot") rfoot = j;
      if (sk.names[j] == "ltoes") ltoes = j;
      if (sk.names[j] == "rtoes") rtoes = j;
    }
    ASSERT_GE(ltoes, 0);
    ASSERT_GE(rtoes, 0);
    std::vector<glm::vec3> translations = sk.offsets;
    std::vector<glm::mat4> world(static_cast<size_t>(joints));
    std::vector<glm::vec2> left, right;
    std::vector<float> left_yaw, right_yaw;  // heading of ankle -> toe joint
    auto yaw = [&](int ankle, int toe) {
      const glm::vec3 d = glm::vec3(world[size_t(toe)][3] - world[size_t(ankle)][3]);
      return std::atan2(d.x, d.z);
    };
    for (int f = 0; f < walk.frame_count; ++f) {
      translations[0] = walk.root_positions[size_t(f)];
      forward_kinematics(
          sk, std::span<const glm::quat>(walk.local_rotations).subspan(size_t(f) * joints, joints),
          translations, glm::mat4(1.0f), world);
      left.push_back({world[size_t(lfoot)][3].x, world[size_t(lfoot)][3].z});
      right.push_back({world[size_t(rfoot)][3].x, world[size_t(rfoot)][3].z});
      left_yaw.push_back(yaw(lfoot, ltoes));
      right_yaw.push_back(yaw(rfoot, rtoes));
    }
    // In every frame one ankle, the planted one, stays where it was the frame before, and keeps
    // its heading (a veering pelvis turned it by about 0.15 degrees a frame).
    int held_before = -1;  // the foot held still over the previous frame interval
    for (int f = 1; f < walk.frame_count; ++f) {
      const float dl = glm::length(left[f] - left[f - 1]), dr = glm::length(right[f] - right[f - 1]);
      EXPECT_LT(std::min(dl, dr), 1e-4f) << style << " frame " << f;
      const int held = dl < dr ? 0 : 1;
      if (held == held_before) {  // planted before this interval too (not its landing frame)
        const float turn = held == 0 ? left_yaw[f] - left_yaw[f - 1] : right_yaw[f] - right_yaw[f - 1];
        EXPECT_LT(std::fabs(turn), 1e-4f) << style << " frame " << f;
      }
      held_before = held;
    }
    // The walk covers the style's distance: its path is as long as the constant-speed root's
    // (which moves at the style's speed) within 5 % (6 % veering).
    double path = 0.0, style_path = 0.0;
    for (int f = 1; f < walk.frame_count; ++f) {
      const glm::vec3 a = walk.root_positions[size_t(f)] - walk.root_positions[size_t(f - 1)];
      const glm::vec3 b =
          constant.root_positions[size_t(f)] - constant.root_positions[size_t(f - 1)];
      path += glm::length(glm::vec2(a.x, a.z));
      style_path += glm::length(glm::vec2(b.x, b.z));
    }
    // (veer_left's foot-anchored path is 5.0 % shorter than its constant-speed one: 1.21 against
    // 1.27 m/s in docs/feet.md; a curved walk's stance feet do not sweep its full arc.)
    const double share = std::string(style) == "veer_left" ? 0.06 : 0.05;
    EXPECT_NEAR(path, style_path, share * style_path) << style;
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

// Calls fn(frame, soles) for every frame of `walk`, its humanoid's sole points skinned.
template <class Fn>
void for_each_sole_sample(const SynergyModel& m, const SynthesizedWalk& walk, Fn&& fn) {
  const Skeleton& sk = m.skeleton;
  const SkinnedMesh mesh = make_humanoid_mesh(sk);
  const SolePoints soles = make_sole_points(mesh, sk);
  const size_t joints = size_t(sk.joint_count());
  std::vector<glm::vec3> translations = sk.offsets;
  std::vector<glm::mat4> world(joints);
  std::vector<gpu::SkinMatrix> skin(joints);
  SoleSample s;
  for (int f = 0; f < walk.frame_count; ++f) {
    translations[0] = walk.root_positions[size_t(f)];
    forward_kinematics(sk, std::span<const glm::quat>(walk.local_rotations).subspan(size_t(f) * joints, joints),
                       translations, glm::mat4(1.0f), world);
    for (size_t j = 0; j < joints; ++j) skin[j] = to_skin_matrix(world[j] * mesh.inverse_bind[j]);
    skin_sole_points(soles, skin, s);
    fn(f, s);
  }
}

// A swinging foot clears the ground: in every style, wherever the toe point moves faster than
// 2.5 m/s (a foot in full swing), the humanoid's lowest sole vertex is at least 1 cm up. The model's
// CMU styles bring the landing foot down toe first (straight: 3 mm over the floor at 4 m/s) and
// brisk's heel skims the floor before it lands; the exports lift them (walk_root_motion.h, step 4).
TEST(WalkRootMotion, SwingingFeetClearTheGround) {
  const SynergyModel& m = model();
  const double dt = 1.0 / 30.0;
  for (const SynergyStyle& st : m.styles) {
    SynthesizedWalk walk = synthesize_walk(m, one_hot(st.name.c_str()), 600, dt, SynergyCrowd::Drive::Oscillators);
    plant_walk_feet(m, walk);
    SoleSample prev;
    float lowest_fast = INFINITY;
    int fast = 0;
    for_each_sole_sample(m, walk, [&](int f, const SoleSample& s) {
      for (int k = 0; f > 0 && k < 2; ++k) {
        const float speed = glm::length(glm::vec2(s.toe[k].x - prev.toe[k].x, s.toe[k].z - prev.toe[k].z)) / float(dt);
        if (speed <= 2.5f) continue;
        ++fast;
        lowest_fast = std::min(lowest_fast, s.lowest[k]);
      }
      prev = s;
    });
    EXPECT_GT(fast, 100) << st.name;
    EXPECT_GE(lowest_fast, 0.01f) << st.name;
  }
}

// No foot goes into the ground, planted or not: the humanoid's lowest sole vertex stays above
// -1 mm on every frame of every style (walk_root_motion.h, step 4). Measured without that step
// (learner 0.5 model): 6 of 7 styles fail, down to -0.5..-2.3 cm (veer_right's stance sole -1.5 cm:
// a planted foot pushing off toe down into the floor); with it -0.0 cm.
TEST(WalkRootMotion, NoFootGoesIntoTheGround) {
  const SynergyModel& m = model();
  for (const SynergyStyle& st : m.styles) {
    SynthesizedWalk walk = synthesize_walk(m, one_hot(st.name.c_str()), 600, 1.0 / 30.0, SynergyCrowd::Drive::Oscillators);
    plant_walk_feet(m, walk);
    float lowest = INFINITY;
    for_each_sole_sample(m, walk, [&](int, const SoleSample& s) { lowest = std::min({lowest, s.lowest[0], s.lowest[1]}); });
    EXPECT_GE(lowest, -0.001f) << st.name;
  }
}

}  // namespace
}  // namespace crowdsynth
