// Style jitter (SceneGroup::style_jitter): every member of a one-style group mixes a seeded share
// (at most the jitter) of one other non-turn style into its own blend, the simulation keeps that
// share while the group's blend changes, the same seed gives the same crowd, and a group without
// jitter is exactly what it was before the field existed.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "crowd/crowd_setup.h"
#include "crowd_test_util.h"

namespace crowdsynth {
namespace {

std::string walkers(const char* extra) {
  return std::string(R"({"duration": 4, "seed": 5, "groups": [{"name": "a", "count": 40, "style": "straight",
     "heading": 90, "placement": {"pattern": "grid", "center": [0, 0], "spacing": 1.6, "columns": 8})") +
         extra + "}]}";
}

TEST(StyleJitter, MembersMixASeededShareOfOneOtherStyle) {
  const SynergyModel& model = test::default_model();
  const Scene s = test::scene_from(walkers(R"(, "style_jitter": 0.3)"));
  const CrowdSetup setup = make_crowd_setup(s, model);
  const size_t styles = model.styles.size();
  const std::vector<std::string> names = style_names(model);
  const size_t straight = size_t(std::find(names.begin(), names.end(), "straight") - names.begin());
  std::set<int> chosen;
  float largest = 0.0f;
  for (int c = 0; c < setup.count(); ++c) {
    const float* row = setup.blends.data() + size_t(c) * styles;
    float sum = 0.0f;
    for (size_t k = 0; k < styles; ++k) sum += row[k];
    EXPECT_NEAR(sum, 1.0f, 1e-6f);
    const int k = setup.jitter_style[size_t(c)];
    const float a = setup.jitter_amount[size_t(c)];
    ASSERT_GE(k, 0);
    EXPECT_NE(k, s.turn_left);
    EXPECT_NE(k, s.turn_right);
    EXPECT_GE(a, 0.0f);
    EXPECT_LE(a, 0.3f);
    if (size_t(k) != straight) {
      EXPECT_NEAR(row[size_t(k)], a, 1e-6f);
    }
    EXPECT_NEAR(row[straight], size_t(k) == straight ? 1.0f : 1.0f - a, 1e-6f);
    chosen.insert(k);
    largest = std::max(largest, a);
  }
  EXPECT_GE(chosen.size(), 3u);  // 40 draws over the non-turn styles
  EXPECT_GT(largest, 0.2f);
  // Same seed: the same crowd.
  const CrowdSetup again = make_crowd_setup(s, model);
  EXPECT_EQ(again.blends, setup.blends);
  EXPECT_EQ(again.jitter_style, setup.jitter_style);
}

TEST(StyleJitter, TheSimulationKeepsEachMembersShare) {
  const Scene s = test::scene_from(walkers(R"(, "style_jitter": 0.3)"));
  SceneRunner run(s, test::default_model(), /*measure=*/false);
  run.run_until(2.0);
  const CrowdSetup& setup = run.simulation().setup();
  const std::span<float> blends = run.animation().blends();
  const size_t styles = test::default_model().styles.size();
  const std::vector<std::string> names = style_names(test::default_model());
  const int straight = int(std::find(names.begin(), names.end(), "straight") - names.begin());
  int differing = 0, checked = 0;
  for (int c = 0; c < setup.count(); ++c) {
    const float* row = blends.data() + size_t(c) * styles;
    const float* first = blends.data();
    float sum = 0.0f, diff = 0.0f;
    for (size_t k = 0; k < styles; ++k) {
      sum += row[k];
      diff += std::fabs(row[k] - first[k]);
    }
    EXPECT_NEAR(sum, 1.0f, 1e-5f);
    differing += diff > 1e-3f;
    // A turn mixes its style in over the whole row, scaling the group's part and the jitter alike,
    // so the jitter style keeps its ratio a / (1 - a) to the group's style.
    const int k = setup.jitter_style[size_t(c)];
    const float a = setup.jitter_amount[size_t(c)];
    if (k != straight && k != s.turn_left && k != s.turn_right && row[straight] > 0.1f) {
      EXPECT_NEAR(row[size_t(k)] / row[straight], a / (1.0f - a), 1e-4f) << "character " << c;
      ++checked;
    }
  }
  EXPECT_GT(differing, 30);  // members walk visibly different blends
  EXPECT_GT(checked, 20);
}

TEST(StyleJitter, NoJitterLeavesTheCrowdAsItWas) {
  const SynergyModel& model = test::default_model();
  const CrowdSetup plain = make_crowd_setup(test::scene_from(walkers("")), model);
  const CrowdSetup zero = make_crowd_setup(test::scene_from(walkers(R"(, "style_jitter": 0)")), model);
  EXPECT_EQ(plain.blends, zero.blends);
  EXPECT_EQ(plain.phase, zero.phase);
  for (size_t i = 0; i < plain.controls.size(); ++i) {
    EXPECT_EQ(plain.controls[i].position, zero.controls[i].position);
    EXPECT_EQ(plain.controls[i].cadence_hz, zero.controls[i].cadence_hz);
  }
  for (int k : zero.jitter_style) EXPECT_EQ(k, -1);
  // Every row is exactly the group's blend.
  const size_t styles = model.styles.size();
  for (size_t c = 1; c < size_t(zero.count()); ++c)
    for (size_t k = 0; k < styles; ++k) EXPECT_EQ(zero.blends[c * styles + k], zero.blends[k]);
}

}  // namespace
}  // namespace crowdsynth
