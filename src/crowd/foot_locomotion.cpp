#include "crowd/foot_locomotion.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace crowdsynth {
namespace {

// The swing clearance's weight: from kClearSpeed[0] to kClearSpeed[1] times the root's speed
// (at least kClearMinRootSpeed) of the drawn ankle's speed, low-passed over kClearTau seconds (the
// exports' rule at 1.25 m/s, anim/walk_root_motion.cpp, there in m/s on the sole's centroid over
// a centred 0.1 s window).
constexpr float kClearSpeed[2] = {0.6f, 1.2f};
constexpr float kClearMinRootSpeed = 0.25f;  // m/s: a standing walker's foot that steps is lifted
constexpr float kClearTau = 0.05f;

}  // namespace

FootLocomotion::FootLocomotion(int count, int feedback_lag, float dt, RootSmoothing smoothing)
    : lag_(feedback_lag), dt_(dt), smoothing_(smoothing) {
  if (count < 0) throw std::invalid_argument("locomotion: negative character count");
  if (feedback_lag != 0 && feedback_lag != 1) throw std::invalid_argument("locomotion: feedback lag must be 0 or 1");
  if (!(dt > 0.0f) || !std::isfinite(dt)) throw std::invalid_argument("locomotion: the step must be > 0 s");
  if (!(smoothing.tau >= 0.0f) || !(smoothing.pull >= 0.0f) || !(smoothing.release > 0.0f) ||
      !(smoothing.max_gap >= 0.0f) || !(smoothing.stand_pull >= 0.0f) || !std::isfinite(smoothing.tau) ||
      !std::isfinite(smoothing.pull) || !std::isfinite(smoothing.release) || !std::isfinite(smoothing.max_gap) ||
      !std::isfinite(smoothing.stand_pull))
    throw std::invalid_argument(
        "locomotion: root smoothing needs tau >= 0, pull >= 0, release > 0, max_gap >= 0 and stand_pull >= 0");
  if (smoothing.tau > 0.0f) stage_alpha_ = 1.0f - std::exp(-dt / smoothing.tau);
  walk_pull_ = 1.0f - std::exp(-dt * smoothing.pull);
  const size_t n = size_t(count);
  stage1_.assign(n, glm::vec2(0.0f));
  stage2_.assign(n, glm::vec2(0.0f));
  offset_[0].assign(n, glm::vec2(0.0f));
  offset_[1].assign(n, glm::vec2(0.0f));
  placed_.assign(n, 0);
  released_.assign(n, FootPlant{});
  released_foot_.assign(n, -1);
  stance_.assign(n, -1);
  anchor_.assign(n, glm::vec2(0.0f));
  for (int f = 0; f < 2; ++f) {
    last_[f].assign(n, glm::vec2(0.0f));
    prev_[f].assign(n, glm::vec2(0.0f));
    prev2_[f].assign(n, glm::vec2(0.0f));
  }
  samples_.assign(n, 0);
  root_.assign(n, glm::vec2(0.0f));
  clear_alpha_ = 1.0f - std::exp(-dt / kClearTau);
  for (int f = 0; f < 2; ++f) {
    drawn_[f].assign(n, glm::vec2(0.0f));
    fast_[f].assign(n, 0.0f);
    clear_[f].assign(n, 0.0f);
  }
}

void FootLocomotion::observe(std::span<const CharacterFeedback> feedback, std::span<const CharacterControl> posed) {
  const size_t n = stance_.size();
  if (feedback.size() != n || posed.size() != n) throw std::invalid_argument("locomotion: size mismatch");
  for (size_t c = 0; c < n; ++c) {
    const CharacterFeedback& fb = feedback[c];
    const glm::vec3 feet[2] = {fb.left_foot, fb.right_foot};
    const glm::vec2 drawn_now[2] = {fb.left_drawn, fb.right_drawn};
    const float body_speed = std::max(kClearMinRootSpeed, glm::length(posed[c].position - root_[c]) / dt_);
    root_[c] = posed[c].position;
    for (int f = 0; f < 2; ++f) {
      prev2_[f][c] = prev_[f][c];
      prev_[f][c] = last_[f][c];
      last_[f][c] = glm::vec2(feet[f].x, feet[f].z);
      const glm::vec2 w = world_of(posed[c], glm::vec3(drawn_now[f].x, 0.0f, drawn_now[f].y));
      if (samples_[c] > 0) fast_[f][c] = glm::smoothstep(kClearSpeed[0], kClearSpeed[1], glm::length(w - drawn_[f][c]) / (dt_ * body_speed));
      drawn_[f][c] = w;
    }
    if (samples_[c] < 3) ++samples_[c];
    const bool down[2] = {(fb.contacts & kLeftStance) != 0, (fb.contacts & kRightStance) != 0};
    int s = stance_[c];
    int next = s;
    if (s < 0) {
      // The first stance foot: the one travelling backwards faster (the planted one), which
      // needs two samples. Picking the lower foot from the first sample alone anchored the
      // swinging foot whenever both were about as low, and the start-up slipped by up to 110 mm
      // in one step (default scene, measured); until then the root stays where it was placed.
      if (samples_[c] >= 2) next = (last_[0][c].y - prev_[0][c].y) <= (last_[1][c].y - prev_[1][c].y) ? 0 : 1;
    } else if (samples_[c] >= 2) {
      // The planted foot carries the body: it is the one travelling backwards in the heading
      // frame (forward velocity -speed). Hand over when the other foot moves backwards faster and
      // is down (contact bit, or lower than the current one).
      const int o = 1 - s;
      const float v_cur = last_[s][c].y - prev_[s][c].y, v_other = last_[o][c].y - prev_[o][c].y;
      if (v_other < v_cur && (down[o] || feet[o].y <= feet[s].y)) next = o;
    }
    if (next != s) {
      if (s >= 0) {
        ++events_;
        released_[c] = FootPlant{anchor_[c], 1.0f};
        released_foot_[c] = int8_t(s);
      }
      stance_[c] = int8_t(next);
      // Where the foot is drawn (a foot let go a moment ago may still be held off its model place).
      const glm::vec2 drawn = next == 0 ? fb.left_drawn : fb.right_drawn;
      anchor_[c] = world_of(posed[c], glm::vec3(drawn.x, 0.0f, drawn.y));
    }
  }
}

