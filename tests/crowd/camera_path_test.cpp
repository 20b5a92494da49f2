// Scene cameras (crowd/camera_path.h): keyed paths pass through their keys, the smooth one is C1
// in time (measured numerically across every key) and never overshoots, the linear one is the
// original scene format's; the follow camera converges to character + offset, lags a walker by the
// critically damped spring's 2 v / omega, and never jumps.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "crowd/camera_path.h"

namespace crowdsynth {
namespace {

std::vector<CameraKey> keys() {
  // Uneven times, a turn (x rises then falls), a climb and a zoom.
  return {{0.0, {0.0f, 2.0f, -10.0f}, {0.0f, 1.0f, 0.0f}, 40.0f},
          {1.5, {6.0f, 3.0f, -8.0f}, {1.0f, 1.0f, 0.0f}, 35.0f},
          {2.0, {9.0f, 5.0f, -2.0f}, {2.0f, 1.5f, 1.0f}, 30.0f},
          {4.5, {4.0f, 5.0f, 6.0f}, {2.0f, 1.0f, 3.0f}, 50.0f}};
}

glm::vec3 position(const std::vector<CameraKey>& k, CameraInterpolation m, double t) {
  return camera_keys_at(k, m, t).position;
}

TEST(CameraPath, BothInterpolationsPassThroughEveryKeyAndHoldTheEnds) {
  const std::vector<CameraKey> k = keys();
  for (CameraInterpolation m : {CameraInterpolation::Linear, CameraInterpolation::Smooth}) {
    for (const CameraKey& key : k) {
      const CameraPose p = camera_keys_at(k, m, key.t);
      EXPECT_EQ(p.position, key.position);
      EXPECT_EQ(p.target, key.target);
      EXPECT_EQ(p.fov_y_degrees, key.fov_y_degrees);
    }
    EXPECT_EQ(position(k, m, -3.0), k.front().position);
    EXPECT_EQ(position(k, m, 99.0), k.back().position);
  }
  const std::vector<CameraKey> one = {k[1]};
  EXPECT_EQ(position(one, CameraInterpolation::Smooth, 0.3), k[1].position);
}

TEST(CameraPath, LinearIsTheOriginalGlmMix) {
  const std::vector<CameraKey> k = keys();
  const double t = 1.7;
  const float u = float((t - 1.5) / 0.5);
  EXPECT_EQ(position(k, CameraInterpolation::Linear, t), glm::mix(k[1].position, k[2].position, u));
  EXPECT_EQ(camera_keys_at(k, CameraInterpolation::Linear, t).target,
            glm::mix(k[1].target, k[2].target, u));
}

TEST(CameraPath, SmoothIsC1InTimeAcrossEveryKeyAndLinearIsNot) {
  const std::vector<CameraKey> k = keys();
  const double h = 1e-4;
  auto velocity_jump = [&](CameraInterpolation m, double t) {
    const glm::dvec3 left = (glm::dvec3(position(k, m, t)) - glm::dvec3(position(k, m, t - h))) / h;
    const glm::dvec3 right =
        (glm::dvec3(position(k, m, t + h)) - glm::dvec3(position(k, m, t))) / h;
    return glm::length(right - left);
  };
  // Interior keys, and the ends where the path meets the held pose.
  for (const CameraKey& key : k) {
    SCOPED_TRACE(key.t);
    // Float positions: one-sided differences carry ~1e-6 / 1e-4 noise, plus O(h) curvature terms.
    EXPECT_LT(velocity_jump(CameraInterpolation::Smooth, key.t), 0.05);
  }
  // The linear path kinks at key 1 (velocity 4 m/s in x before it, 6 m/s after).
  EXPECT_GT(velocity_jump(CameraInterpolation::Linear, k[1].t), 1.0);
  // And the smooth path's velocity is continuous everywhere in between, too (sampled).
  double worst = 0.0;
  for (double t = 0.01; t < 4.5; t += 0.0371)
    worst = std::max(worst, velocity_jump(CameraInterpolation::Smooth, t));
  EXPECT_LT(worst, 0.05);
}

TEST(CameraPath, SmoothNeverOvershootsTheKeys) {
  const std::vector<CameraKey> k = keys();
  for (size_t i = 0; i + 1 < k.size(); ++i) {
    for (int s = 0; s <= 100; ++s) {
      const double t = k[i].t + (k[i + 1].t - k[i].t) * s / 100.0;
      const CameraPose p = camera_keys_at(k, CameraInterpolation::Smooth, t);
      for (int c = 0; c < 3; ++c) {
        EXPECT_GE(p.position[c], std::min(k[i].position[c], k[i + 1].position[c]) - 1e-5f);
        EXPECT_LE(p.position[c], std::max(k[i].position[c], k[i + 1].position[c]) + 1e-5f);
      }
      EXPECT_GE(p.fov_y_degrees, std::min(k[i].fov_y_degrees, k[i + 1].fov_y_degrees) - 1e-4f);
      EXPECT_LE(p.fov_y_degrees, std::max(k[i].fov_y_degrees, k[i + 1].fov_y_degrees) + 1e-4f);
    }
  }
  // y is flat between keys 2 and 3 (5 m both): it stays exactly there, no dip or bump.
  EXPECT_EQ(position(k, CameraInterpolation::Smooth, 3.1).y, 5.0f);
}

TEST(CameraPath, FollowStartsOnTheCharacterAndConvergesToTheOffset) {
  CameraFollowSpec spec;
  spec.offset = {1.0f, 3.0f, -6.0f};
  spec.target_height = 1.2f;
  spec.smoothing = 0.4f;
  FollowCamera cam(spec, {2.0f, 3.0f});
  EXPECT_EQ(cam.pose().position, glm::vec3(3.0f, 3.0f, -3.0f));
  EXPECT_EQ(cam.pose().target, glm::vec3(2.0f, 1.2f, 3.0f));
  // The character jumps 5 m (a teleport, the worst case) and stays: the camera glides there.
  const glm::vec2 goal(7.0f, 3.0f);
  double previous_distance = 5.0;
  glm::vec3 previous = cam.pose().position;
  for (int i = 0; i < 600; ++i) {  // 10 s at 60 Hz
    cam.step(1.0 / 60.0, goal);
    const glm::vec3 now = cam.pose().position;
    // Never jumps: at most the spring's peak speed (omega x distance / e = 4.6 m/s) x dt per step.
    EXPECT_LT(glm::length(now - previous), 5.0 / 0.4 / std::exp(1.0) / 60.0 + 1e-4);
    // Critically damped from rest: the distance to the goal never grows (no overshoot).
    const double d = glm::length(cam.tracked() - goal);
    EXPECT_LE(d, previous_distance + 1e-6);
    previous_distance = d;
    previous = now;
  }
  EXPECT_NEAR(glm::length(cam.pose().position - (glm::vec3(goal.x, 0.0f, goal.y) + spec.offset)),
              0.0f, 1e-4f);
}

TEST(CameraPath, FollowLagsAWalkerByTwoVelocitiesOverOmega) {
  CameraFollowSpec spec;
  spec.smoothing = 0.5f;  // omega = 2 /s
  FollowCamera cam(spec, {0.0f, 0.0f});
  const glm::vec2 v(1.2f, -0.4f);
  double t = 0.0;
  for (int i = 0; i < 1200; ++i) {
    t += 1.0 / 60.0;
    cam.step(1.0 / 60.0, glm::vec2(v * float(t)));
  }
  // Steady state of x'' = -2 w x' - w^2 (x - v t): x = v t - 2 v / w. The target is held at its
  // end-of-step value through each step, v dt / 2 ahead on average, which takes that much off.
  const glm::vec2 lag = glm::vec2(v * float(t)) - cam.tracked();
  const glm::vec2 expected = v * float(2.0 * 0.5 - 0.5 / 60.0);
  EXPECT_NEAR(lag.x, expected.x, 0.002f);
  EXPECT_NEAR(lag.y, expected.y, 0.002f);
  EXPECT_NEAR(cam.velocity().x, v.x, 1e-3f);
}

TEST(CameraPath, FollowIsIndependentOfHowTheStepsAreSplit) {
  // The exact spring solution: one 0.2 s step equals two 0.1 s steps for a target at rest.
  CameraFollowSpec spec;
  FollowCamera a(spec, {0.0f, 0.0f}), b(spec, {0.0f, 0.0f});
  a.step(0.2, {3.0f, 1.0f});
  b.step(0.1, {3.0f, 1.0f});
  b.step(0.1, {3.0f, 1.0f});
  EXPECT_NEAR(a.tracked().x, b.tracked().x, 1e-6f);
  EXPECT_NEAR(a.velocity().y, b.velocity().y, 1e-6f);
}

}  // namespace
}  // namespace crowdsynth
