#pragma once
// What `crowdsynth simulate` measures while a scene runs (observe() after every step):
//   - collisions: events = a pair coming closer than its contact distance r_i + r_j (centre
//     distance; CrowdSimulation::body_radii, "2 body radii") having been farther the step before;
//     pair-steps = steps x pairs spent that close; the distinct pairs that ever came closer than
//     r_i + r_j, than r_i + r_j - 1 cm and than (r_i + r_j) / 2 ("r"); minimum separation;
//   - lanes: at every order sample, over the characters that have someone walking the other way
//     (headings more than 90 deg apart) within 2 m, the share of their neighbours within 2 m that
//     walk their way (1: clean lanes; a random mix of two opposing groups gives ~0.5);
//   - goal arrivals: how many characters with goals reached their last one (on a looping route:
//     completed the first lap), and when (mean, and when 95 % of them had), against the ideal
//     straight-line time (route length / the speed the character started with); how many stand
//     within 0.3 m of their last goal at the end; every waypoint reached and laps completed;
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
// Memory is allocated at construction; observing allocates nothing but when a new pair comes
// closer than its contact distance (the distinct-pair sets) and the order-parameter series grows
// by one sample per sample interval.
#include <cstdint>
#include <span>
#include <string>
#include <unordered_set>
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
  // Distinct pairs that ever came closer than r_i + r_j, r_i + r_j - 1 cm, (r_i + r_j) / 2.
  int64_t pairs_within_contact = 0, pairs_within_target = 0, pairs_within_radius = 0;
  double min_gap = 0.0;          // metres: the smallest centre distance - (r_i + r_j) (negative: overlap)
  double lane_fraction = -1.0;   // see above; -1 when no one ever met someone walking the other way
  int64_t lane_samples = 0;      // (character, sample) entries averaged
  double min_separation = 0.0;   // metres (centre distance); search_radius when no pair came closer
  bool min_separation_found = false;
  double search_radius = 0.0;
  int with_goal = 0, arrivals = 0;               // arrivals: last waypoint (looping: first lap) reached
  int looping = 0;                               // characters with goals on a looping route
  int64_t waypoints_reached = 0;                 // every waypoint reached by anyone (loops revisit)
  int reached_any = 0;                           // characters that reached at least one waypoint
  int64_t laps = 0;                              // completed laps of looping routes
  double mean_arrival = 0.0, max_arrival = 0.0;  // seconds
  double arrival_95 = -1.0;                      // seconds by which 95 % of with_goal arrived; -1: never
  double mean_ideal = 0.0;                       // seconds: mean ideal time of those who arrived
  int near_goal = 0;                             // non-looping with_goal within 0.3 m of the last goal at the end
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
  void lane_sample(const CrowdSimulation& sim);
  // Slip and penetration of the feet this step; have_prev_ says whether last step's are kept.
  void feet_sample(const CrowdSimulation& sim);

  double dt_, order_every_, next_order_ = 0.0;
  std::vector<double> group_sums_;  // per group: sum cos, sum sin (2 pi phase), members
  SpatialGrid grid_;
  std::unordered_set<uint64_t> pairs_[3];  // pair keys (i << 32 | j) within contact, target, radius
  double lane_sum_ = 0.0;
  std::vector<double> ideal_;               // per character: ideal time to its last goal (NaN: none)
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
