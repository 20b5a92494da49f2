// The skinned feet of shipped scenes on the CPU animation (issue 16 targets): per style the stance
// sole's 5th percentile and its lowest sample stay within 1 cm of the ground, the swing foot
// clears it, and left and right soles stand within 6 mm of each other. Measured (learner 0.3
// model): emotions p5 -0.0 .. 0.0 cm, lowest -0.4 cm, every swing clears, asymmetry <= 4 mm;
// default p5 -0.2 .. +0.1 cm, lowest -0.8 cm, >= 99 % of swings, <= 4.3 mm. (Before the
// retargeting flattened stance feet: p5 -7.5 cm for angry, 7 % of its swings clearing; before the
// humanoid's heel and toe were held out of the floor, anim/leg_ik.h: clear_foot: lowest -2.7 and
// -2.4 cm.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "crowd/crowd_setup.h"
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
    EXPECT_GE(g.stance_sole_min, -0.010) << name << " " << g.style;
    EXPECT_GE(g.swings_clearing, 0.95) << name << " " << g.style;
    EXPECT_GT(g.swing_clearance_p50, 0.01) << name << " " << g.style;
    EXPECT_LE(g.sole_asymmetry, 0.006) << name << " " << g.style;
  }
}

// Scene `name` walked to its end: styles a and b each turn for over 10,000 jerk samples, their
// p99 joint jerk while turning within 1.5x of theirs while not turning.
void expect_smooth_turns(const char* name, const std::string& a, const std::string& b) {
  const Scene s = test::shipped_scene(name);
  SceneRunner run(s, test::default_model());
  run.run_until(s.duration);
  int checked = 0;
  for (const StyleGroundReport& g : run.report(10).ground) {
    if (g.style != a && g.style != b) continue;
    ASSERT_GT(g.jerk_turning_samples, 10000) << name << " " << g.style;
    EXPECT_LE(g.jerk_p99_turning, 1.5 * g.jerk_p99_straight) << name << " " << g.style;
    ++checked;
  }
  EXPECT_EQ(checked, 2) << name;
}

// The knights scene (5 Knights, 12 humanoids) walked to its end on the CPU animation: its report
// per style and body type.
MetricsReport knights_report() {
  const Scene s = test::shipped_scene("knights");
  SceneRunner run(s, test::default_model());
  run.run_until(s.duration);
  return run.report(10);
}

// The row of `style` on body type `body` in r (a pointer into r.ground), or nullptr.
const StyleGroundReport* ground_row(const MetricsReport& r, const std::string& style, const std::string& body) {
  for (const StyleGroundReport& g : r.ground)
    if (g.style == style && g.body == body) return &g;
  return nullptr;
}

TEST(SkinnedFeet, EmotionsSceneStandsOnTheGround) { expect_feet_on_the_ground("emotions", 30.0); }
TEST(SkinnedFeet, DefaultSceneStandsOnTheGround) { expect_feet_on_the_ground("default", 20.0); }
// The crossing's walkers slow down, stand and turn in the crowd: measured left and right soles
// 0.08-0.44 cm apart per style with the turn styles faded out below striding pace
// (crowd_simulation.cpp: turn_stages), 0.75 cm for veer_right without.
TEST(SkinnedFeet, CrossingStandsOnTheGround) { expect_feet_on_the_ground("crossing", 45.0); }

// No pops in turns: in the emotions scene the 100STYLE walkers' p99 joint jerk while turning stays
// within 1.5x of theirs while not turning. Measured: angry 1,531 / 1,758, elated 1,135 / 1,303
// rad/s^3 with the three-stage turn blend (this release; 1,567 / 1,799 and 1,303 / 1,429 when it
// came); 6,531 / 2,786 and 6,839 / 2,018 with one stage.
TEST(SkinnedFeet, TurningWalkersDoNotPop) { expect_smooth_turns("emotions", "angry", "elated"); }

// No pops in following turns: in the following scene the chain (straight) and the squad (brisk)
// turn round their route's corners, their p99 joint jerk while turning within 1.5x of theirs
// while not turning. Measured: straight 1,035 / 923, brisk 1,567 / 1,429 rad/s^3 with the members
// on their head's path (crowd/follow_trail.h) at twice the goal gain; heading at their
// predecessor or formation slot, they overshot the corners and ran to catch up, jerking as
// walkers do at their follow factor's cap of 1.6: 1,884 / 1,035 and 2,723 / 1,799.
TEST(SkinnedFeet, FollowersTurningDoNotPop) { expect_smooth_turns("following", "straight", "brisk"); }

