// Two-bone leg IK: a reachable ankle target is met with the bones' lengths and the foot's world
// orientation kept and the knee in its bend plane; a target out of reach is met as far as the
// leg goes along the line from the hip; the other joints do not move.
#include "anim/leg_ik.h"

#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "anim/forward_kinematics.h"
#include "io/model_file.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

const Skeleton& skeleton() {
  static const SynergyModel m = load_model(test::source_dir() / "assets" / "default_model.csm");
  return m.skeleton;
}

glm::quat rotation_of(const glm::mat4& m) {
  return glm::normalize(glm::quat_cast(glm::mat3(m)));
}

// A walking-like pose: hips flexed, knees bent, a random pelvis turn.
std::vector<glm::quat> bent_pose(std::mt19937& rng) {
  const Skeleton& sk = skeleton();
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<glm::quat> q(size_t(sk.joint_count()), glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  q[0] = glm::angleAxis(0.3f * u(rng), glm::vec3(0, 1, 0)) *
         glm::angleAxis(0.1f * u(rng), glm::vec3(1, 0, 0));
  for (int side = 0; side < 2; ++side) {
    const LegJoints leg = find_leg(sk, side);
    q[size_t(leg.hip)] = glm::angleAxis(-0.4f * u(rng), glm::vec3(1, 0, 0)) *
                         glm::angleAxis(0.1f * u(rng), glm::vec3(0, 0, 1));
    q[size_t(leg.knee)] = glm::angleAxis(0.3f + 0.3f * u(rng), glm::vec3(1, 0, 0));
    q[size_t(leg.ankle)] = glm::angleAxis(0.2f * u(rng), glm::vec3(1, 0, 0));
  }
  return q;
}

std::vector<glm::mat4> pose_world(std::span<const glm::quat> q) {
  const Skeleton& sk = skeleton();
  std::vector<glm::vec3> t = sk.offsets;
  t[0] = glm::vec3(0.3f, 0.95f, -0.2f);
  std::vector<glm::mat4> w(size_t(sk.joint_count()));
  forward_kinematics(sk, q, t, glm::mat4(1.0f), w);
  return w;
}

TEST(LegIk, ReachableTargetsAreMetKeepingTheFootAndTheKneePlane) {
  const Skeleton& sk = skeleton();
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int reachable = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<glm::quat> q = bent_pose(rng);
    const std::vector<glm::mat4> before = pose_world(q);
    const int side = trial % 2;
    const LegJoints leg = find_leg(sk, side);
    const glm::vec3 a = glm::vec3(before[size_t(leg.ankle)][3]);
    const glm::vec3 target =
        a + 0.06f * glm::vec3(u(rng), 0.3f * u(rng), u(rng));  // planted-foot sized moves
    const glm::vec3 h0 = glm::vec3(before[size_t(leg.hip)][3]);
    const float l1 = glm::length(sk.offsets[size_t(leg.knee)]),
                l2 = glm::length(sk.offsets[size_t(leg.ankle)]);
    if (glm::length(target - h0) > 0.99f * (l1 + l2)) continue;  // out of reach: the next test
    ++reachable;
    const glm::vec3 reached = solve_leg_ik(sk, leg, before, target, q);
    const std::vector<glm::mat4> after = pose_world(q);
    EXPECT_LT(glm::length(reached - target), 1e-5f) << trial;
    EXPECT_LT(glm::length(glm::vec3(after[size_t(leg.ankle)][3]) - target), 2e-5f) << trial;
    // The foot keeps its world orientation; the hip does not move.
    const float turn = glm::angle(glm::inverse(rotation_of(before[size_t(leg.ankle)])) *
                                  rotation_of(after[size_t(leg.ankle)]));
    EXPECT_LT(std::min(turn, 2.0f * glm::pi<float>() - turn), 1e-3f) << trial;
    EXPECT_LT(
        glm::length(glm::vec3(after[size_t(leg.hip)][3]) - glm::vec3(before[size_t(leg.hip)][3])),
        1e-6f);
    // The knee stays in the plane through hip, knee and the new ankle it bent in before: the
    // plane's normal is turned only by the hip's swing, and the knee points the same way.
    const glm::vec3 h = glm::vec3(after[size_t(leg.hip)][3]);
    const glm::vec3 n0 = glm::normalize(
        glm::cross(glm::vec3(before[size_t(leg.ankle)][3]) - glm::vec3(before[size_t(leg.knee)][3]),
                   h - glm::vec3(before[size_t(leg.knee)][3])));
    const glm::vec3 n1 = glm::normalize(glm::cross(target - glm::vec3(after[size_t(leg.knee)][3]),
                                                   h - glm::vec3(after[size_t(leg.knee)][3])));
    EXPECT_GT(glm::dot(n0, n1), 0.9f) << trial;  // small target moves turn the plane little
    // The other leg and the upper body are untouched.
    const LegJoints other = find_leg(sk, 1 - side);
    for (int j : {other.hip, other.knee, other.ankle, 0})
      EXPECT_LT(glm::length(glm::vec3(after[size_t(j)][3]) - glm::vec3(before[size_t(j)][3])),
                1e-6f);
  }
  EXPECT_GT(reachable, 100);
}

TEST(LegIk, TargetsOutOfReachAreMetAsFarAsTheLegGoes) {
  const Skeleton& sk = skeleton();
  std::mt19937 rng(11);
  std::vector<glm::quat> q = bent_pose(rng);
  const std::vector<glm::mat4> before = pose_world(q);
  const LegJoints leg = find_leg(sk, 0);
  const glm::vec3 h = glm::vec3(before[size_t(leg.hip)][3]);
  const float reach =
      glm::length(sk.offsets[size_t(leg.knee)]) + glm::length(sk.offsets[size_t(leg.ankle)]);
  const glm::vec3 dir = glm::normalize(glm::vec3(0.2f, -1.0f, 0.3f));
  const glm::vec3 target = h + 1.5f * reach * dir;
  const glm::vec3 reached = solve_leg_ik(sk, leg, before, target, q);
  const std::vector<glm::mat4> after = pose_world(q);
  const glm::vec3 a = glm::vec3(after[size_t(leg.ankle)][3]);
  EXPECT_LT(glm::length(reached - a), 1e-5f);
  EXPECT_NEAR(glm::length(target - a), 0.5f * reach, 1e-3f);
  EXPECT_NEAR(glm::length(a - h), reach, 1e-3f);
  EXPECT_GT(glm::dot(glm::normalize(a - h), dir), 0.9999f);
}

TEST(LegIk, MissingLegJointsAreRefused) {
  Skeleton s = skeleton();
  s.names[size_t(s.find("rtibia"))] = "rshin";
  EXPECT_NO_THROW(find_leg(s, 0));
  EXPECT_THROW(find_leg(s, 1), std::invalid_argument);
}

}  // namespace
}  // namespace crowdsynth
