#pragma once
// A scene run: steering (src/crowd) driving walking (a CrowdAnimation, CPU or GPU) in fixed
// steps of scene.dt. One step:
//   1. behaviour: goal direction (waypoints, circle; a follower along its group head's path,
//      follow_trail.h) and the following cadence factor w0 = w_nom clamp(1 + kappa (d - d*) /
//      d*, g_min, g_max), d along that path (docs/algorithms.md section 4);
//   2. navigation dynamics: d phi / dt from the goal, avoidance and predictive terms
//      (NavigationSystem), evaluated every steer_interval() steps and held in between (with the
//      slow-down rule's pace), the heading integrated every step by one explicit Euler step;
//   3. style morphing: the group's emotion blend at time t, mixed with the model's veer_left or
//      veer_right style by mu = |d phi / dt| / (that style's turn rate), low-passed (tau 0.3 s);
//      and the pace (cadence, then stride) slowed when someone is close ahead
//      (NavigationParams::slow_*) and on the way into a goal the walker stops at
//      (SceneGroup::on_arrival); a walker late on its route steers harder for its goal and
//      pushes on (urgency, crowd_simulation.cpp);
//   4. locomotion: the root placed from the planted foot on a smoothed path, the planted foot held
//      by the stance leg's IK (FootLocomotion::place, CharacterControl::plant), then the bodies kept
//      apart (BodySeparation: no two closer than the sum of their radii, none in an obstacle);
//   5. the coupling graph rebuilt every scene.coupling.rebuild_every seconds;
//   6. animation.step(dt), then its feedback taken in.
// Every phase reads the previous step's state and writes the next (two-phase), so results do not
// depend on character order or thread count. After construction a step allocates nothing.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "anim/crowd_animation.h"
#include "anim/synergy_model.h"
#include "crowd/body_separation.h"
#include "crowd/crowd_coupling.h"
#include "crowd/crowd_setup.h"
#include "crowd/follow_trail.h"
#include "crowd/foot_locomotion.h"
#include "crowd/navigation.h"
#include "crowd/scene.h"

namespace crowdsynth {

struct SimulationOptions {
  int feedback_lag = 0;  // 0: the animation's feedback is of the step just taken (CPU); 1: GPU
  int threads = 1;       // navigation worker threads (results are identical for any count)
  NavigationTerms terms; // for tests: switch navigation terms off
  bool separate = true;  // for tests: false leaves the bodies' separation out (step 4)
  RootSmoothing smoothing;  // the steady pelvis (foot_locomotion.h); tau 0: the root anchored to the planted foot
};

// The steps between two evaluations of the navigation dynamics at steer_hz (Hz) with steps of
// dt (s): max(1, round(1 / (steer_hz dt))); std::invalid_argument for a rate or dt <= 0.
int steer_interval(float steer_hz, double dt);

class CrowdSimulation {
 public:
  // The animation must have setup.count() characters and the model's styles, and have been
  // created from setup.controls / blends / phase. Throws std::invalid_argument otherwise.
  CrowdSimulation(const Scene& scene, const SynergyModel& model, const CrowdSetup& setup, CrowdAnimation& animation,
                  SimulationOptions options = {});

  void step();
  double time() const { return double(steps_) * scene_.dt; }
  int64_t steps() const { return steps_; }
  int count() const { return int(position_.size()); }

  const Scene& scene() const { return scene_; }
  CrowdAnimation& animation() { return anim_; }
  std::span<const CharacterFeedback> feedback() const { return anim_.feedback(); }
  // The controls of the step whose feedback animation.feedback() holds now.
  std::span<const CharacterControl> posed() const { return posed_; }
  std::span<const glm::vec2> positions() const { return position_; }
  std::span<const float> headings() const { return heading_; }
  std::span<const float> heading_rates() const { return rate_; }
  // Steps between two evaluations of the navigation dynamics (steer_interval).
  int steer_every() const { return steer_every_; }
  std::span<const glm::vec2> velocities() const { return velocity_; }
  // Per character: its body radius on the ground (scene_body_radii: the scene's body_radius times
  // the character's size), metres.
  std::span<const float> body_radii() const { return radius_; }
  // What the body separation did in the last step.
  const SeparationStats& last_separation() const { return separation_stats_; }
  // Seconds at which character c reached its last goal, on a looping route the end of its first
  // lap (NaN: not yet / no goal).
  std::span<const double> arrival_times() const { return arrival_; }
  // Per character: waypoints reached so far (every visit on a looping route counts) and laps
  // completed (looping routes: the last waypoint reached).
  std::span<const int> waypoints_reached() const { return reached_; }
  std::span<const int> laps() const { return laps_; }
  std::span<const int> leaders() const { return setup_.leader; }
  // Per character: the follow cadence factor of the last step (1 for non-followers), low-passed
  // like the turn blend (0.3 s) from the distance rule of the scene's follow spec.
  std::span<const float> follow_factors() const { return follow_; }
  const CrowdCoupling& coupling() const { return coupling_; }
  const FootLocomotion& locomotion() const { return locomotion_; }
  const CrowdSetup& setup() const { return setup_; }

