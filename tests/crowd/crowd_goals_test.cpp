// Interactive changes of a running simulation (CrowdSimulation::set_group_goal / set_group_style,
// what `crowdsynth view` sends): a group walks to a goal it was sent to, a style change blends
// linearly over its duration, and neither touches the other groups.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "crowd_test_util.h"

namespace crowdsynth {
namespace {

// Two groups walking +x (heading 90 degrees) with no goals: "a" at z = 0, "b" at z = 20.
const char* kTwoGroups = R"({"duration": 30, "groups": [
  {"name": "a", "count": 4, "style": "straight", "heading": 90,
   "placement": {"pattern": "grid", "center": [0, 0], "spacing": 1.5, "columns": 2}},
  {"name": "b", "count": 4, "style": "straight", "heading": 90,
   "placement": {"pattern": "grid", "center": [0, 20], "spacing": 1.5, "columns": 2}}]})";

glm::vec2 group_centroid(const CrowdSimulation& sim, int group) {
  glm::vec2 sum(0.0f);
  int n = 0;
  for (int c = 0; c < sim.count(); ++c)
    if (sim.setup().group_of[size_t(c)] == group) {
      sum += sim.positions()[size_t(c)];
      ++n;
    }
  return sum / float(n);
}

int style_index(const std::string& name) {
  const std::vector<std::string> names = style_names(test::default_model());
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return int(i);
  throw std::runtime_error("no style " + name);
}

TEST(CrowdGoals, GroupSentBehindItTurnsAndReachesTheGoal) {
  const Scene s = test::scene_from(kTwoGroups);
  SceneRunner run(s, test::default_model(), /*measure=*/false);
  run.run_until(2.0);
  const glm::vec2 goal(-6.0f, 4.0f);  // behind and beside the walkers
  EXPECT_FALSE(run.simulation().group_goal(0).has_value());
  run.simulation().set_group_goal(0, goal);
  ASSERT_TRUE(run.simulation().group_goal(0).has_value());
  EXPECT_EQ(*run.simulation().group_goal(0), goal);
  const float start = glm::length(group_centroid(run.simulation(), 0) - goal);
  run.run_until(25.0);
  const float end = glm::length(group_centroid(run.simulation(), 0) - goal);
  EXPECT_GT(start, 8.0f);
  // Members stop steering inside arrival_radius and steer back when they drift out, so the group
  // mills around the goal: within a few body widths of it (4 walkers avoiding each other).
  EXPECT_LT(end, 3.0f) << "start " << start;
}

TEST(CrowdGoals, OtherGroupsAreUntouched) {
  const Scene s = test::scene_from(kTwoGroups);
  SceneRunner plain(s, test::default_model(), false), sent(s, test::default_model(), false);
  plain.run_until(1.0);
  sent.run_until(1.0);
  sent.simulation().set_group_goal(0, glm::vec2(-6.0f, 0.0f));
  sent.simulation().set_group_style(0, std::vector<float>(test::default_model().styles.size(), 0.5f), 1.0);
  plain.run_until(6.0);
  sent.run_until(6.0);
  bool group0_differs = false;
  for (int c = 0; c < plain.simulation().count(); ++c) {
    const glm::vec2 a = plain.simulation().positions()[size_t(c)], b = sent.simulation().positions()[size_t(c)];
    if (sent.simulation().setup().group_of[size_t(c)] == 1) {
      EXPECT_EQ(a, b) << "character " << c;  // 20 m apart: no avoidance between the groups
    } else {
      group0_differs |= glm::length(a - b) > 1.0f;
    }
  }
  EXPECT_TRUE(group0_differs);
}

TEST(CrowdGoals, StyleChangeBlendsLinearlyOverItsDuration) {
  const Scene s = test::scene_from(kTwoGroups);
  SceneRunner run(s, test::default_model(), false);
  run.run_until(1.0);
  const int straight = style_index("straight"), angry = style_index("angry");
  std::vector<float> to(test::default_model().styles.size(), 0.0f);
  to[size_t(angry)] = 1.0f;
  const double t0 = run.simulation().time();
  run.simulation().set_group_style(1, to, 1.0);
  // The blend of a step is the one at the step's end time (t + dt), as for scene emotion keys.
  for (double u : {0.25, 0.5, 1.0, 1.5}) {
    run.run_until(t0 + u - s.dt);
    const double mu = std::min(1.0, (run.simulation().time() - t0) / 1.0);
    const std::span<const float> b = run.simulation().group_blend(1);
    EXPECT_NEAR(b[size_t(angry)], mu, 1e-5) << "u " << u;
    EXPECT_NEAR(b[size_t(straight)], 1.0 - mu, 1e-5) << "u " << u;
    EXPECT_NEAR(run.simulation().group_blend(0)[size_t(straight)], 1.0, 1e-6);
  }
}

TEST(CrowdGoals, BadArgumentsThrow) {
  const Scene s = test::scene_from(kTwoGroups);
  SceneRunner run(s, test::default_model(), false);
  EXPECT_THROW(run.simulation().set_group_goal(2, glm::vec2(0.0f)), std::out_of_range);
  EXPECT_THROW(run.simulation().set_group_goal(-1, glm::vec2(0.0f)), std::out_of_range);
  EXPECT_THROW(run.simulation().set_group_style(0, std::vector<float>(1, 1.0f), 1.0), std::invalid_argument);
  EXPECT_THROW(run.simulation().set_group_style(0, std::vector<float>(test::default_model().styles.size(), 1.0f), 0.0),
               std::invalid_argument);
  EXPECT_THROW(run.simulation().group_blend(5), std::out_of_range);
}

}  // namespace
}  // namespace crowdsynth
