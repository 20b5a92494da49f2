// Bodies kept apart and walkers that stop (crowd/body_separation.h, SceneGroup::on_arrival): a
// small head-on crossing of two blocks on a 1 m lattice, each walker's goal on the other side.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "crowd/scene_runner.h"
#include "crowd_test_util.h"

namespace crowdsynth {
namespace {

// Two blocks of 7 x 7 on a 1 m lattice, fronts 10 m apart, walking head-on to goals 16 m ahead.
Scene small_crossing(const char* on_arrival) {
  const std::string arrival = on_arrival ? std::string(R"(, "on_arrival": ")") + on_arrival + "\"" : "";
  // The goal gain of the crossing benchmark scenes (tests/data/crossing): with the default 1 the
  // blocks spread as they pass, and half of the walkers are still on the way after 40 s.
  return test::scene_from(R"({"duration": 40, "body_radius": 0.295, "arrival_radius": 0.3,
    "navigation": {"goal_gain": 3}, "groups": [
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
// stays put. With "continue" they walk on past the goal.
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
  EXPECT_GE(r.near_goal, 90);
  EXPECT_GE(still, 90);
  EXPECT_GE(standing, 90);

  const Scene c = small_crossing("continue");
  SceneRunner on(c, test::default_model());
  on.run_until(c.duration);
  const MetricsReport rc = on.report();
  EXPECT_GE(rc.arrivals, 80);   // they pass their goals ...
  EXPECT_LE(rc.near_goal, 5);   // ... and walk on
}

}  // namespace
}  // namespace crowdsynth
