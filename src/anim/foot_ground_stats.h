#pragma once
// How a walker's skinned feet meet the ground, per style: what `crowdsynth simulate`, the scene
// tests and the exports report (issue 16, "metrics of the skinned mesh"). Fed one SoleSample per
// walker ("track") and step, with its style, its contact bits and its pelvis position; every
// figure is of the mesh (sole_points.h), not of the ankle joint.
//
// Per style:
//   - stance sole: the lowest sole vertex of a foot whose contact bit is set (p5 and minimum);
//     lowest sole vertex of any foot in any frame (penetration);
//   - swing clearance: per swing (contact bit clear), the highest its lowest sole vertex rose;
//     the median and the minimum over swings, and the share of swings that rose above
//     kSwingClears;
//   - slide: per stance, the toe point's horizontal path over the frames in which the contact bit
//     is set and the lowest sole vertex touches the ground (kSoleTouches);
//   - pelvis ripple: (max - min) / mean of the pelvis's horizontal speed in 1 s windows (mean
//     over windows in which the walker moved, mean speed >= kMovingSpeed), over the steady
//     windows (the walker's commanded pace, where the caller gives it, within kSteadyPace of its
//     mean: what a steady walk of the mocap is compared with) and over all of them (a walker
//     slowing to a stop or starting from one ripples by its change of pace too);
//   - heel strike: the foot's largest pitch (toe up > 0) from a contact's start to the first frame
//     in which its sole touches the ground (kSoleTouches), mean, from the flat foot's pitch: the
//     median pitch of the stance frames whose sole touches while the walker moves (its pelvis at
//     kMovingSpeed or faster: not a standing walker's feet) (a skeleton's bind direction need not
//     lie flat: CMU's points 10-13 degrees down);
//   - left-right asymmetry: |mean stance sole height left - right|, and the same of the toe point;
//   - jerk: p95, p99 and max of the joint-angle DOFs' third differences (rad/s^3), and the p99 of
//     the samples taken while turning and while not (the caller decides what turning is).
// Memory is allocated at construction (fixed-bin histograms); observing allocates nothing.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "anim/sole_points.h"

namespace crowdsynth {

struct StyleGroundReport {
  std::string style;
  std::string body;  // the body type's name where a scene has several (crowd_ground_metrics.h), else empty
  int64_t stance_samples = 0, swings = 0, stances = 0, strikes = 0;
  int64_t windows = 0, windows_all = 0;  // pelvis ripple windows (1 s each): steady, all
  double stance_sole_p5 = 0.0, stance_sole_min = 0.0;    // metres above the ground
  double lowest_sole = 0.0;                              // any foot, any frame
  double swing_clearance_p50 = 0.0, swing_clearance_min = 0.0;  // metres
  double swings_clearing = 0.0;                          // share in [0, 1]
  double slide_mean = 0.0, slide_p95 = 0.0;              // metres per stance
  double pelvis_ripple = 0.0;                            // (max - min) / mean, mean over steady windows
  double pelvis_ripple_all = 0.0;                        // the same over every window
  double heel_strike_deg = 0.0;                          // from the flat foot
  double flat_pitch_deg = 0.0;                           // from the bind direction
  double sole_asymmetry = 0.0, toe_asymmetry = 0.0;      // metres
  int64_t jerk_samples = 0, jerk_turning_samples = 0;
  double jerk_p95 = 0.0, jerk_p99 = 0.0, jerk_max = 0.0;  // rad/s^3
  double jerk_p99_straight = 0.0, jerk_p99_turning = 0.0;
};

class FootGroundStats {
 public:
  // `styles`: the groups' style names (model order; repeated per body type where a scene has
  // several, with `bodies` naming each group's type: StyleGroundReport::body); `tracks`: walkers;
  // dt: seconds between observations (> 0).
  FootGroundStats(std::vector<std::string> styles, size_t tracks, double dt, std::vector<std::string> bodies = {});
  // One step of walker `track` in style `style` (an index into the names). contacts: bit 0 left,
  // bit 1 right (kLeftStance | kRightStance). pelvis: horizontal world position, metres. pace:
  // the walker's commanded ground speed (any unit; only its change within a window counts), or
  // negative where there is none (a single walk at its style's pace: every window is steady).
  void observe(size_t track, int style, const SoleSample& s, uint32_t contacts, glm::vec2 pelvis,
               float pace = -1.0f);
  // One joint-jerk sample (rad/s^3) of a walker in `style`.
  void observe_jerk(int style, bool turning, double jerk);
  // Styles with at least one observation, in model order.
  std::vector<StyleGroundReport> report() const;

 private:
  struct Histogram {
    double lo = 0.0, bin = 1.0;
    std::vector<int64_t> count;
    int64_t total = 0;
    void add(double v);
    double quantile(double q) const;
  };
  struct StyleAcc {
    Histogram stance, swing_peak, slide, jerk, jerk_straight, jerk_turning, flat_pitch;
    double stance_min = INFINITY, lowest = INFINITY, swing_min = INFINITY, jerk_max = 0.0;
    int64_t clearing = 0, strikes = 0, windows = 0, windows_all = 0, observed = 0;
    double slide_sum = 0.0, strike_sum = 0.0, ripple_sum = 0.0, ripple_sum_all = 0.0;
    double sole_sum[2] = {0, 0}, toe_sum[2] = {0, 0};
    int64_t foot_n[2] = {0, 0};
  };
  struct Track {
    bool seen = false;
    bool stance[2] = {false, false};
    glm::vec2 touch[2]{};     // toe at touch-down (not finite: the touch-down was not seen)
    glm::vec2 prev_toe[2]{};
    bool touching[2] = {false, false};
    bool strike_pending[2] = {false, false};  // touched down, not yet on the ground
    float strike_max[2] = {-INFINITY, -INFINITY};  // largest pitch since the touch-down
    double slide[2] = {0.0, 0.0};  // toe path of the open contact while the sole touches
    float peak[2] = {-INFINITY, -INFINITY};
    bool swing_open[2] = {false, false};
    glm::vec2 prev_pelvis{0.0f};
    int window_n = 0;
    double window_min = 0.0, window_max = 0.0, window_sum = 0.0;
    double pace_min = 0.0, pace_max = 0.0, pace_sum = 0.0;  // the window's commanded pace
  };

  void observe_foot(StyleAcc& a, Track& t, int f, const SoleSample& s, bool stance, bool moving);
  void observe_pelvis(StyleAcc& a, Track& t, glm::vec2 pelvis, float pace);

  std::vector<std::string> styles_, bodies_;
  std::vector<StyleAcc> acc_;
  std::vector<Track> tracks_;
  double dt_;
  int window_steps_;
};

}  // namespace crowdsynth
