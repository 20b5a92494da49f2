// Navigation dynamics: the goal term alone turns to the goal, the predictive term turns earlier
// than the instantaneous one on a collision course, two walkers head-on pass and arrive, a
// 200-character crossing stays under a measured collision bound, and results do not depend on
// the thread count.
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include <random>

#include "crowd/float_lanes.h"
#include "crowd/navigation.h"
#include "crowd_test_util.h"
#include "navigation_reference.h"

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

TEST(Navigation, OptimizedStepMatchesTheAllPairsDefinition) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<glm::vec2> p, v;
  std::vector<float> phi, goal;
  for (int i = 0; i < 1500; ++i) {  // ~0.4 per square metre, some much closer pairs
    const float px = 60.0f * u(rng), pz = 60.0f * u(rng);  // sequenced: the same inputs with any compiler
    p.push_back(glm::vec2(px, pz));
    phi.push_back(6.2831853f * u(rng) - 3.14159265f);
    v.push_back((0.5f + u(rng)) * glm::vec2(std::sin(phi.back()), std::cos(phi.back())));
    goal.push_back(6.2831853f * u(rng) - 3.14159265f);
  }
  std::vector<float> ref_speed, fast(p.size()), speed(p.size());
  const std::vector<float> ref = test::reference_rates(NavigationParams{}, p, phi, v, goal, ref_speed);
  NavigationSystem nav(NavigationParams{}, 2);
  nav.heading_rates({p, phi, v, goal, {}}, fast, {}, speed);
  float worst = 0.0f, worst_speed = 0.0f;
  int turning = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    worst = std::max(worst, std::fabs(fast[i] - ref[i]));
    worst_speed = std::max(worst_speed, std::fabs(speed[i] - ref_speed[i]));
    turning += std::fabs(ref[i] - std::clamp(std::sin(goal[i] - phi[i]), -2.0f, 2.0f)) > 0.05f;
  }
  EXPECT_LT(worst, 2e-4f);  // fast_atan2 (1e-5 rad) and float sums of ~30 terms
  EXPECT_LT(worst_speed, 1e-5f);
  EXPECT_GT(turning, 500);  // the pair terms matter for many of them
}