glm::vec2 FootLocomotion::extrapolated(size_t i, int foot) const {
  const float h = float(lag_ + 1);
  const glm::vec2 f0 = last_[foot][i], f1 = prev_[foot][i], f2 = prev2_[foot][i];
  if (samples_[i] >= 3)  // Newton form of the quadratic through the last three samples
    return f0 + h * (f0 - f1) + 0.5f * h * (h + 1.0f) * (f0 - 2.0f * f1 + f2);
  if (samples_[i] == 2) return f0 + h * (f0 - f1);
  return f0;
}

glm::vec2 FootLocomotion::next_position(int c, float heading, glm::vec2 fallback) const {
  const size_t i = size_t(c);
  const int s = stance_[i];
  if (s < 0) return fallback;
  return anchor_[i] - heading_to_world(heading, extrapolated(i, s));
}

glm::vec2 FootLocomotion::place(int c, float heading, glm::vec2 root, float gait, FootPlant (&plant)[2],
                                 glm::vec2 planned) {
  const size_t i = size_t(c);
  plant[0] = plant[1] = FootPlant{};
  const int s = stance_[i];
  if (s < 0) return root;
  if (smoothing_.tau <= 0.0f) return next_position(c, heading, root);
  const glm::vec2 off[2] = {heading_to_world(heading, extrapolated(i, 0)),
                            heading_to_world(heading, extrapolated(i, 1))};
  const glm::vec2 anchored = anchor_[i] - off[s];
  glm::vec2 next = anchored;
  if (placed_[i] >= 1) {
    // The anchored root's velocity with the anchor held: its offset from the foot changed.
    const glm::vec2 v = (offset_[size_t(s)][i] - off[s]) / dt_;
    if (placed_[i] == 1) {
      // The first placed step: the filter starts at the walker's planned velocity where the
      // caller gives it (a scene's walkers start mid-stride, at their pace), else at the anchored
      // root's. From the anchored root's (0.75 m/s for a knights humanoid whose pace is 1.2 m/s)
      // the feet ran ahead until the first change of stance foot, where the root surged to 2.0
      // m/s within 0.1 s.
      stage1_[i] = stage2_[i] = std::isfinite(planned.x) ? planned : v;
      placed_[i] = 2;
    }
    stage1_[i] += stage_alpha_ * (v - stage1_[i]);
    stage2_[i] += stage_alpha_ * (stage1_[i] - stage2_[i]);
    const glm::vec2 predicted = root + dt_ * stage2_[i];
    // A walking character's pull is the step's constant (two exp per character and step measured
    // 0.6 ms at 100,000 on this VM, alone); a slowing one's depends on its stride amplitude.
    const float stand = std::clamp(1.0f - gait, 0.0f, 1.0f);
    const float pull = stand > 0.0f ? 1.0f - std::exp(-dt_ * (smoothing_.pull + stand * smoothing_.stand_pull))
                                    : walk_pull_;
    next = predicted + pull * (anchored - predicted);
    // The gap the stance leg takes up stays within max_gap: beyond, the root follows the foot.
    const glm::vec2 gap = anchored - next;
    const float g = glm::length(gap);
    if (g > smoothing_.max_gap) next = anchored - gap * (smoothing_.max_gap / g);
  } else {
    placed_[i] = 1;
  }
  offset_[0][i] = off[0];
  offset_[1][i] = off[1];
  plant[s] = FootPlant{anchor_[i], 1.0f};
  const int r = released_foot_[i];
  if (r >= 0 && r != s && released_[i].weight > 0.0f) {
    released_[i].weight = std::max(0.0f, released_[i].weight - dt_ / smoothing_.release);
    plant[r] = released_[i];
  }
  // The clearance follows the fast-foot weight where the foot is not planted and falls to 0 where
  // it is, low-passed either way: a foot let go comes into it over a few steps, not in one. A
  // foot being let go (its released plant fading) comes into it as the plant fades: held at 0
  // until the plant was gone, a foot whose phase the coupling yanked was dragged 0.16-0.36 m along
  // the floor in 2-7 frames (default scene, its first 1.5 s).
  for (int f = 0; f < 2; ++f) {
    float& w = clear_[size_t(f)][i];
    w += clear_alpha_ * ((1.0f - plant[f].weight) * fast_[size_t(f)][i] - w);
    if (plant[f].weight < 1.0f) plant[f].clear = w;
  }
  return next;
}

}  // namespace crowdsynth
