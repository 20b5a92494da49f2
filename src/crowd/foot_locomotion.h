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
#include <limits>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "anim/crowd_animation.h"

namespace crowdsynth {

// The unit direction (x, z) of `heading` (radians, 0 = +z): heading_to_world of the frame's +z.
inline glm::vec2 heading_forward(float heading) { return glm::vec2(std::sin(heading), std::cos(heading)); }
// R(heading) applied to a heading-frame vector (x, z): the world (x, z) offset.
inline glm::vec2 heading_to_world(float heading, glm::vec2 v) {
  const float c = std::cos(heading), s = std::sin(heading);
  return glm::vec2(c * v.x + s * v.y, -s * v.x + c * v.y);
}
// World position (x, z) of a heading-frame point posed at `control`.
inline glm::vec2 world_of(const CharacterControl& control, const glm::vec3& p) {
  return control.position + heading_to_world(control.heading, glm::vec2(p.x, p.z));
}

// A steady pelvis (place()): the root anchored to the planted foot copies the synthesized stance
// ankle's uneven travel under the hip (1.5-1.7 m/s early and late in a stance, 0.25 m/s at mid
// stance for the straight style: docs/feet.md), so the pelvis surged. place() moves the root at
// the anchored root's velocity low-passed by two first-order stages of time constant `tau`,
// plus `pull` (1/s) times the gap between the anchored root and that prediction, and the
// stance leg's IK (CharacterControl::plant) holds the planted foot on its anchor meanwhile. The
// gap starts at zero at every contact event (the new anchor is where the foot is drawn), so it
// stays within what a leg takes up (measured: docs/feet.md), and never exceeds `max_gap`. The foot
// that hands over is let go over `release` seconds; the next anchor is where that foot is drawn.
// tau 0: the root is the anchored root and nothing is planted.
//
// Swing clearance (CharacterControl::plant's `clear`): a foot that is not planted gets the weight
// smoothstep(0.6, 1.2) of its drawn ankle's world speed over the last feedback step divided by
// the root's over the same step (at least 0.25 m/s; 0 while planted, and times 1 - the plant's
// weight while a released plant fades), low-passed with a 0.05 s time constant (so a foot let go
// comes into it over a few steps): a foot moving faster than its
// body is in the air, and the animation turns it toe up where its toe would pass lower than the
// clearance (anim/leg_ik.h: clear_foot); a slow one (a toe pushing off, a heel settling onto the
// ground) keeps the model's pose. Relative to the body's speed, so that it holds for any leg
// length: a walker at 1.25 m/s gets the exports' 0.75-1.5 m/s, the Knight (legs 0.32x the
// humanoid's, a third of its speed) a third of that. Off with tau 0.
struct RootSmoothing {
  // Measured on the default scene (pelvis ripple straight / brisk / veer_right, max anchored slip):
  // tau 0.2, pull 2: 0.43 / 0.38 / 0.43, 17 mm; 0.3, 1: 0.35 / 0.32 / 0.43, 28 mm; these: 0.30 /
  // 0.23 / 0.36, 23 mm. max_gap 0.08 held the root to the foot too often (0.55 / 0.62 / 0.62).
  float tau = 0.4f;       // seconds, >= 0
  float pull = 1.0f;      // 1/s, >= 0
  float release = 0.15f;  // seconds, > 0
  float max_gap = 0.15f;  // metres, >= 0: the most the stance leg takes up (the root follows beyond)
  // 1/s, >= 0, added to `pull` times (1 - stride amplitude): a walker slowing to a stand has no
  // gait ripple to smooth, and its root settles over the planted feet within a few tenths of a
  // second instead of drifting on for seconds.
  float stand_pull = 4.0f;
};

class FootLocomotion {
 public:
  // feedback_lag: 0 when feedback() after step k is of step k (CPU), 1 when it is of step k-1;
  // dt: the step (seconds, > 0). Throws std::invalid_argument for count < 0, a lag other than 0
  // or 1, a dt <= 0 or smoothing values out of range.
  FootLocomotion(int count, int feedback_lag, float dt = 1.0f / 60.0f, RootSmoothing smoothing = {});

  // Takes in the feedback now available and the controls that produced it (the controls of the
  // step the feedback is of). Updates stance feet and anchors. Allocates nothing.
  void observe(std::span<const CharacterFeedback> feedback, std::span<const CharacterControl> posed);

  // Root position for the next step of character c at heading `heading`; `fallback` until the
  // character's stance foot is known (its second feedback sample).
  glm::vec2 next_position(int c, float heading, glm::vec2 fallback) const;

  // Root position for the next step of character c at heading `heading`, its root being `root`
  // now and its stride amplitude `gait` (CharacterControl::gait), with the steady-pelvis
  // smoothing (RootSmoothing), which starts at `planned` (the walker's planned ground velocity,
  // m/s; NaN: the anchored root's first velocity); writes the plants that hold its feet
  // meanwhile into `plant` (left, right). Call once per character and step. Allocates nothing.
  glm::vec2 place(int c, float heading, glm::vec2 root, float gait, FootPlant (&plant)[2],
                  glm::vec2 planned = glm::vec2(std::numeric_limits<float>::quiet_NaN()));

  // Moves character c's anchor by `d` (world metres): the body separation moved its root by d,
  // and the planted foot goes with it (a slip of |d|, counted by the metrics).
  void shift_anchor(int c, glm::vec2 d) {
    anchor_[size_t(c)] += d;
    released_[size_t(c)].target += d;
  }

  int feedback_lag() const { return lag_; }
  int stance(int c) const { return stance_[size_t(c)]; }          // 0 left, 1 right, -1 none yet
  glm::vec2 anchor(int c) const { return anchor_[size_t(c)]; }
  int64_t contact_events() const { return events_; }              // stance changes so far

 private:
  // Foot `foot` of character i in the heading frame, extrapolated over the feedback horizon.
  glm::vec2 extrapolated(size_t i, int foot) const;

  int lag_;
  std::vector<int8_t> stance_;
  std::vector<glm::vec2> anchor_;
  std::vector<glm::vec2> last_[2], prev_[2], prev2_[2];  // per foot: last three heading-frame (x, z) samples
  std::vector<uint8_t> samples_;  // feedback samples seen (saturates at 3)
  // place(): the low-passed anchored-root velocity (two stages), each foot's world offset from
  // the root at the last place() (anchor - root if that foot were planted), and the foot let go
  // at the last contact event (target: its anchor; weight falling to 0 over smoothing.release).
  float dt_;
  RootSmoothing smoothing_;
  float stage_alpha_ = 0.0f, walk_pull_ = 0.0f;  // 1 - exp(-dt / tau), 1 - exp(-dt pull): per step, not per character
  std::vector<glm::vec2> stage1_, stage2_;
  std::vector<glm::vec2> offset_[2];
  std::vector<uint8_t> placed_;  // 0: no place() with a known stance yet, 1: offsets known, 2: velocity known
  std::vector<FootPlant> released_;
  std::vector<int8_t> released_foot_;
  // The swing clearance: each foot's drawn ankle (world x, z) at the last observe(), its speed's
  // weight then, and the clearance, low-passed in place().
  float clear_alpha_ = 0.0f;  // 1 - exp(-dt / 0.05 s)
  std::vector<glm::vec2> drawn_[2];
  std::vector<glm::vec2> root_;  // the posed root (x, z) at the last observe()
  std::vector<float> fast_[2], clear_[2];
  int64_t events_ = 0;
};

}  // namespace crowdsynth
