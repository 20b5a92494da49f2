#pragma once
// Locomotion from foot contacts (docs/algorithms.md section 5): the root is moved so that the stance
// foot stays where it was planted,
//     position = anchor - R(heading) * stance_foot_in_heading_frame (x, z),
// with the anchor (the planted foot's world position) fixed between contact events. Turning the
// heading therefore turns the character about its planted foot, and the root advances as the
// planted foot travels backwards in the heading frame: the speed follows from the cadence and the
// stride of the style being animated, not from a separate speed parameter.
//
// Stance foot ("the lower foot with small speed", docs/algorithms.md section 5): a planted foot moves
// backwards in the heading frame at the walking speed, a swinging one forwards. The current
// stance foot is kept until the other one moves backwards faster and is down (its contact bit
// is set or it is the lower foot); then the anchor moves to where that foot was drawn (a contact
// event). The contact bits alone (ankle height) are not enough with the learned model: its
// swinging ankle passes as low as the planted one, and the landing foot is flagged while it
// still moves forwards, which would push the root backwards for a few steps.
//
// Feedback latency: the animation poses step k at the control written before step k, but the
// stance foot of step k is only known from its feedback. Feedback of step m is used to control
// step m + horizon (horizon = 1 on the CPU, whose feedback is of the step just taken, 2 on the
// GPU, whose feedback is one step late), with the foot extrapolated over the horizon by the
// quadratic through its last three feedback samples (measured: the mean anchored-foot slip of
// a straight walker is 1.2 mm per step, tests/crowd/crowd_behaviour_test.cpp). The anchor never moves between events, so the error of the
// extrapolation does not accumulate: it is the foot's heading-frame acceleration times
// (horizon dt)^2, measured in tests/crowd/foot_locomotion_test.cpp.
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "anim/crowd_animation.h"

namespace crowdsynth {

// R(heading) applied to a heading-frame vector (x, z): the world (x, z) offset.
inline glm::vec2 heading_to_world(float heading, glm::vec2 v) {
  const float c = std::cos(heading), s = std::sin(heading);
  return glm::vec2(c * v.x + s * v.y, -s * v.x + c * v.y);
}
// World position (x, z) of a heading-frame point posed at `control`.
inline glm::vec2 world_of(const CharacterControl& control, const glm::vec3& p) {
  return control.position + heading_to_world(control.heading, glm::vec2(p.x, p.z));
}

class FootLocomotion {
 public:
  // feedback_lag: 0 when feedback() after step k is of step k (CPU), 1 when it is of step k-1.
  // Throws std::invalid_argument for count < 0 or a lag other than 0 or 1.
  FootLocomotion(int count, int feedback_lag);

  // Takes in the feedback now available and the controls that produced it (the controls of the
  // step the feedback is of). Updates stance feet and anchors. Allocates nothing.
  void observe(std::span<const CharacterFeedback> feedback, std::span<const CharacterControl> posed);

  // Root position for the next step of character c at heading `heading`; `fallback` until the
  // character's stance foot is known (its second feedback sample).
  glm::vec2 next_position(int c, float heading, glm::vec2 fallback) const;

  // Moves character c's anchor by `d` (world metres): the body separation moved its root by d,
  // and the planted foot goes with it (a slip of |d|, counted by the metrics).
  void shift_anchor(int c, glm::vec2 d) { anchor_[size_t(c)] += d; }

  int feedback_lag() const { return lag_; }
  int stance(int c) const { return stance_[size_t(c)]; }          // 0 left, 1 right, -1 none yet
  glm::vec2 anchor(int c) const { return anchor_[size_t(c)]; }
  int64_t contact_events() const { return events_; }              // stance changes so far

 private:
  int lag_;
  std::vector<int8_t> stance_;
  std::vector<glm::vec2> anchor_;
  std::vector<glm::vec2> last_[2], prev_[2], prev2_[2];  // per foot: last three heading-frame (x, z) samples
  std::vector<uint8_t> samples_;  // feedback samples seen (saturates at 3)
  int64_t events_ = 0;
};

}  // namespace crowdsynth
