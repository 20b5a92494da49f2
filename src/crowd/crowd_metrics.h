#pragma once
// What `crowdsynth simulate` measures while a scene runs (observe() after every step):
//   - collisions: events = a pair coming closer than 2 body radii (centre distance) having been
//     farther the step before; pair-steps = steps x pairs spent that close; minimum separation;
//   - goal arrivals: how many characters with goals reached their last one (on a looping route:
//     completed the first lap), and when; every waypoint reached and laps completed;
//   - synchrony: the Kuramoto order parameter of the gait phases over time, and the first time
//     it reached 0.99, for the whole crowd and per scene group (a coupled group can be in step
//     while the crowd as a whole is not);
//   - foot skating: per step, the horizontal world displacement of the planted (anchored) foot
//     and of every foot whose contact bit is set in both steps (includes the unanchored foot in
//     double support); max, mean and 99th percentile, metres per step;
//   - ground penetration: how far an ankle goes below the ground (metres); the skinned soles'
//     penetration, clearance, slide, pelvis ripple, heel strike, asymmetry and jerk per style are
//     in `ground` (crowd_ground_metrics.h);
//   - style-blend smoothness: the largest third time difference of the joint-angle DOFs (rad/s^3),
//     when the animation gives its DOFs (observe_dofs; the CPU animation does).
// Memory is allocated at construction; observing allocates nothing (the order-parameter series
// grows by one sample per sample interval).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "anim/foot_ground_stats.h"
#include "crowd/crowd_coupling.h"
#include "crowd/crowd_simulation.h"
#include "crowd/spatial_grid.h"

namespace crowdsynth {

struct SlipStats {
  double max = 0.0, mean = 0.0, p99 = 0.0;  // metres per step
  int64_t samples = 0;
};

// The order parameter of one scene group's members.
struct GroupOrder {
  std::string name;
  int count = 0;
  bool coupled = false;             // the group's own coupling topology is not "none"
  double final_order = 0.0;
  double time_to_order_099 = -1.0;  // -1: never
};

struct MetricsReport {
  std::string scene;
  int characters = 0;
  double seconds = 0.0;
  int64_t steps = 0;
  double dt = 0.0;
  int64_t collision_events = 0;
  int64_t collision_pair_steps = 0;
  // Events per pair of scene groups: groups x groups, row-major, the lower index first (a < b
  // in events_between[a * groups + b]; within a group at [a * groups + a]).
  std::vector<int64_t> events_between;
  double min_separation = 0.0;   // metres (centre distance); search_radius when no pair came closer
  bool min_separation_found = false;
  double search_radius = 0.0;
  int with_goal = 0, arrivals = 0;               // arrivals: last waypoint (looping: first lap) reached
  int looping = 0;                               // characters with goals on a looping route
  int64_t waypoints_reached = 0;                 // every waypoint reached by anyone (loops revisit)
  int reached_any = 0;                           // characters that reached at least one waypoint
  int64_t laps = 0;                              // completed laps of looping routes
  double mean_arrival = 0.0, max_arrival = 0.0;  // seconds
  std::vector<double> arrival_times;             // per character, NaN = none
  std::vector<std::pair<double, double>> order;  // (t, r)
  double final_order = 0.0;
  double time_to_order_099 = -1.0;               // -1: never
  std::vector<GroupOrder> group_order;           // per scene group, at the same sample times
  SlipStats anchored_slip, contact_slip;
  double max_penetration = 0.0, min_ankle_height = 0.0;
  bool jerk_measured = false;
  double max_jerk = 0.0, mean_jerk = 0.0;        // rad/s^3
  int64_t contact_events = 0;
  double mean_speed = 0.0;                       // m/s, root path length / time
  // The skinned feet per style (crowd_ground_metrics.h), when the scene ran on the CPU animation.
  std::vector<StyleGroundReport> ground;
  CouplingReport coupling_start, coupling_end;
  bool coupling_active = false;
};

class CrowdMetrics {
 public:
  // order_every: seconds between order-parameter samples.
  CrowdMetrics(const CrowdSimulation& sim, double order_every = 0.5);
  void observe(const CrowdSimulation& sim);
  // DOFs of every character (count x per_character, row per character), `angle[d]` = 1 for the
  // joint-angle DOFs that enter the jerk; the step's dt from the simulation.
  void observe_dofs(std::span<const float> dofs, std::span<const uint8_t> angle);
  // lambda2_iterations: Lanczos steps for the end-of-run coupling check.
  MetricsReport report(const CrowdSimulation& sim, int lambda2_iterations) const;

 private:
  void slip_sample(SlipStats& s, std::vector<int64_t>& hist, double d);

  void sample_order(const CrowdSimulation& sim, double t);

  double dt_, order_every_, next_order_ = 0.0;
  std::vector<double> group_sums_;  // per group: sum cos, sum sin (2 pi phase), members
  float radius2_;
  SpatialGrid grid_;
  std::vector<glm::vec2> prev_pos_, start_pos_;
  std::vector<glm::vec2> prev_foot_[2];
  std::vector<uint32_t> prev_contacts_;
  std::vector<int8_t> prev_stance_;
  bool have_prev_ = false;
  MetricsReport r_;
  std::vector<int64_t> hist_anchor_, hist_contact_;  // 0.1 mm bins up to 10 cm (+ overflow)
  double sum_anchor_ = 0.0, sum_contact_ = 0.0;
  // Jerk: the last three DOF frames.
  std::vector<float> dof_hist_[3];
  int dof_frames_ = 0;
  double jerk_sum_ = 0.0, path_ = 0.0;
  int64_t jerk_n_ = 0;
};

// The report as JSON (indent 2). NaN arrival times are null.
std::string metrics_json(const MetricsReport& r, bool with_series);
// A short human-readable summary (a few lines).
std::string metrics_summary(const MetricsReport& r);

}  // namespace crowdsynth
