#include "crowd/foot_locomotion.h"

#include <stdexcept>

namespace crowdsynth {

FootLocomotion::FootLocomotion(int count, int feedback_lag) : lag_(feedback_lag) {
  if (count < 0) throw std::invalid_argument("locomotion: negative character count");
  if (feedback_lag != 0 && feedback_lag != 1) throw std::invalid_argument("locomotion: feedback lag must be 0 or 1");
  const size_t n = size_t(count);
  stance_.assign(n, -1);
  anchor_.assign(n, glm::vec2(0.0f));
  for (int f = 0; f < 2; ++f) {
    last_[f].assign(n, glm::vec2(0.0f));
    prev_[f].assign(n, glm::vec2(0.0f));
    prev2_[f].assign(n, glm::vec2(0.0f));
  }
  samples_.assign(n, 0);
}

void FootLocomotion::observe(std::span<const CharacterFeedback> feedback, std::span<const CharacterControl> posed) {
  const size_t n = stance_.size();
  if (feedback.size() != n || posed.size() != n) throw std::invalid_argument("locomotion: size mismatch");
  for (size_t c = 0; c < n; ++c) {
    const CharacterFeedback& fb = feedback[c];
    const glm::vec3 feet[2] = {fb.left_foot, fb.right_foot};
    for (int f = 0; f < 2; ++f) {
      prev2_[f][c] = prev_[f][c];
      prev_[f][c] = last_[f][c];
      last_[f][c] = glm::vec2(feet[f].x, feet[f].z);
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
      if (s >= 0) ++events_;
      stance_[c] = int8_t(next);
      anchor_[c] = world_of(posed[c], feet[next]);
    }
  }
}

glm::vec2 FootLocomotion::next_position(int c, float heading, glm::vec2 fallback) const {
  const size_t i = size_t(c);
  const int s = stance_[i];
  if (s < 0) return fallback;
  const float h = float(lag_ + 1);
  const glm::vec2 f0 = last_[s][i], f1 = prev_[s][i], f2 = prev2_[s][i];
  glm::vec2 foot = f0;
  if (samples_[i] >= 3)  // Newton form of the quadratic through the last three samples
    foot = f0 + h * (f0 - f1) + 0.5f * h * (h + 1.0f) * (f0 - 2.0f * f1 + f2);
  else if (samples_[i] == 2)
    foot = f0 + h * (f0 - f1);
  return anchor_[i] - heading_to_world(heading, foot);
}

}  // namespace crowdsynth
