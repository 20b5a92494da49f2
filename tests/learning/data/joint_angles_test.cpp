// Joint-angle DOFs: log/exp maps, unwrapping across pi, heading filter, DOF -> pose inverse.
#include "data/joint_angles.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "io/bvh.h"
#include "learning/data/synthetic_walk.h"

namespace crowdsynth::learn {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(JointAngles, LogExpRoundTrip) {
  const glm::dvec3 rs[] = {
      {0, 0, 0}, {1e-8, 0, 0}, {0.3, -0.2, 0.1}, {0, 3.1, 0}, {-2.0, 1.0, 1.5}};
  for (const glm::dvec3& r : rs) {
    const glm::dvec3 back = rotation_log(rotation_exp(r));
    EXPECT_LT(glm::length(back - r), 1e-9) << r.x << " " << r.y << " " << r.z;
  }
  // Angles above pi come back as the equivalent vector of angle 2 pi - |r| about -axis.
  const glm::dvec3 big(0, 0, 4.0);
  EXPECT_LT(glm::length(rotation_log(rotation_exp(big)) - glm::dvec3(0, 0, 4.0 - 2 * kPi)), 1e-9);
}

TEST(JointAngles, UnwrapFollowsARotationAcrossPi) {
  // A rotation about a tilted axis from 0 to 3.5 pi in small steps: log wraps at pi, the
  // unwrapped sequence keeps growing.
  const glm::dvec3 axis = glm::normalize(glm::dvec3(0.3, 1.0, -0.2));
  glm::dvec3 prev = rotation_log(rotation_exp(glm::dvec3(0)));
  double max_raw = 0.0;
  for (int k = 1; k <= 700; ++k) {
    const double angle = 3.5 * kPi * k / 700.0;
    const glm::dvec3 raw = rotation_log(rotation_exp(axis * angle));
    max_raw = std::max(max_raw, glm::length(raw));
    prev = unwrap_rotation_vector(raw, prev);
    ASSERT_LT(glm::length(prev - axis * angle), 1e-8) << "step " << k;
  }
  EXPECT_LE(max_raw, kPi + 1e-9);
}

TEST(JointAngles, UnwrapAtIdentityKeepsThePreviousDirection) {
  const glm::dvec3 prev(0, 0, 2 * kPi - 0.01);
  const glm::dvec3 r = unwrap_rotation_vector(glm::dvec3(0), prev);
  EXPECT_LT(glm::length(r - glm::dvec3(0, 0, 2 * kPi)), 1e-12);
}

TEST(JointAngles, MovingAverageKeepsLinearTrendsAndRemovesThePeriod) {
  std::vector<double> x(200);
  for (int i = 0; i < 200; ++i) x[i] = 0.01 * i + 0.3 * std::sin(2 * kPi * i / 21.0);
  const std::vector<double> y = moving_average(x, 21);
  for (int i = 0; i < 200; ++i) EXPECT_NEAR(y[i], 0.01 * i, i < 10 || i > 189 ? 0.06 : 1e-9) << i;
}

TEST(JointAngles, DofsOfTheSyntheticWalkAndTheirInverse) {
  testing::SyntheticWalk w;
  w.duration_s = 3.0;
  const BvhClip clip =
      parse_bvh(testing::synthetic_walk_bvh(w), "synthetic.bvh", LengthUnit::Centimetres);
  const CanonicalMotion m = retarget_clip(clip, identity_joint_map());
  const JointAngleTrack t = joint_angles(m);
  ASSERT_EQ(t.dofs.rows(), kJointAngleDofCount);
  ASSERT_EQ(t.dofs.cols(), m.frame_count);
  EXPECT_EQ(dof_name(0), "root_height");
  EXPECT_EQ(dof_name(joint_dof(kLFemur)), "lfemur.rx");
  // Walking in place with a +-0.1 rad pelvis yaw: the 1 s heading filter removes the yaw
  // oscillation (period 1 s), so heading stays near 0 and the yaw DOF carries the swing.
  double max_heading = 0.0;
  for (int f = 30; f < m.frame_count - 30; ++f)
    max_heading = std::max(max_heading, std::abs(t.heading[f]));
  EXPECT_LT(max_heading, 0.01);
  // Single-axis joints: the rotation vector is the analytic angle.
  for (int f = 0; f < m.frame_count; f += 3) {
    const double ft = f / w.fps;
    const double ph = std::fmod(ft / w.period_s, 1.0);
    EXPECT_NEAR(t.dofs(joint_dof(kLFemur), f), -w.hip_amplitude_rad * testing::swing_profile(ph),
                1e-6);
    EXPECT_NEAR(t.dofs(kRootHeightDof, f), m.root_position[f].y, 1e-12);
  }
  // Inverse: DOFs + heading -> the motion's local rotations.
  std::vector<glm::dquat> local(canonical_skeleton().joint_count());
  for (int f = 0; f < m.frame_count; f += 11) {
    const double h = pose_from_dofs(t.dofs.col(f), t.heading[f], local);
    EXPECT_DOUBLE_EQ(h, m.root_position[f].y);
    for (size_t i = 0; i < local.size(); ++i)
      EXPECT_GT(std::abs(glm::dot(local[i], m.frame_rotations(f)[i])), 1.0 - 1e-10)
          << f << " " << i;
  }
  EXPECT_THROW(pose_from_dofs(Eigen::VectorXd::Zero(3), 0.0, local), std::invalid_argument);
}

TEST(JointAngles, UnwrappedJointBeyondPiRoundTrips) {
  // One joint spinning 1.5 turns about Y: its DOF goes past pi continuously, and pose_from_dofs
  // still gives the motion's rotation.
  CanonicalMotion m;
  m.source = "spin";
  m.frame_count = 90;
  m.frame_time = 1.0 / 30;
  const int n = canonical_skeleton().joint_count();
  m.local_rotations.assign(static_cast<size_t>(m.frame_count) * n, glm::dquat(1, 0, 0, 0));
  m.root_position.assign(m.frame_count, glm::dvec3(0, 0.85, 0));
  const int head = canonical_skeleton_index(kHead);
  for (int f = 0; f < m.frame_count; ++f)
    m.local_rotations[static_cast<size_t>(f) * n + head] =
        glm::angleAxis(3 * kPi * f / m.frame_count, glm::dvec3(0, 1, 0));
  const JointAngleTrack t = joint_angles(m);
  for (int f = 0; f < m.frame_count; ++f)
    ASSERT_NEAR(t.dofs(joint_dof(kHead) + 1, f), 3 * kPi * f / m.frame_count, 1e-9) << f;
  std::vector<glm::dquat> local(n);
  pose_from_dofs(t.dofs.col(80), 0.0, local);
  EXPECT_GT(std::abs(glm::dot(local[head], m.frame_rotations(80)[head])), 1.0 - 1e-12);
}

}  // namespace
}  // namespace crowdsynth::learn
