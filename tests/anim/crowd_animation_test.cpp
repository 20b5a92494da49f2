// The CPU crowd animation (the contract between steering and walking): the pose follows the
// control's root transform exactly, the feedback is expressed in the heading frame whatever the
// root does, stance follows the feet, cadence follows the control, and coupling is checked.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "anim/crowd_animation.h"
#include "anim/humanoid_mesh.h"
#include "io/model_file.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

SynergyModel default_model() { return load_model(test::source_dir() / "assets" / "default_model.csm"); }

std::vector<glm::mat4> rest_inverse_bind(const SynergyModel& m) {
  return make_humanoid_mesh(m.skeleton).inverse_bind;
}

std::vector<float> one_style(const SynergyModel& m, int characters, int style) {
  std::vector<float> b(size_t(characters) * m.styles.size(), 0.0f);
  for (int c = 0; c < characters; ++c) b[size_t(c) * m.styles.size() + style] = 1.0f;
  return b;
}

TEST(CrowdAnimation, PoseIsTheHeadingFramePoseMovedToTheRoot) {
  const SynergyModel m = default_model();
  const std::vector<glm::mat4> ib = rest_inverse_bind(m);
  const float cadence = 1.0f / m.styles[0].cycle_duration;
  // Two characters at the same phase: one at the origin facing +Z, one elsewhere facing another way.
  std::vector<CharacterControl> controls = {{{0.0f, 0.0f}, 0.0f, cadence}, {{12.5f, -3.0f}, 2.1f, cadence}};
  const std::vector<float> phase = {0.3f, 0.3f};
  CpuCrowdAnimation anim(m, ib, controls, one_style(m, 2, 0), phase);
  const int joints = m.skeleton.joint_count();
  const glm::mat4 root = glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(12.5f, 0.0f, -3.0f)), 2.1f,
                                     glm::vec3(0, 1, 0));
  for (int step = 0; step < 50; ++step) {
    anim.step(1.0 / 60.0);
    const auto world = anim.world_joints();
    for (int j = 0; j < joints; ++j) {
      const glm::mat4 expect = root * world[j];
      const glm::mat4& got = world[size_t(joints) + j];
      for (int col = 0; col < 4; ++col)
        for (int row = 0; row < 3; ++row) ASSERT_NEAR(got[col][row], expect[col][row], 2e-5f) << j;
    }
    const CharacterFeedback& a = anim.feedback()[0];
    const CharacterFeedback& b = anim.feedback()[1];
    EXPECT_NEAR(glm::distance(a.left_foot, b.left_foot), 0.0f, 2e-5f);
    EXPECT_NEAR(glm::distance(a.right_foot, b.right_foot), 0.0f, 2e-5f);
    EXPECT_EQ(a.contacts, b.contacts);
    EXPECT_FLOAT_EQ(a.phase, b.phase);
  }
  // At heading 0 and the origin the heading frame is the world: the feedback is the FK result.
  const int lfoot = 3;
  ASSERT_EQ(m.skeleton.names[lfoot], "lfoot");
  EXPECT_NEAR(glm::distance(anim.feedback()[0].left_foot, glm::vec3(anim.world_joints()[lfoot][3])), 0.0f, 1e-6f);
}

// Over whole cycles each foot is planted for about the share of the cycle that the style's contact
// windows give, the planted foot is the lower one, and a lifted foot is never below a planted one.
TEST(CrowdAnimation, StanceFollowsTheFeet) {
  const SynergyModel m = default_model();
  const SynergyStyle& s = m.styles[0];
  const float cadence = 1.0f / s.cycle_duration;
  std::vector<CharacterControl> controls = {{{0.0f, 0.0f}, 0.0f, cadence}};
  const std::vector<float> phase = {0.0f};
  CpuCrowdAnimation anim(m, rest_inverse_bind(m), controls, one_style(m, 1, 0), phase);
  for (int i = 0; i < 4 * 120; ++i) anim.step(1.0 / 120.0);  // settle on the limit cycle
  int left = 0, right = 0, none = 0, total = 0;
  for (int i = 0; i < 6 * 120; ++i) {
    anim.step(1.0 / 120.0);
    const CharacterFeedback& fb = anim.feedback()[0];
    left += (fb.contacts & kLeftStance) != 0;
    right += (fb.contacts & kRightStance) != 0;
    none += fb.contacts == 0;
    if (fb.contacts == kLeftStance) {
      EXPECT_LE(fb.left_foot.y, fb.right_foot.y);
    } else if (fb.contacts == kRightStance) {
      EXPECT_LE(fb.right_foot.y, fb.left_foot.y);
    }
    ++total;
  }
  auto share = [](float b, float e) { return e >= b ? e - b : e - b + 1.0f; };
  const float expect = 0.5f * (share(s.left_contact_begin, s.left_contact_end) +
                               share(s.right_contact_begin, s.right_contact_end));
  EXPECT_NEAR(double(left + right) / (2.0 * total), expect, 0.1);
  EXPECT_NEAR(double(left) / total, double(right) / total, 0.15);
  EXPECT_LT(double(none) / total, 0.1) << "walking keeps a foot on the ground almost always";
  EXPECT_GT(anim.rule().stance_height, 0.0f);
}