  // Interactive changes (crowdsynth view). set_group_goal sends every member of `group` that has
  // no leader to the world position `goal` (metres, ground x/z) from the next step on, replacing
  // the group's waypoints or circle; members within scene.arrival_radius stop steering (and steer
  // back when they drift out), followers keep following. Throws std::out_of_range for a bad group.
  void set_group_goal(int group, glm::vec2 goal);
  // The goal set by set_group_goal, if any.
  std::optional<glm::vec2> group_goal(int group) const;
  // Changes the group's base style from the blend in force now to `blend` (one weight per model
  // style), linearly over `over` seconds (> 0), as a scene emotion key would; the group's later
  // scene emotion keys no longer apply. Throws std::invalid_argument for a blend of the wrong size
  // and std::out_of_range for a bad group.
  void set_group_style(int group, std::span<const float> blend, double over);
  // The group's base style blend of the last step (one weight per model style).
  std::span<const float> group_blend(int group) const;

 private:
  // A style change of one group made through set_group_style.
  struct StyleChange {
    bool active = false;
    double at = 0.0, over = 1.0;
    std::vector<float> from, to;
  };
  void group_base_blend(size_t group, double t, std::span<float> out) const;

  void behaviour();
  void waypoint_goal(size_t i, const SceneGroup& g, double t);
  void steer(double t);
  void turn_stages(size_t i, float rate, float stage_alpha, float (&side_mu)[2]);
  void set_up_trails();
  void separate_bodies(std::span<CharacterControl> controls);
  void schedule_routes();
  void size_streams();
  void rebuild_coupling();

  const Scene& scene_;
  const SynergyModel& model_;
  CrowdSetup setup_;
  CrowdAnimation& anim_;
  SimulationOptions options_;
  NavigationSystem navigation_;
  FootLocomotion locomotion_;
  BodySeparation separation_;
  SeparationStats separation_stats_;
  CrowdCoupling coupling_;
  int64_t steps_ = 0;
  double last_rebuild_ = 0.0;
  float coupling_strength_ = 1.0f;  // the start-up ramp's factor at the last rebuild_coupling
  int styles_;
  int steer_every_;  // steer_interval(scene.navigation.steer_hz, scene.dt)
  float turn_rate_left_ = 0.0f, turn_rate_right_ = 0.0f;  // rad/s of the turn styles
  // State (SoA).
  std::vector<glm::vec2> position_, velocity_, next_;
  std::vector<float> radius_;
  // Turn-blend filter stages: per character, left then right, kTurnBlendStages each.
  std::vector<float> turn_stage_;
  std::vector<float> speed_stage_;  // the pace's filter stages: kPaceStages per character
  FollowTrails trails_;             // the paths of the following groups' heads
  std::vector<float> heading_, rate_, goal_heading_, follow_, follow_target_, speed_, speed_target_;
  std::vector<float> schedule_;    // per character: the ideal time of its route, s (NaN: none)
  std::vector<float> goal_gain_;   // per character: the goal gain of the last steering, 1/s
  std::vector<float> urgency_;     // per character: how late it is, [0, 1] (kLateAfter)
  std::vector<float> goal_pace_;   // per character: the pace its goal allows (stopping), [0, 1]
  std::vector<float> pace_in_;     // per character: the pace into its low-pass, the last step's
  std::vector<uint8_t> standing_;  // per character: 0 on the way to its last goal, 1 standing on it, 2 walking back
  std::vector<int> waypoint_, reached_, laps_;
  std::vector<double> arrival_;
  std::vector<CharacterControl> posed_, last_written_;
  std::vector<float> group_blend_;  // groups x styles, of the last step
  std::vector<std::optional<glm::vec2>> goal_override_;  // per group (set_group_goal)
  std::vector<StyleChange> style_change_;                 // per group (set_group_style)
};

// The Kuramoto order parameter r = |mean_c exp(2 pi i phase_c)| of the gait phases in the
// feedback (1: all in step). 0 for no characters.
double gait_order_parameter(std::span<const CharacterFeedback> feedback);

}  // namespace crowdsynth