TEST(Navigation, LaneExpAndAtan2MatchTheScalarFunctions) {
  float worst_exp = 0.0f, worst_atan = 0.0f;
  for (int k = 0; k <= 20000; k += 4) {
    alignas(16) float x[4], e[4];
    for (int l = 0; l < 4; ++l) x[l] = -20.0f * float(k + l) / 20000.0f;
    lanes::store(e, lanes::exp_neg(lanes::load(x)));
    for (int l = 0; l < 4; ++l) worst_exp = std::max(worst_exp, std::fabs(e[l] / std::exp(x[l]) - 1.0f));
  }
  for (int k = 0; k < 3600; k += 4) {
    alignas(16) float y[4], x[4], a[4];
    for (int l = 0; l < 4; ++l) {
      const float ang = float(k + l) * 0.1f * 3.14159265f / 180.0f;
      y[l] = 3.0f * std::sin(ang);
      x[l] = 3.0f * std::cos(ang);
    }
    lanes::store(a, lanes::atan2(lanes::load(y), lanes::load(x)));
    for (int l = 0; l < 4; ++l) worst_atan = std::max(worst_atan, std::fabs(a[l] - fast_atan2(y[l], x[l])));
  }
  EXPECT_LT(worst_exp, 5e-7f);
  EXPECT_EQ(worst_atan, 0.0f);  // the same operations in the same order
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

// The steering alone (no body separation, SimulationOptions::separate false) on
// assets/scenes/crossing.json (200 characters, two blocks of 10 x 10 head-on, 45 s). Measured:
// 132 collision events (pairs coming closer than 2 body radii), 159 of 200 arrived (124 and 156
// with the gains before the separation, avoid 4 and predict 5), steering every step; steering at
// the default 10 Hz (NavigationParams::steer_hz) 287 events, 171 arrived: held rates react later,
// and the separation removes what they leave. With the steady-pelvis root (foot_locomotion.h:
// RootSmoothing, the root low-passed and the planted foot held by leg IK) 251 events and 142
// arrived: the smoothed roots answer a steering change a few tenths of a second later. Bounds
// 300 events, 135 arrivals.
TEST(Navigation, CrowdOf200CrossingStaysUnderTheMeasuredCollisionBound) {
  const Scene s = test::shipped_scene("crossing");
  SimulationOptions steering;
  steering.separate = false;
  SceneRunner run(s, test::default_model(), true, steering);
  run.run_until(s.duration);
  const MetricsReport r = run.report();
  std::printf("steering alone: %lld collision events, %d of 200 arrived\n", (long long)r.collision_events, r.arrivals);
  EXPECT_EQ(r.characters, 200);
  EXPECT_LE(r.collision_events, 300);
  EXPECT_GE(r.arrivals, 135);
  // Without the avoidance terms the same scene is far worse (the bound means something).
  SimulationOptions off = steering;
  off.terms.avoid = off.terms.predict = false;
  SceneRunner blind(s, test::default_model(), true, off);
  blind.run_until(s.duration);
  EXPECT_GT(blind.report().collision_events, 2 * r.collision_events);
}

// predict_every = 3: the first step evaluates every character's predictive term; afterwards a
// character refreshes it on the steps where (step + i) % 3 == 0 and otherwise adds the sum of its
// last refresh to this step's goal and avoidance terms. Checked against plain systems (every
// step) on the same inputs: refreshed characters match exactly, the others within float
// rounding of "instantaneous terms now + predictive term then".
TEST(Navigation, PredictiveTermEveryThirdStepReusesItsLastSum) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const int n = 1200;
  std::vector<glm::vec2> p, v;
  std::vector<float> phi, goal;
  for (int i = 0; i < n; ++i) {
    const float px = 50.0f * u(rng), pz = 50.0f * u(rng);  // sequenced: the same inputs with any compiler
    p.push_back(glm::vec2(px, pz));
    phi.push_back(6.2831853f * u(rng) - 3.14159265f);
    v.push_back((0.6f + u(rng)) * glm::vec2(std::sin(phi.back()), std::cos(phi.back())));
    goal.push_back(6.2831853f * u(rng) - 3.14159265f);
  }
  NavigationParams every_step;
  every_step.max_turn_rate = 1e6f;  // no clamping, so the terms add up exactly as stated
  NavigationParams sliced = every_step;
  sliced.predict_every = 3;
  NavigationSystem full(every_step, 2), slice(sliced, 2), slice_one_thread(sliced, 1);
  std::vector<float> held(size_t(n), 0.0f);  // predictive part of each character's last refresh
  int reused = 0, refreshed = 0;
  for (int step = 0; step < 5; ++step) {
    const size_t count = static_cast<size_t>(n);
    std::vector<float> all(count), instant(count), got(count), got1(count);
    full.heading_rates({p, phi, v, goal, {}}, all);
    full.heading_rates({p, phi, v, goal, {}}, instant, {true, true, false, true});
    slice.heading_rates({p, phi, v, goal, {}}, got);
    slice_one_thread.heading_rates({p, phi, v, goal, {}}, got1);
    EXPECT_EQ(got, got1) << "step " << step;
    for (int i = 0; i < n; ++i) {
      const bool refresh = step == 0 || (step + i) % 3 == 0;
      if (refresh) {
        ASSERT_EQ(got[size_t(i)], all[size_t(i)]) << "step " << step << " character " << i;
        held[size_t(i)] = all[size_t(i)] - instant[size_t(i)];
        ++refreshed;
      } else {
        ASSERT_NEAR(got[size_t(i)], instant[size_t(i)] + held[size_t(i)], 2e-5f) << "step " << step << " character " << i;
        reused += std::fabs(all[size_t(i)] - got[size_t(i)]) > 1e-3f;  // the reuse made a difference
      }
    }
    for (int i = 0; i < n; ++i) {  // walk on, so the predictive sums change from step to step
      phi[size_t(i)] += all[size_t(i)] * 0.05f;
      p[size_t(i)] += v[size_t(i)] * 0.25f;
    }
  }
  EXPECT_GT(reused, 100);
  EXPECT_GT(refreshed, n);
  EXPECT_THROW(NavigationSystem([] { NavigationParams q; q.predict_every = 0; return q; }(), 1), std::invalid_argument);
}

}  // namespace
}  // namespace crowdsynth