// The knights scene measures its Knights apart from its humanoids (a StyleGroundReport per style
// and body type), and the Knights' boots stand and land on the ground: measured straight p5
// -0.2 cm, every swing clearing 1.4 cm, heel strike +2.4 deg, against -1.7 cm and -15.5 deg
// before the feet were aligned about the vertical only (anim/retarget.h) and their soles' toe
// tips and heels held out of the floor (anim/leg_ik.h: clear_foot; -1.2 cm without the heel);
// the humanoids +17.0 deg.
TEST(SkinnedFeet, KnightsAreMeasuredApartAndStandOnTheGround) {
  CROWDSYNTH_REQUIRE_MOCAP(mocap);
  const MetricsReport r = knights_report();
  const StyleGroundReport* knight = ground_row(r, "straight", "knight");
  const StyleGroundReport* humanoid = ground_row(r, "straight", "humanoid");
  ASSERT_NE(knight, nullptr);
  ASSERT_NE(humanoid, nullptr);
  ASSERT_GT(knight->stance_samples, 1000);
  EXPECT_GE(knight->stance_sole_p5, -0.010);
  EXPECT_GE(knight->swings_clearing, 0.95);
  EXPECT_GT(knight->heel_strike_deg, 0.0);
  EXPECT_GT(humanoid->heel_strike_deg, 10.0);
}

// No pop as a walker slows to a stand while it veers: in the knights scene one humanoid walks into
// the Knights ahead and slows to a stand as it veers right. Its p99 joint jerk while turning stays
// within 1.5x of the humanoids' while not turning. Measured: 944 / 989 rad/s^3 (1,059 / 1,059
// before the walkers started at their pace, foot_locomotion.h: place) with the pace low-passed in
// two stages (crowd_simulation.cpp: kPaceStages), 1,928 / 989 with one (the stride amplitude's
// slope jumped at each step of the slow-down rule's pace).
TEST(SkinnedFeet, AWalkerSlowingToAStandWhileTurningDoesNotPop) {
  CROWDSYNTH_REQUIRE_MOCAP(mocap);
  const MetricsReport r = knights_report();
  const StyleGroundReport* veer = ground_row(r, "veer_right", "humanoid");
  ASSERT_NE(veer, nullptr);
  ASSERT_GT(veer->jerk_turning_samples, 1000);
  EXPECT_LE(veer->jerk_p99_turning, 1.5 * veer->jerk_p99_straight);
}

// A scene's walkers start mid-stride at their pace, and their pelvis starts there too: in the
// default scene's first 1.5 s no walker's pelvis moves faster in any step than 1.4x the fastest
// it was planned to walk so far. Measured: at most 1.12x with the root's smoothing started at the
// planned velocity (foot_locomotion.h: place), 1.84x without (the feet ran ahead of a root started
// at the anchored root's first velocity, and it caught up at the first change of stance foot).
TEST(SkinnedFeet, WalkersStartingMidStrideDoNotSurge) {
  const Scene s = test::shipped_scene("default");
  SceneRunner run(s, test::default_model());
  const CpuCrowdAnimation* anim = run.cpu_animation();
  ASSERT_NE(anim, nullptr);
  const size_t joints = size_t(anim->model().skeleton.joint_count());
  const size_t n = size_t(anim->count()), styles = size_t(anim->style_count());
  std::vector<glm::vec2> before(n);
  std::vector<double> fastest(n, 0.0);  // the fastest planned speed so far, m/s
  double worst = 0.0;
  const int steps = int(std::lround(1.5 / s.dt));
  for (int k = 1; k <= steps; ++k) {
    run.run_until(k * s.dt);
    for (size_t c = 0; c < n; ++c) {
      const glm::vec3 p3(anim->world_joints()[c * joints][3]);
      const glm::vec2 p(p3.x, p3.z);
      const CharacterControl& ctl = run.animation().controls()[c];
      const std::span<const float> blend = run.animation().blends().subspan(c * styles, styles);
      fastest[c] = std::max(fastest[c], double(blend_stride(anim->model(), blend) * ctl.cadence_hz * ctl.gait));
      // From the third step on: the first places the root on its planted foot (a one-step move).
      if (k > 2 && fastest[c] > 0.5) worst = std::max(worst, double(glm::distance(p, before[c])) / s.dt / fastest[c]);
      before[c] = p;
    }
  }
  std::printf("default scene, first 1.5 s: pelvis speed at most %.2fx the fastest planned\n", worst);
  EXPECT_LE(worst, 1.4);
}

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
