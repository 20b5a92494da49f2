// Synergy mixing on the CPU: source interpolation, x_i = m_i + sum_j w_ij s_j(t - tau_ij), style
// blending and the DOF -> rotation conversion, against values computed by hand.
#include <cmath>

#include <gtest/gtest.h>

#include "anim/synergy_mixing.h"

namespace crowdsynth {
namespace {

constexpr double kTwoPi = 6.283185307179586;

// One joint chain (pelvis -> knee -> end), DOFs: root height, knee x (learned) and knee y
// (dropped, fill 0.1); 2 sources of T = 64 samples: cos and sin of one cycle.
SynergyModel tiny_model() {
  SynergyModel m;
  m.skeleton.names = {"pelvis", "knee", "knee_end"};
  m.skeleton.parents = {-1, 0, 1};
  m.skeleton.offsets = {{0, 0.9f, 0}, {0, -0.45f, 0}, {0, -0.45f, 0}};
  m.skeleton.is_end_site = {0, 0, 1};
  m.dofs = {{DofKind::RootHeight, 0, 0, true, 0.0f},
            {DofKind::JointRotation, 1, 0, true, 0.0f},
            {DofKind::JointRotation, 1, 1, false, 0.1f}};
  m.sources = 2;
  m.samples = 64;
  for (int j = 0; j < 2; ++j)
    for (int t = 0; t < 64; ++t)
      m.source_samples.push_back(float(j == 0 ? std::cos(kTwoPi * t / 64) : std::sin(kTwoPi * t / 64)));
  m.delays = {0.0f, 0.0f, 16.0f, 8.0f};  // DOF-major: (height: 0, 0), (knee x: 16, 8)
  SynergyStyle a;
  a.name = "a";
  a.means = {0.9f, 0.5f};
  a.weights = {0.02f, 0.0f, 0.3f, 0.1f};
  SynergyStyle b = a;
  b.name = "b";
  b.means = {0.8f, 0.7f};
  b.weights = {0.0f, 0.04f, 0.1f, 0.3f};
  m.styles = {a, b};
  return m;
}

TEST(SynergyMixing, SourceInterpolationIsPeriodicAndAccurate) {
  const SynergyModel m = tiny_model();
  for (int t = 0; t < 64; ++t) EXPECT_FLOAT_EQ(sample_source(m, 0, t), m.source_samples[t]);
  EXPECT_NEAR(sample_source(m, 0, 64.0 + 3.0), m.source_samples[3], 1e-6);
  EXPECT_NEAR(sample_source(m, 0, -61.0), m.source_samples[3], 1e-6);
  double worst = 0.0;
  for (double t = 0.0; t < 64.0; t += 0.137)
    worst = std::max(worst, std::abs(sample_source(m, 1, t) - std::sin(kTwoPi * t / 64)));
  EXPECT_LT(worst, 2e-4) << "Catmull-Rom of a 64-sample sinusoid";
}

TEST(SynergyMixing, MixesDelayedSourcesWithBlendedWeights) {
  const SynergyModel m = tiny_model();
  std::vector<float> w(4), mean(2), dofs(3);
  const float blend[2] = {0.25f, 0.75f};
  blend_styles(m, blend, w, mean);
  EXPECT_FLOAT_EQ(mean[1], 0.25f * 0.5f + 0.75f * 0.7f);
  EXPECT_FLOAT_EQ(w[2], 0.25f * 0.3f + 0.75f * 0.1f);
  const double t = 20.0;
  const double times[2] = {t, t};
  mix_sources(m, w, mean, times, dofs);
  const double knee = mean[1] + w[2] * std::cos(kTwoPi * (t - 16) / 64) + w[3] * std::sin(kTwoPi * (t - 8) / 64);
  EXPECT_NEAR(dofs[1], knee, 1e-5);
  EXPECT_NEAR(dofs[0], mean[0] + w[0] * std::cos(kTwoPi * t / 64) + w[1] * std::sin(kTwoPi * t / 64), 1e-5);
  EXPECT_FLOAT_EQ(dofs[2], 0.1f) << "a dropped DOF keeps its fill value";
  // An all-zero blend means style 0.
  const float none[2] = {0.0f, 0.0f};
  blend_styles(m, none, w, mean);
  EXPECT_FLOAT_EQ(mean[1], 0.5f);
}

TEST(SynergyMixing, DofsBecomeRotationsAndRootHeight) {
  const SynergyModel m = tiny_model();
  const float dofs[3] = {0.87f, 0.4f, -0.3f};
  std::vector<glm::quat> rot(3);
  const float h = pose_from_dofs(m, dofs, 0.5f, rot);
  EXPECT_FLOAT_EQ(h, 0.87f);
  const glm::quat knee = glm::angleAxis(0.5f, glm::normalize(glm::vec3(0.4f, -0.3f, 0.0f)));
  EXPECT_GT(std::abs(glm::dot(rot[1], knee)), 1.0f - 1e-6f);
  // The pelvis has no rotation DOFs here: it gets the heading alone.
  EXPECT_GT(std::abs(glm::dot(rot[0], glm::angleAxis(0.5f, glm::vec3(0, 1, 0)))), 1.0f - 1e-6f);
  EXPECT_EQ(rot[2], glm::quat(1, 0, 0, 0));
}

}  // namespace
}  // namespace crowdsynth
