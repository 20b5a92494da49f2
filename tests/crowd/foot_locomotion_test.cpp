// The steady-pelvis root (FootLocomotion::place, crowd/foot_locomotion.h) on a synthetic walker
// whose planted foot travels back under the hip at an uneven speed, as the synthesized stance
// ankle does: 1.2 m/s on average with a +-0.8 m/s swing at twice the step rate. The anchored
// root (next_position) copies that swing; the smoothed root must not, and the plant that holds
// the foot must keep it on its anchor with the gap the leg takes up within max_gap.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "crowd/foot_locomotion.h"

namespace crowdsynth {
namespace {

constexpr float kDt = 1.0f / 60.0f;
constexpr float kStep = 0.55f;  // seconds per step: one foot's stance

// Heading-frame z of a planted foot `t` seconds into its stance: it starts 0.35 m ahead and moves
// back at 1.2 + 0.8 sin(2 pi t / (kStep / 2)) m/s. The other foot swings forwards.
float stance_z(float t) {
  const float w = 2.0f * std::numbers::pi_v<float> / (0.5f * kStep);
  return 0.35f - 1.2f * t + 0.8f / w * (std::cos(w * t) - 1.0f);
}

struct Walk {
  std::vector<float> root_speed, anchored_speed, gap;
  std::vector<float> swing_clear;  // the swinging foot's clearance weight from 60 % of its step on
  float stance_clear = 0.0f;       // the largest on the stance foot
  int handovers = 0;
  bool plant_on_anchor = true;
};

// A walker heading +z along a straight line for `seconds`; the feet alternate every kStep.
// `size` scales every length (and so every speed): 0.35 is about the Knight's legs.
Walk walk(RootSmoothing smoothing, float seconds, float size = 1.0f) {
  FootLocomotion loco(1, 0, kDt, smoothing);
  CharacterControl control;
  Walk w;
  glm::vec2 prev_root(0.0f), prev_anchored(0.0f);
  const int steps = int(seconds / kDt);
  for (int k = 0; k < steps; ++k) {
    const float t = float(k) * kDt;
    const int planted = int(t / kStep) % 2;
    const float into = std::fmod(t, kStep);
    CharacterFeedback fb;
    glm::vec3 feet[2];
    feet[planted] = size * glm::vec3(planted == 0 ? 0.1f : -0.1f, 0.08f, stance_z(into));
    feet[1 - planted] = size * glm::vec3(planted == 0 ? -0.1f : 0.1f, 0.15f, stance_z(kStep) + 1.2f * into);
    fb.left_foot = feet[0];
    fb.right_foot = feet[1];
    // Drawn where the plants put them (heading frame of this control).
    for (int f = 0; f < 2; ++f) {
      glm::vec2 d(feet[f].x, feet[f].z);
      const FootPlant& p = control.plant[f];
      if (p.weight > 0.0f) d += p.weight * ((p.target - control.position) - d);
      (f == 0 ? fb.left_drawn : fb.right_drawn) = d;
    }
    fb.contacts = planted == 0 ? kLeftStance : kRightStance;
    const CharacterControl posed = control;
    loco.observe(std::span<const CharacterFeedback>(&fb, 1), std::span<const CharacterControl>(&posed, 1));
    const glm::vec2 anchored = loco.next_position(0, 0.0f, control.position);
    FootPlant plant[2];
    const glm::vec2 next = loco.place(0, 0.0f, control.position, 1.0f, plant);
    const int s = loco.stance(0);
    if (s >= 0) {
      if (plant[s].weight != 1.0f || plant[s].target != loco.anchor(0)) w.plant_on_anchor = false;
      w.gap.push_back(glm::length(anchored - next));
    }
    if (t > 1.0f && into > 0.6f * kStep) w.swing_clear.push_back(plant[1 - planted].clear);
    if (loco.stance(0) >= 0) w.stance_clear = std::max(w.stance_clear, plant[loco.stance(0)].clear);
    if (k > 0 && t > 1.0f) {
      w.root_speed.push_back(glm::length(next - prev_root) / kDt);
      w.anchored_speed.push_back(glm::length(anchored - prev_anchored) / kDt);
    }
    prev_root = next;
    prev_anchored = anchored;
    control.position = next;
    control.plant[0] = plant[0];
    control.plant[1] = plant[1];
  }
  w.handovers = int(loco.contact_events());
  return w;
}

// (max - min) / mean over the samples.
double ripple(const std::vector<float>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  double mean = 0.0;
  for (float x : v) mean += x;
  mean /= double(v.size());
  return (*hi - *lo) / mean;
}

TEST(FootLocomotionPlace, SmoothedRootDoesNotCopyTheStanceFootsUnevenTravel) {
  const Walk w = walk(RootSmoothing{}, 8.0f);
  const double anchored = ripple(w.anchored_speed), smoothed = ripple(w.root_speed);
  std::printf("speed ripple: anchored root %.2f, smoothed root %.2f; largest gap %.3f m; %d handovers\n",
              anchored, smoothed, double(*std::max_element(w.gap.begin(), w.gap.end())), w.handovers);
  EXPECT_GT(anchored, 1.0) << "the synthetic stance foot must make the anchored root surge";
  EXPECT_LT(smoothed, 0.25 * anchored);
  EXPECT_GE(w.handovers, 12);
  EXPECT_TRUE(w.plant_on_anchor) << "the stance foot's plant is its anchor at weight 1";
  for (float g : w.gap) EXPECT_LE(g, RootSmoothing{}.max_gap + 1e-5f);
  // The mean speed stays near the feet's 1.2 m/s. Measured 1.29: the gap a stance ends with is
  // dropped at the handover (the next anchor is where the new foot is drawn), and on this
  // synthetic foot the smoothed root ends its stances 3-5 cm ahead. The shipped scenes' mean
  // speeds are unchanged by the smoothing (default 1.20 against 1.21 m/s, emotions 1.15 / 1.16).
  double mean = 0.0;
  for (float v : w.root_speed) mean += v;
  EXPECT_NEAR(mean / double(w.root_speed.size()), 1.2, 0.12);
}

// The swing clearance's weight (FootLocomotion: the drawn ankle's speed over the root's): full on
// the swinging foot once it is let go (0.15 s) and the weight's low-pass has followed (0.05 s time
// constant), for a walker of the humanoid's size and for one with the Knight's short legs, whose
// feet move a third as fast (a weight on absolute speeds, 0.75-1.5 m/s, gave it 0.06 there); never
// on the stance foot.
TEST(FootLocomotionPlace, SwingClearanceWeightsTheSwingingFootAtAnySize) {
  for (float size : {1.0f, 0.35f}) {
    const Walk w = walk(RootSmoothing{}, 6.0f, size);
    ASSERT_FALSE(w.swing_clear.empty());
    const float lowest = *std::min_element(w.swing_clear.begin(), w.swing_clear.end());
    std::printf("size %.2f: swinging foot's clearance weight from 60 %% of its step on >= %.3f\n", size, lowest);
    EXPECT_GT(lowest, 0.95f) << "size " << size;
    EXPECT_EQ(w.stance_clear, 0.0f) << "size " << size;
  }
}

TEST(FootLocomotionPlace, TauZeroIsTheAnchoredRootWithNothingPlanted) {
  RootSmoothing off;
  off.tau = 0.0f;
  const Walk w = walk(off, 4.0f);
  for (size_t i = 0; i < w.root_speed.size(); ++i) EXPECT_NEAR(w.root_speed[i], w.anchored_speed[i], 1e-3f);
  for (float g : w.gap) EXPECT_LT(g, 1e-6f);
  EXPECT_FALSE(w.plant_on_anchor) << "no plants without the smoothing";
}

TEST(FootLocomotionPlace, BadSmoothingIsRefused) {
  RootSmoothing bad;
  bad.release = 0.0f;
  EXPECT_THROW(FootLocomotion(1, 0, kDt, bad), std::invalid_argument);
  bad = RootSmoothing{};
  bad.max_gap = -1.0f;
  EXPECT_THROW(FootLocomotion(1, 0, kDt, bad), std::invalid_argument);
  bad = RootSmoothing{};
  bad.stand_pull = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(FootLocomotion(1, 0, kDt, bad), std::invalid_argument);
  EXPECT_THROW(FootLocomotion(1, 0, 0.0f), std::invalid_argument);
}

}  // namespace
}  // namespace crowdsynth
