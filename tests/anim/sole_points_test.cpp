// Sole points of a skinned mesh (the vertex subset the ground metrics skin) and the per-style
// ground statistics built on them: known poses give known heights, pitches, clearances, slides,
// ripples and asymmetries.
#include "anim/sole_points.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "anim/foot_ground_stats.h"
#include "anim/humanoid_mesh.h"
#include "anim/skinning.h"
#include "io/model_file.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

const SynergyModel& model() {
  static const SynergyModel m = load_model(test::source_dir() / "assets" / "default_model.csm");
  return m;
}

int joint(const Skeleton& s, const char* name) {
  for (int j = 0; j < s.joint_count(); ++j)
    if (s.names[j] == name) return j;
  return -1;
}

// Skin matrices of the bind pose moved by `m`, with joint `j` (and below: here only the foot and
// toe) additionally rotated by `foot` about its own bind position.
std::vector<gpu::SkinMatrix> skins(const SkinnedMesh& mesh, const glm::mat4& m, int j = -1, int toe = -1,
                                   const glm::mat4& foot = glm::mat4(1.0f)) {
  std::vector<gpu::SkinMatrix> out;
  const glm::vec3 pivot = j >= 0 ? glm::vec3(glm::inverse(mesh.inverse_bind[size_t(j)])[3]) : glm::vec3(0.0f);
  const glm::mat4 about = glm::translate(glm::mat4(1.0f), pivot) * foot * glm::translate(glm::mat4(1.0f), -pivot);
  for (size_t k = 0; k < mesh.inverse_bind.size(); ++k)
    out.push_back(to_skin_matrix(int(k) == j || int(k) == toe ? m * about : m));
  return out;
}

TEST(SolePoints, BindPoseLowestVertexIsTheShoeBottom) {
  const SkinnedMesh mesh = make_humanoid_mesh(model().skeleton);
  const SolePoints soles = make_sole_points(mesh, model().skeleton);
  const int lfoot = joint(model().skeleton, "lfoot");
  float expected = INFINITY;
  for (size_t v = 0; v < mesh.vertex_count(); ++v)
    for (int k = 0; k < 4; ++k)
      if (mesh.joints[v][k] == lfoot && mesh.weights[v][k] > 0.5f) expected = std::min(expected, mesh.positions[v].y);
  ASSERT_FALSE(soles.position[0].empty());
  ASSERT_FALSE(soles.position[1].empty());
  // A small subset: the ground metrics skin it for every character and step.
  EXPECT_LT(soles.position[0].size(), mesh.vertex_count() / 5);
  SoleSample s;
  skin_sole_points(soles, skins(mesh, glm::mat4(1.0f)), s);
  EXPECT_FLOAT_EQ(s.lowest[0], expected);
  EXPECT_NEAR(s.lowest[0], s.lowest[1], 1e-5f);  // the mesh is mirror-symmetric
  EXPECT_NEAR(s.pitch_deg[0], 0.0f, 1e-3f);
  // Raised by 10 cm: 10 cm higher, pitch unchanged.
  SoleSample up;
  skin_sole_points(soles, skins(mesh, glm::translate(glm::mat4(1.0f), glm::vec3(0.3f, 0.1f, -0.2f))), up);
  EXPECT_NEAR(up.lowest[0] - s.lowest[0], 0.1f, 1e-5f);
  EXPECT_NEAR(up.toe[1].x - s.toe[1].x, 0.3f, 1e-5f);
}

TEST(SolePoints, PitchAndToeFollowTheFoot) {
  const Skeleton& sk = model().skeleton;
  const SkinnedMesh mesh = make_humanoid_mesh(sk);
  const SolePoints soles = make_sole_points(mesh, sk);
  const int lfoot = joint(sk, "lfoot"), ltoes = joint(sk, "ltoes");
  SoleSample flat, raised;
  skin_sole_points(soles, skins(mesh, glm::mat4(1.0f)), flat);
  // Toe up by 15 degrees about the lateral axis (+X: toe up is a negative angle about +X for a
  // +Z foot).
  const glm::mat4 toe_up = glm::rotate(glm::mat4(1.0f), glm::radians(-15.0f), glm::vec3(1, 0, 0));
  skin_sole_points(soles, skins(mesh, glm::mat4(1.0f), lfoot, ltoes, toe_up), raised);
  EXPECT_NEAR(raised.pitch_deg[0], 15.0f, 0.5f);
  EXPECT_NEAR(raised.pitch_deg[1], 0.0f, 1e-3f);
  EXPECT_GT(raised.toe[0].y, flat.toe[0].y + 0.02f);  // the toe point lies ~10 cm ahead of the ankle
  EXPECT_LT(raised.lowest[0], flat.lowest[0]);         // the heel goes down
}