// The phase advances at the control's cadence, and changing the cadence mid-run changes it.
TEST(CrowdAnimation, CadenceFollowsTheControl) {
  const SynergyModel m = default_model();
  const float cadence = 1.0f / m.styles[0].cycle_duration;
  std::vector<CharacterControl> controls = {{{0.0f, 0.0f}, 0.0f, cadence}};
  const std::vector<float> phase = {0.0f};
  CpuCrowdAnimation anim(m, rest_inverse_bind(m), controls, one_style(m, 1, 0), phase);
  auto cycles_in = [&](double seconds) {
    double unwrapped = 0.0, last = anim.feedback()[0].phase;
    for (int i = 0; i < int(seconds * 120); ++i) {
      anim.step(1.0 / 120.0);
      double d = anim.feedback()[0].phase - last;
      if (d < -0.5) d += 1.0;
      unwrapped += d;
      last = anim.feedback()[0].phase;
    }
    return unwrapped / seconds;
  };
  cycles_in(4.0);
  EXPECT_NEAR(cycles_in(5.0), cadence, 0.02 * cadence);
  anim.controls()[0].cadence_hz = 1.3f * cadence;
  cycles_in(3.0);
  EXPECT_NEAR(cycles_in(5.0), 1.3 * cadence, 0.02 * 1.3 * cadence);
}

// The stride amplitude (CharacterControl::gait) scales the sources' part of every learned DOF:
// three characters at the same phase with gait 1, 0.5 and 0: the last stands in the style's mean
// pose (its root raised by the standing offset), the middle one is halfway between the two, and
// the fixed DOFs do not move. A gait outside [0, 1] is refused. The mean pose's lower ankle then
// stands at the planted-ankle height (standing_root_offsets).
TEST(CrowdAnimation, GaitScalesTheSourcesAndZeroStandsInTheMeanPose) {
  const SynergyModel m = default_model();
  const float cadence = 1.0f / m.styles[0].cycle_duration;
  std::vector<CharacterControl> controls(3, CharacterControl{{0.0f, 0.0f}, 0.0f, cadence});
  controls[1].gait = 0.5f;
  controls[2].gait = 0.0f;
  CpuCrowdAnimation anim(m, rest_inverse_bind(m), controls, one_style(m, 3, 0), std::vector<float>{0.2f, 0.2f, 0.2f});
  for (int step = 0; step < 20; ++step) anim.step(1.0 / 60.0);
  const size_t d = m.dofs.size();
  const auto dofs = anim.dofs();
  size_t learned = 0, moving = 0;
  for (size_t k = 0; k < d; ++k) {
    if (!m.dofs[k].learned) {
      EXPECT_EQ(dofs[k], dofs[2 * d + k]);
      continue;
    }
    // The root height of a standing pose rises by the style's standing offset, halfway at 0.5.
    const bool height = m.dofs[k].kind == DofKind::RootHeight;
    const float rise = height ? standing_root_offsets(m, contact_rule(m))[0] : 0.0f;
    EXPECT_NEAR(dofs[2 * d + k], m.styles[0].means[learned] + rise, 1e-6f) << "DOF " << k;
    EXPECT_NEAR(dofs[d + k], 0.5f * (dofs[k] + dofs[2 * d + k]), 2e-6f) << "DOF " << k;
    moving += std::fabs(dofs[k] - dofs[2 * d + k]) > 1e-3f;
    ++learned;
  }
  EXPECT_GT(moving, learned / 2) << "the walking pose differs from the mean pose";
  const CharacterFeedback& standing = anim.feedback()[2];
  EXPECT_GE(std::min(standing.left_foot.y, standing.right_foot.y), anim.rule().ankle_height - 1e-4f);
  // A stride amplitude outside [0, 1] breaks the controls' contract (step() only asserts it).
  anim.controls()[0].gait = 1.5f;
  EXPECT_FALSE(valid_control(anim.controls()[0]));
  anim.controls()[0].gait = 1.0f;
  EXPECT_TRUE(valid_control(anim.controls()[0]));
}

TEST(CrowdAnimation, RejectsBadSizesAndCoupling) {
  const SynergyModel m = default_model();
  const std::vector<glm::mat4> ib = rest_inverse_bind(m);
  std::vector<CharacterControl> controls(3);
  const std::vector<float> phase(3, 0.0f);
  EXPECT_THROW(CpuCrowdAnimation(m, ib, controls, std::vector<float>(2), phase), std::invalid_argument);
  EXPECT_THROW(CpuCrowdAnimation(m, std::span(ib).first(4), controls, one_style(m, 3, 0), phase),
               std::invalid_argument);
  CpuCrowdAnimation anim(m, ib, controls, one_style(m, 3, 0), phase);
  const std::pair<int, int> edges[] = {{0, 1}};
  const CouplingGraph two = coupling_graph_from_edges(2, edges);
  EXPECT_THROW(anim.set_coupling(&two), std::invalid_argument);
  const CouplingGraph three = coupling_graph_from_edges(3, edges);
  anim.set_coupling(&three);
  // A cadence of 0 (or NaN) breaks the controls' contract (step() only asserts it).
  EXPECT_TRUE(valid_control(anim.controls()[1]));
  anim.controls()[1].cadence_hz = 0.0f;
  EXPECT_FALSE(valid_control(anim.controls()[1]));
  anim.controls()[1].cadence_hz = std::nanf("");
  EXPECT_FALSE(valid_control(anim.controls()[1]));
}

}  // namespace
}  // namespace crowdsynth
