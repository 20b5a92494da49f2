// Navigation dynamics: the goal term alone turns to the goal, the predictive term turns earlier
// than the instantaneous one on a collision course, two walkers head-on pass and arrive, a
// 200-character crossing stays under a measured collision bound, and results do not depend on
// the thread count.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "crowd/navigation.h"
#include "crowd_test_util.h"

namespace crowdsynth {
namespace {

// Kinematic point walkers (no animation): heading by the navigation dynamics, constant speed.
struct Points {
  std::vector<glm::vec2> p, v;
  std::vector<float> phi, goal, rate;
  void advance(float dt, float speed) {
    for (size_t i = 0; i < p.size(); ++i) {
      phi[i] += dt * rate[i];
      v[i] = speed * glm::vec2(std::sin(phi[i]), std::cos(phi[i]));
      p[i] += dt * v[i];
    }
  }
};

TEST(Navigation, GoalTermAloneConvergesToTheGoalHeading) {
  NavigationSystem nav(NavigationParams{});
  Points w{{glm::vec2(0)}, {glm::vec2(0)}, {2.5f}, {-1.0f}, {0.0f}};
  for (int k = 0; k < 600; ++k) {
    nav.heading_rates({w.p, w.phi, w.v, w.goal, {}}, w.rate);
    w.phi[0] += w.rate[0] / 60.0f;
  }
  EXPECT_NEAR(wrap_angle(w.phi[0] - w.goal[0]), 0.0f, 1e-3f);  // 10 time constants
}

TEST(Navigation, FastAtan2MatchesStd) {
  float worst = 0.0f;
  for (int i = 0; i < 3600; ++i) {
    const float a = float(i) * 0.1f * float(std::numbers::pi) / 180.0f;
    for (float r : {0.01f, 1.0f, 100.0f})
      worst = std::max(worst, std::fabs(wrap_angle(fast_atan2(r * std::sin(a), r * std::cos(a)) - std::atan2(std::sin(a), std::cos(a)))));
  }
  EXPECT_LT(worst, 2e-5f);
}

// Time until the first walker's heading has turned by 0.05 rad; two walkers on a crossing course
// (one from the south heading north, one from the west heading east, meeting at the origin).
double turn_onset(bool predictive) {
  NavigationSystem nav(NavigationParams{});
  Points w{{glm::vec2(0, -8), glm::vec2(-8, 0)}, {glm::vec2(0), glm::vec2(0)}, {0.0f, float(std::numbers::pi / 2)},
           {0.0f, float(std::numbers::pi / 2)}, {0, 0}};
  NavigationTerms terms;
  terms.predict = predictive;
  for (int k = 0; k < 600; ++k) {
    for (size_t i = 0; i < 2; ++i) w.v[i] = 1.2f * glm::vec2(std::sin(w.phi[i]), std::cos(w.phi[i]));
    nav.heading_rates({w.p, w.phi, w.v, w.goal, {}}, w.rate, terms);
    w.advance(1.0f / 60.0f, 1.2f);
    if (std::fabs(w.phi[0]) > 0.05f) return k / 60.0;
  }
  return 1e9;
}

TEST(Navigation, PredictiveTermTurnsEarlierThanInstantaneousAvoidance) {
  const double with = turn_onset(true), without = turn_onset(false);
  EXPECT_LT(with, 100.0);
  EXPECT_LT(with + 1.0, without) << "predictive onset " << with << " s, instantaneous only " << without << " s";
}

TEST(Navigation, ThreadCountDoesNotChangeResults) {
  std::vector<glm::vec2> p, v;
  std::vector<float> phi, goal;
  for (int i = 0; i < 3000; ++i) {
    p.push_back(glm::vec2(float(i % 60) * 1.1f, float(i / 60) * 1.3f + 0.2f * float(i % 7)));
    phi.push_back(float(i % 13) * 0.5f);
    v.push_back(1.2f * glm::vec2(std::sin(phi.back()), std::cos(phi.back())));
    goal.push_back(float(i % 5));
  }
  std::vector<float> a(p.size()), b(p.size());
  NavigationSystem one(NavigationParams{}, 1), two(NavigationParams{}, 2);
  one.heading_rates({p, phi, v, goal, {}}, a);
  two.heading_rates({p, phi, v, goal, {}}, b);
  EXPECT_EQ(a, b);
  int nonzero = 0;
  for (float r : a) nonzero += std::fabs(r) > 1e-3f;
  EXPECT_GT(nonzero, 2000);
}

TEST(Navigation, TwoWalkersHeadOnPassAndArrive) {
  const Scene s = test::scene_from(R"({"duration": 25, "groups": [
    {"count": 1, "style": "straight", "heading": "goal", "placement": {"pattern": "points", "points": [[0, -10]]}, "goal": [0, 10]},
    {"count": 1, "style": "straight", "heading": "goal", "placement": {"pattern": "points", "points": [[0, 10]]}, "goal": [0, -10]}]})");
  SceneRunner run(s, test::default_model());
  run.run_until(s.duration);
  const MetricsReport r = run.report();
  EXPECT_EQ(r.collision_pair_steps, 0);
  EXPECT_GT(r.min_separation, 2.0 * s.body_radius);
  EXPECT_EQ(r.arrivals, 2);
  EXPECT_LT(r.max_arrival, 22.0);
}

// Measured (assets/scenes/crossing.json, 200 characters, two blocks of 10 x 10 head-on, 45 s):
// 230 collision events (pairs coming closer than 2 body radii), 148 of 200 arrived. Bound 300.
TEST(Navigation, CrowdOf200CrossingStaysUnderTheMeasuredCollisionBound) {
  const Scene s = test::shipped_scene("crossing");
  SceneRunner run(s, test::default_model());
  run.run_until(s.duration);
  const MetricsReport r = run.report();
  EXPECT_EQ(r.characters, 200);
  EXPECT_LE(r.collision_events, 300);
  EXPECT_GE(r.arrivals, 120);
  // Without the avoidance terms the same scene is far worse (the bound means something).
  SimulationOptions off;
  off.terms.avoid = off.terms.predict = false;
  SceneRunner blind(s, test::default_model(), true, off);
  blind.run_until(s.duration);
  EXPECT_GT(blind.report().collision_events, 2 * r.collision_events);
}

}  // namespace
}  // namespace crowdsynth