// One walker, 60 Hz: the left foot planted for 30 steps at sole height -2 cm then swinging for 30
// up to +4 cm, the right foot always planted at +1 cm; the toe slides 5 cm over each stance; the
// pelvis speed alternates 1 and 2 m/s.
TEST(FootGroundStats, KnownSeriesGiveKnownFigures) {
  const double dt = 1.0 / 60.0;
  FootGroundStats stats({"a", "b"}, 1, dt);
  glm::vec2 pelvis(0.0f);
  for (int i = 0; i < 600; ++i) {
    const int k = i % 60;
    const bool left_stance = k < 30;
    SoleSample s;
    s.lowest[0] = left_stance ? -0.02f : float(0.04 * std::sin(3.14159265 * (k - 30) / 30.0));
    s.lowest[1] = 0.01f;
    s.toe[0] = glm::vec3(left_stance ? 0.05f * k / 29.0f : 0.05f, 0.0f, 0.0f);
    s.toe[1] = glm::vec3(1.0f, 0.0f, 0.0f);
    s.pitch_deg[0] = left_stance ? (k == 0 ? 12.0f : 0.0f) : -30.0f;  // lands at +12, stands flat at 0
    pelvis.x += float((i % 2 ? 2.0 : 1.0) * dt);
    stats.observe(0, 1, s, (left_stance ? 1u : 0u) | 2u, pelvis);
    stats.observe_jerk(1, i % 10 == 0, i % 10 == 0 ? 1000.0 : 10.0);
  }
  const std::vector<StyleGroundReport> r = stats.report();
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].style, "b");
  EXPECT_NEAR(r[0].stance_sole_p5, -0.02, 0.001);
  EXPECT_NEAR(r[0].stance_sole_min, -0.02, 1e-6);
  EXPECT_NEAR(r[0].swing_clearance_p50, 0.04, 0.002);
  EXPECT_EQ(r[0].swings, 9);  // the first swing's lift-off and the last's touch-down are seen
  EXPECT_DOUBLE_EQ(r[0].swings_clearing, 1.0);
  EXPECT_NEAR(r[0].slide_mean, 0.05, 0.002);
  EXPECT_NEAR(r[0].pelvis_ripple, (2.0 - 1.0) / 1.5, 0.02);
  EXPECT_EQ(r[0].windows, 9);  // no pace given: every window is steady
  EXPECT_EQ(r[0].windows_all, 9);
  EXPECT_DOUBLE_EQ(r[0].pelvis_ripple_all, r[0].pelvis_ripple);
  EXPECT_NEAR(r[0].heel_strike_deg, 12.0, 0.1);  // from the flat foot's median (0.1 degree bins)
  EXPECT_NEAR(r[0].flat_pitch_deg, 0.0, 0.1);
  EXPECT_NEAR(r[0].sole_asymmetry, 0.03, 1e-5);
  EXPECT_NEAR(r[0].jerk_p99_turning, 1000.0, 30.0);
  EXPECT_NEAR(r[0].jerk_p99_straight, 10.0, 0.3);
  EXPECT_DOUBLE_EQ(r[0].jerk_max, 1000.0);
}


