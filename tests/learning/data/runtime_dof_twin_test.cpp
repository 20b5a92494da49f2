// Twin test across the learner/runtime boundary: the runtime's pose_from_dofs (src/anim) with the
// DOF layout the learner writes into the model file gives the same canonical local rotations and
// root height as the learner's own inverse (learning/joint_angles.h).
#include <random>

#include <gtest/gtest.h>

#include "anim/synergy_mixing.h"
#include "data/canonical_skeleton.h"
#include "data/joint_angles.h"
#include "primitives/model_builder.h"

namespace crowdsynth {
namespace {

TEST(RuntimeDofTwin, PoseFromDofsMatchesTheLearner) {
  learn::MocapDatasetReport report;
  for (int d = 0; d < learn::kJointAngleDofCount; ++d) report.kept_dofs.push_back(d);
  SynergyModel model;
  model.skeleton = learn::canonical_skeleton();
  model.dofs = learn::canonical_dof_channels(report);
  ASSERT_EQ(model.dofs.size(), size_t(learn::kJointAngleDofCount));
  const int joints = model.skeleton.joint_count();

  std::mt19937_64 rng(5);
  std::normal_distribution<double> angle(0.0, 0.7);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd dofs(learn::kJointAngleDofCount);
    for (int d = 0; d < dofs.size(); ++d) dofs[d] = angle(rng);
    dofs[learn::kRootHeightDof] = 0.9 + 0.05 * angle(rng);
    const double heading = 2.0 * angle(rng);
    std::vector<glm::dquat> expected(joints);
    const double h_learn = learn::pose_from_dofs(dofs, heading, expected);
    std::vector<float> f(dofs.size());
    for (int d = 0; d < dofs.size(); ++d) f[d] = static_cast<float>(dofs[d]);
    std::vector<glm::quat> actual(joints);
    const float h_runtime = pose_from_dofs(model, f, static_cast<float>(heading), actual);
    EXPECT_NEAR(h_runtime, h_learn, 1e-6);
    for (int j = 0; j < joints; ++j) {
      // Same rotation up to the quaternion sign.
      const double dot = std::abs(glm::dot(glm::dquat(actual[j]), expected[j]));
      EXPECT_GT(dot, 1.0 - 1e-5) << "joint " << model.skeleton.names[j] << " trial " << trial;
    }
  }
}

}  // namespace
}  // namespace crowdsynth
