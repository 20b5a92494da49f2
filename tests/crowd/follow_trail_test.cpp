// FollowTrails (crowd/follow_trail.h): distances along a head's path, aims on it and beside it,
// and a trail that has wrapped its ring many times.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "crowd/follow_trail.h"
#include "crowd/foot_locomotion.h"

namespace crowdsynth {
namespace {

// Character 0 heads a group of `members` more (1..members), all on the trail's start line.
struct Group {
  std::vector<int> head;
  std::vector<float> distance, lateral;
  std::vector<glm::vec2> position, dir;
  FollowTrails trails;
  Group(int members, std::vector<float> sideways = {}) {
    const size_t n = size_t(members) + 1;
    head.assign(n, 0);
    distance.assign(n, 1.5f);
    lateral.assign(n, 0.0f);
    for (size_t i = 1; i < n && i - 1 < sideways.size(); ++i) lateral[i] = sideways[i - 1];
    position.assign(n, glm::vec2(0.0f));
    dir.assign(n, glm::vec2(0.0f, 1.0f));
    for (size_t i = 1; i < n; ++i) position[i] = glm::vec2(lateral[i], -1.5f * float(i));
    trails.reset(head, distance, lateral, position, dir);
  }
  void update() {
    std::vector<float> heading(dir.size());
    for (size_t i = 0; i < dir.size(); ++i) heading[i] = std::atan2(dir[i].x, dir[i].y);  // 0 = +z
    trails.update(position, heading);
  }
};

TEST(FollowTrails, OnAStraightLineTheDistanceIsTheGapAndTheAimLiesAhead) {
  Group g(2);
  g.update();
  EXPECT_NEAR(g.trails.distance(1, 0), 1.5f, 1e-5f);
  EXPECT_NEAR(g.trails.distance(2, 1), 1.5f, 1e-5f);
  EXPECT_NEAR(g.trails.distance(2, 0), 3.0f, 1e-5f);
  EXPECT_EQ(g.trails.distance(0, 1), 0.0f) << "a predecessor behind is no distance ahead";
  // 1 m on from member 2 (at z = -3): z = -2, on the line; from member 1, 2 m on: beyond the head.
  const glm::vec2 a2 = g.trails.aim(2, 1.0f), a1 = g.trails.aim(1, 2.0f);
  EXPECT_NEAR(a2.x, 0.0f, 1e-5f);
  EXPECT_NEAR(a2.y, -2.0f, 1e-5f);
  EXPECT_NEAR(a1.x, 0.0f, 1e-5f);
  EXPECT_NEAR(a1.y, 0.5f, 1e-5f);
}

// The head walks 10 m north, turns a right angle on an arc of 1 m radius and walks 10 m east.
// A member standing on the northern leg measures its distance along the path (the arc's length
// is pi/2 m, not the chord's), and aims round the corner, on the path.
TEST(FollowTrails, RoundACornerTheDistanceRunsAlongThePath) {
  Group g(1);
  g.position[1] = glm::vec2(0.0f, -1.5f);
  const float step = 0.01f;
  auto walk_to = [&](glm::vec2 p, glm::vec2 d) {
    g.position[0] = p;
    g.dir[0] = d;
    g.update();
  };
  for (float z = 0.0f; z <= 10.0f; z += step) walk_to({0.0f, z}, {0.0f, 1.0f});
  for (float a = 0.0f; a <= 0.5f * std::numbers::pi_v<float>; a += step)  // centre (1, 10)
    walk_to({1.0f - std::cos(a), 10.0f + std::sin(a)}, {std::sin(a), std::cos(a)});
  for (float x = 1.0f; x <= 5.0f; x += step) walk_to({x, 11.0f}, {1.0f, 0.0f});
  // The member at (0, 8): 2 m to the arc, pi/2 m round it, 4 m east.
  g.position[1] = glm::vec2(0.0f, 8.0f);
  g.update();
  const float along = 2.0f + 0.5f * std::numbers::pi_v<float> + 4.0f;
  EXPECT_NEAR(g.trails.distance(1, 0), along, 0.03f);
  EXPECT_GT(g.trails.distance(1, 0), glm::length(g.position[0] - g.position[1]) + 1.0f);
  // 3 m on: 2 m to the arc, then 1 m of arc (1 rad round the centre (1, 10)).
  const glm::vec2 aim = g.trails.aim(1, 3.0f);
  EXPECT_NEAR(aim.x, 1.0f - std::cos(1.0f), 0.02f);
  EXPECT_NEAR(aim.y, 10.0f + std::sin(1.0f), 0.02f);
}

// A formation member's place beside the path: its lateral offset along the heading frame's x
// (heading_to_world), so that its aim is beside the path as its start was beside the leader.
TEST(FollowTrails, AFormationPlaceLiesBesideThePath) {
  Group g(2, {1.0f, -2.0f});
  g.update();
  const glm::vec2 aim1 = g.trails.aim(1, 1.0f), aim2 = g.trails.aim(2, 1.0f);
  const glm::vec2 x_axis = heading_to_world(0.0f, glm::vec2(1.0f, 0.0f));
  EXPECT_NEAR(glm::dot(aim1, x_axis), 1.0f, 1e-5f);
  EXPECT_NEAR(glm::dot(aim2, x_axis), -2.0f, 1e-5f);
  EXPECT_NEAR(aim1.y, -0.5f, 1e-5f);
  EXPECT_NEAR(aim2.y, -2.0f, 1e-5f);
  // Beside the path, the distance ahead still runs along it.
  EXPECT_NEAR(g.trails.along(0) - g.trails.along(1), 1.5, 1e-5);
}

// A place beside a path that turns turns with it: the group walks 10 m north, then its leader
// turns east and walks on; the member 1 m to the side (the heading frame's x, heading_to_world:
// east at the start) then aims south of the eastern leg (the frame's x heading east).
TEST(FollowTrails, APlaceBesideThePathTurnsWithIt) {
  Group g(1, {1.0f});
  for (float z = 0.0f; z <= 10.0f; z += 0.01f) {
    g.position[0] = glm::vec2(0.0f, z);
    g.update();
  }
  g.dir[0] = glm::vec2(1.0f, 0.0f);
  for (float x = 0.0f; x <= 10.0f; x += 0.01f) {
    g.position[0] = glm::vec2(x, 10.0f);
    g.update();
  }
  g.position[1] = glm::vec2(5.0f, 9.0f);  // at its place beside the eastern leg, 5 m behind
  g.update();
  const glm::vec2 aim = g.trails.aim(1, 1.0f);
  EXPECT_NEAR(aim.x, 6.0f, 1e-3f);
  EXPECT_NEAR(aim.y, 9.0f, 1e-3f);
  EXPECT_NEAR(g.trails.along(0) - g.trails.along(1), 5.0, 0.02);
}

// A long chain standing on its start line: each member's first nearest point is found on the line
// at once (a member searches only near its last one), so distances hold from the first step.
TEST(FollowTrails, ALongChainFindsItsPlacesOnTheStartLine) {
  Group g(300);
  g.update();
  EXPECT_NEAR(g.trails.distance(300, 0), 450.0f, 1e-2f);
  for (int k = 1; k <= 300; k += 37) EXPECT_NEAR(g.trails.distance(k, k - 1), 1.5f, 1e-3f) << k;
  const glm::vec2 aim = g.trails.aim(200, 1.0f);
  EXPECT_NEAR(aim.y, -299.0f, 1e-2f);
}

// A head that walks ten times the trail's length: each member's search window follows it through
// the ring's wrap, and the distances stay the gaps.
TEST(FollowTrails, ALongWalkWrapsTheRing) {
  Group g(3);
  for (int k = 0; k < 12000; ++k) {
    const float z = 0.01f * float(k);
    for (size_t i = 0; i < g.position.size(); ++i) g.position[i] = glm::vec2(0.0f, z - 1.5f * float(i));
    g.update();
  }
  EXPECT_NEAR(g.trails.distance(1, 0), 1.5f, 1e-3f);
  EXPECT_NEAR(g.trails.distance(3, 2), 1.5f, 1e-3f);
  EXPECT_NEAR(g.trails.distance(3, 0), 4.5f, 1e-3f);
  const glm::vec2 aim = g.trails.aim(3, 1.0f);
  EXPECT_NEAR(aim.y, g.position[3].y + 1.0f, 1e-3f);
}

}  // namespace
}  // namespace crowdsynth