// The contact bit rises while the landing foot is still 3 cm up: toe down (-20 degrees), then toe
// up (+18); the next frame the sole touches the ground heel first (+12 degrees): the heel strike
// is the landing's largest toe-up pitch (+18, not the contact bit's -20), and the slide counts
// only the frames on the ground.
TEST(FootGroundStats, HeelStrikeIsThePitchWhereTheSoleFirstTouches) {
  FootGroundStats stats({"a"}, 1, 1.0 / 30.0);
  for (int i = 0; i < 300; ++i) {
    const int k = i % 30;
    const bool stance = k < 18;
    SoleSample s;
    const bool airborne = k < 2;  // contact bit set, sole above the ground
    s.lowest[0] = stance ? (airborne ? 0.03f : 0.0f) : 0.05f;
    s.lowest[1] = 0.0f;
    s.pitch_deg[0] = stance ? (airborne ? (k == 0 ? -20.0f : 18.0f) : (k == 2 ? 12.0f : 0.0f)) : -40.0f;
    // The toe moves 10 cm per frame in the air, 1 mm per frame on the ground.
    const float x = float(i / 30) * 1.5f + (k < 2 ? 0.1f * float(k) : 0.1f + 0.001f * float(k - 2));
    s.toe[0] = glm::vec3(x, 0.0f, 0.0f);
    s.toe[1] = glm::vec3(0.0f);
    stats.observe(0, 0, s, (stance ? 1u : 0u) | 2u, glm::vec2(0.04f * float(i), 0.0f));  // walking 1.2 m/s
  }
  const std::vector<StyleGroundReport> r = stats.report();
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].strikes, 9);  // the first contact's touch-down is not seen
  EXPECT_NEAR(r[0].heel_strike_deg, 18.0, 0.1);
  EXPECT_NEAR(r[0].slide_mean, 0.015, 1e-4);  // 15 frames of 1 mm after the first touch
}

// The flat foot is a walking one's: a walker that lands at +18 degrees and walks on a flat foot (0)
// for 10 s, then lands once more and stands for 20 s on feet pitched -6 degrees, strikes at +18
// from the flat foot (a median over every touching frame, the standing ones included, would give
// -6 and +24).
TEST(FootGroundStats, TheFlatFootIsAWalkingOnes) {
  const double dt = 1.0 / 30.0;
  FootGroundStats stats({"a"}, 1, dt);
  glm::vec2 pelvis(0.0f);
  for (int i = 0; i < 900; ++i) {
    const bool walking = i < 300;
    const int k = i % 30;
    const bool stance = !walking || k < 18;
    SoleSample s;
    s.lowest[0] = stance ? 0.0f : 0.05f;
    s.lowest[1] = 0.0f;
    s.pitch_deg[0] = walking || i == 300 ? (stance ? (k == 0 ? 18.0f : 0.0f) : -40.0f) : -6.0f;
    s.pitch_deg[1] = walking ? 0.0f : -6.0f;
    if (walking) pelvis.x += float(1.2 * dt);
    stats.observe(0, 0, s, (stance ? 1u : 0u) | 2u, pelvis);
  }
  const std::vector<StyleGroundReport> r = stats.report();
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].strikes, 10);  // the last lands into the stand
  EXPECT_NEAR(r[0].flat_pitch_deg, 0.0, 0.1);
  EXPECT_NEAR(r[0].heel_strike_deg, 18.0, 0.1);
}

// The ripple's steady windows: those in which the commanded pace holds within 10 %. A walker
// slowing from 1.5 to 0.5 m/s over its third second ripples by the change (2 / 1 = 2.0 there);
// its steady seconds ripple by the gait alone.
TEST(FootGroundStats, RippleOfChangingPaceIsCountedApart) {
  const double dt = 1.0 / 60.0;
  FootGroundStats stats({"a"}, 1, dt);
  glm::vec2 pelvis(0.0f);
  SoleSample s;
  for (int i = 0; i < 300; ++i) {
    const double t = i * dt;
    // Gait ripple of +-10 % about a pace of 1.5 m/s, then 1.5 -> 0.5 over the third second.
    const double pace = t < 2.0 ? 1.5 : (t < 3.0 ? 1.5 - (t - 2.0) : 0.5);
    pelvis.x += float(pace * (i % 2 ? 1.1 : 0.9) * dt);
    stats.observe(0, 0, s, 3u, pelvis, float(pace));
  }
  const std::vector<StyleGroundReport> r = stats.report();
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].windows_all, 4);  // the first step has no speed yet: 4 whole windows
  EXPECT_EQ(r[0].windows, 3);
  EXPECT_NEAR(r[0].pelvis_ripple, 0.2, 0.01);
  EXPECT_GT(r[0].pelvis_ripple_all, 0.4);
}

}  // namespace
}  // namespace crowdsynth
