// Bodies kept apart and walkers that stop (crowd/body_separation.h, SceneGroup::on_arrival): a
// small head-on crossing of two blocks on a 1 m lattice, each walker's goal on the other side.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "crowd/scene_runner.h"
#include "crowd_test_util.h"

namespace crowdsynth {
namespace {

// Two blocks of 7 x 7 on a 1 m lattice, fronts 10 m apart, walking head-on to goals 16 m ahead.
Scene small_crossing(const char* on_arrival, double steer_hz = 0.0) {
  const std::string arrival = on_arrival ? std::string(R"(, "on_arrival": ")") + on_arrival + "\"" : "";
  const std::string steer = steer_hz > 0.0 ? ", \"steer_hz\": " + std::to_string(steer_hz) : "";
  // The goal gain of the crossing benchmark scenes (tests/data/crossing): with the default 1 the
  // blocks spread as they pass, and half of the walkers are still on the way after 40 s.
  return test::scene_from(R"({"duration": 40, "body_radius": 0.295, "arrival_radius": 0.3,
    "navigation": {"goal_gain": 3)" + steer + R"(}, "groups": [
    {"count": 49, "style": "straight", "heading": "goal", "goals_relative": true, "goals": [[16, 0]])" + arrival + R"(,
     "placement": {"pattern": "grid", "center": [-8, 0], "spacing": [1, 1], "columns": 7}},
    {"count": 49, "style": "straight", "heading": "goal", "goals_relative": true, "goals": [[-16, 0]])" + arrival + R"(,
     "placement": {"pattern": "grid", "center": [8, 0], "spacing": [1, 1], "columns": 7}}]})");
}

// No two bodies ever closer than the sum of their radii less 1 cm; without the separation the
// same crossing has pairs far closer (the check has something to find).
TEST(CrowdArrival, BodiesNeverOverlapInADenseCrossing) {
  const Scene s = small_crossing(nullptr);
  SceneRunner run(s, test::default_model());
  run.run_until(s.duration);
  const MetricsReport r = run.report();
  std::printf("separated: %lld pairs closer than r_i + r_j - 1 cm, min separation %.4f m (gap %.4f m)\n",
              (long long)r.pairs_within_target, r.min_separation, r.min_gap);
  EXPECT_EQ(r.pairs_within_target, 0);
  EXPECT_GE(r.min_gap, -0.01);
  SimulationOptions off;
  off.separate = false;
  SceneRunner loose(s, test::default_model(), true, off);
  loose.run_until(s.duration);
  const MetricsReport l = loose.report();
  std::printf("steering alone: %lld pairs closer than r_i + r_j - 1 cm, min separation %.4f m\n",
              (long long)l.pairs_within_target, l.min_separation);
  EXPECT_GT(l.pairs_within_target, 0);
}

// Walkers slow down, stop on their goals and stand: the stride amplitude goes to 0 and the root
// stays put. With "continue" they walk on past the goal. Measured (steering at 10 Hz): 98 of 98
// within 0.3 m at the end, 95 still over the last second, 98 at gait < 0.05; with the smoothed
// root (foot_locomotion.h: RootSmoothing, stand_pull 4/s) 98, 93 and 96 (roots still settling
// over their planted feet; 87 and 94 without stand_pull); with the pace low-passed in two stages
// (crowd_simulation.cpp: kPaceStages) 98, 94 and 98; with "continue" 98 arrived and 0
// within 0.3 m at the end. Bounds two or three below (above) that.
TEST(CrowdArrival, WalkersStopOnTheirGoalsAndStand) {
  const Scene s = small_crossing("stop");
  SceneRunner run(s, test::default_model());
  run.run_until(s.duration - 1.0);
  const std::vector<glm::vec2> before(run.simulation().positions().begin(), run.simulation().positions().end());
  run.run_until(s.duration);
  const MetricsReport r = run.report();
  int still = 0, standing = 0;
  for (size_t c = 0; c < before.size(); ++c) {
    still += glm::distance(before[c], run.simulation().positions()[c]) < 0.05f;
    standing += run.animation().controls()[c].gait < 0.05f;
  }
  std::printf("stop: %d of %d arrived, %d within 0.3 m at the end, %d still over the last second, %d at gait < 0.05\n",
              r.arrivals, r.with_goal, r.near_goal, still, standing);
  EXPECT_GE(r.near_goal, 96);
  EXPECT_GE(still, 90);
  EXPECT_GE(standing, 94);

  const Scene c = small_crossing("continue");
  SceneRunner on(c, test::default_model());
  on.run_until(c.duration);
  const MetricsReport rc = on.report();
  std::printf("continue: %d arrived, %d within 0.3 m at the end\n", rc.arrivals, rc.near_goal);
  EXPECT_GE(rc.arrivals, 95);   // they pass their goals ...
  EXPECT_LE(rc.near_goal, 2);   // ... and walk on
}

TEST(SteeringRate, IntervalsInSteps) {
  EXPECT_EQ(steer_interval(60.0f, 1.0 / 60.0), 1);
  EXPECT_EQ(steer_interval(20.0f, 1.0 / 60.0), 3);
  EXPECT_EQ(steer_interval(10.0f, 1.0 / 60.0), 6);
  EXPECT_EQ(steer_interval(1000.0f, 1.0 / 60.0), 1);  // faster than the steps: every step
  EXPECT_EQ(steer_interval(10.0f, 0.02), 5);
  EXPECT_THROW(steer_interval(0.0f, 1.0 / 60.0), std::invalid_argument);
}

// Steering at 10 Hz with 60 Hz steps: the heading rates change only at every sixth step, the
// heading moves every step by at most the turn-rate limit (no pops), the bodies stay apart and the
// walkers still stop on their goals (measured: 98 of 98 within 0.3 m).
TEST(SteeringRate, HeldRatesTurnTheHeadingSmoothly) {
  const Scene s = small_crossing("stop", 10.0);
  SceneRunner run(s, test::default_model());
  const CrowdSimulation& sim = run.simulation();
  ASSERT_EQ(sim.steer_every(), 6);
  const size_t n = size_t(sim.count());
  std::vector<float> rate(n), heading(sim.headings().begin(), sim.headings().end());
  int changed_between = 0, changed_at = 0;
  float max_turn = 0.0f;
  for (int64_t k = 0; run.simulation().time() < s.duration - 1e-9; ++k) {
    run.step();
    for (size_t c = 0; c < n; ++c) {
      const bool changed = sim.heading_rates()[c] != rate[c];
      (k % 6 == 0 ? changed_at : changed_between) += changed;
      rate[c] = sim.heading_rates()[c];
      max_turn = std::max(max_turn, std::fabs(wrap_angle(sim.headings()[c] - heading[c])));
      heading[c] = sim.headings()[c];
    }
  }
  const MetricsReport r = run.report();
  std::printf("10 Hz: rates changed at %d steering steps, %d between; largest heading step %.4f rad; %lld pairs "
              "closer than r_i + r_j - 1 cm; %d of %d within 0.3 m at the end\n",
              changed_at, changed_between, max_turn, (long long)r.pairs_within_target, r.near_goal, r.with_goal);
  EXPECT_GT(changed_at, 1000);
  EXPECT_EQ(changed_between, 0);
  EXPECT_LE(max_turn, s.navigation.max_turn_rate * float(s.dt) * 1.001f);
  EXPECT_EQ(r.pairs_within_target, 0);
  EXPECT_GE(r.near_goal, 96);
}

}  // namespace
}  // namespace crowdsynth
