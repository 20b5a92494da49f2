// The skinned feet of shipped scenes on the CPU animation (issue 16 targets): per style the stance
// sole's 5th percentile stays within 1 cm of the ground, the swing foot clears it, and left and
// right soles stand within 6 mm of each other. Measured (learner 0.3 model): emotions p5 -0.4 ..
// 0.0 cm, every swing clears, asymmetry <= 4 mm; default p5 -0.4 .. +0.2 cm, >= 99 % of swings,
// <= 4.3 mm. (Before the retargeting flattened stance feet: p5 -7.5 cm for angry, 7 % of its
// swings clearing.)
#include <gtest/gtest.h>

#include "crowd_test_util.h"

namespace crowdsynth {
namespace {

void expect_feet_on_the_ground(const char* name, double seconds) {
  const Scene s = test::shipped_scene(name);
  SceneRunner run(s, test::default_model());
  run.run_until(seconds);
  const MetricsReport r = run.report(10);
  ASSERT_GE(r.ground.size(), 4u) << name;
  for (const StyleGroundReport& g : r.ground) {
    if (g.stance_samples < 1000) continue;  // a style only passed through in a morph
    EXPECT_GE(g.stance_sole_p5, -0.010) << name << " " << g.style;
    EXPECT_GE(g.swings_clearing, 0.95) << name << " " << g.style;
    EXPECT_GT(g.swing_clearance_p50, 0.01) << name << " " << g.style;
    EXPECT_LE(g.sole_asymmetry, 0.006) << name << " " << g.style;
  }
}

TEST(SkinnedFeet, EmotionsSceneStandsOnTheGround) { expect_feet_on_the_ground("emotions", 30.0); }
TEST(SkinnedFeet, DefaultSceneStandsOnTheGround) { expect_feet_on_the_ground("default", 20.0); }

// Deterministic: the same scene twice gives the same figures.
TEST(SkinnedFeet, MetricsAreDeterministic) {
  const Scene s = test::shipped_scene("emotions");
  SceneRunner a(s, test::default_model()), b(s, test::default_model());
  a.run_until(5.0);
  b.run_until(5.0);
  const MetricsReport ra = a.report(10), rb = b.report(10);
  ASSERT_EQ(ra.ground.size(), rb.ground.size());
  for (size_t k = 0; k < ra.ground.size(); ++k) {
    EXPECT_EQ(ra.ground[k].stance_sole_p5, rb.ground[k].stance_sole_p5);
    EXPECT_EQ(ra.ground[k].jerk_p99, rb.ground[k].jerk_p99);
    EXPECT_EQ(ra.ground[k].pelvis_ripple, rb.ground[k].pelvis_ripple);
  }
}

}  // namespace
}  // namespace crowdsynth
