#pragma once
// Navigation dynamics of the heading (Schoener & Dose 1995; Fajen & Warren 2003;
// docs/algorithms.md section 4). For character i with heading phi_i:
//     d phi_i/dt = g_goal sin(phi_goal_i - phi_i)
//                + sum_j g_avoid  sin(D_ij) exp(-D_ij^2 / (2 s_phi^2))    exp(-d_ij^2 / (2 s_d^2))
//                + sum_j g_pcoll  sin(P_ij) exp(-P_ij^2 / (2 s_phi_pc^2)) exp(-(d_ij^pc)^2 / (2 s_d_pc^2))
//                + sum_o g_obst   sin(D_io) exp(-D_io^2 / (2 s_phi^2))    exp(-d_io^2 / (2 s_d_obst^2))
// D_ij = phi_i - phi_ij (phi_ij: direction from i to j), P_ij the same at the predicted closest
// approach (r = p_j - p_i, v = v_j - v_i, t* = max(0, -r.v / |v|^2), both advanced by t*), D_io
// towards the closest point of static obstacle o (d_io: distance to its surface). Angles wrapped
// to (-pi, pi]. Headings: 0 = +Z, forward = (sin phi, cos phi) in (x, z).
//
// Details the paper leaves out (ours): terms are cut off where their Gaussians fall below
// exp(-4.5) (3 sigma in distance, 3 sigma in angle), the predictive term only looks at pairs
// closer than predict_radius that approach (t* > 0: for the others the term would repeat the
// instantaneous one with a wider angle and throw co-walkers at each other) within
// `horizon` seconds, a repulsion at |D| below
// `tie_angle` (dead ahead: sin D = 0 is an unstable balance, e.g. two characters exactly head-on)
// is taken at +tie_angle, so both sides of a tie pass each other the same way (to their right in
// heading terms), and the sum is clamped to +-max_turn_rate. Neighbours come from a uniform grid
// with cells of cell_size metres.
//
// Evaluation (navigation.cpp, pair_kernel.h): characters are visited in grid order, in blocks of
// 32; for each, the kernel finds the grid rows trimmed to its query disc and runs its candidates,
// a lane group at a time, through the cutoffs above; then atan2 and exp are evaluated on the
// surviving pairs of the whole block at once (four lanes, SSE2; eight lanes, AVX2, where the CPU
// has it; both give the same bits). exp is a polynomial (relative error ~2e-7) and the headings'
// sin/cos another (~1e-7), so a term differs from the plain definition by float rounding
// (tests/crowd/navigation_test.cpp compares with an all-pairs evaluation). The terms are not
// antisymmetric (each depends on its own character's heading), so every pair is evaluated from
// both ends.
//
// Two-phase: heading_rate[i] is computed from the read-only inputs only, so the result does not
// depend on character order or thread count. A step allocates nothing once the grid has grown to
// the crowd (after the first steps).
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "crowd/pair_kernel.h"
#include "crowd/spatial_grid.h"
#include "crowd/worker_pool.h"

namespace crowdsynth {

struct NavigationParams {
  // Gains (1/s). Goal 1: the heading relaxes to the goal direction with a 1 s time constant; a
  // stiffer goal turns walkers harder at waypoints and their planted feet slip more (the crossing
  // benchmark scenes set 3). Avoidance 2 and predictive 2.5 per neighbour: a close neighbour ahead
  // still outvotes the goal, while the body separation (body_separation.h) keeps the bodies apart.
  // Obstacles 4: walls win. Values and measurements: docs/tuning.md.
  float goal_gain = 1.0f;
  float avoid_gain = 2.0f;
  float predict_gain = 2.5f;
  float obstacle_gain = 4.0f;
  // Widths. Angular 60 deg: obstacles ahead matter most, those beside still push (so walkers side
  // by side are not squeezed together). Distance 0.9 m: avoidance starts ~2.5 m out (3 sigma),
  // about one and a half strides. The predictive term's angular width is wider (1.6 rad): a near
  // miss puts the other at ~90 deg at the closest approach, exactly the case the term exists for.
  float sigma_phi = 1.04719755f;  // 60 deg
  float sigma_d = 0.9f;
  float predict_sigma_phi = 1.6f;
  float predict_sigma_d = 0.9f;
  float obstacle_sigma_d = 0.6f;
  // Predictive look-ahead: pairs within predict_radius metres whose closest approach is at most
  // `horizon` seconds away (two walkers closing at 2.6 m/s cover 6 m in 2.3 s).
  float predict_radius = 6.0f;
  float horizon = 3.0f;
  // Pairs closing slower than this (m/s) are left to the instantaneous term: a co-walking
  // neighbour's relative velocity is gait ripple, and predicting from it throws walkers of a
  // marching block at each other.
  float predict_min_speed = 0.3f;
  // The predictive term fades in over predict_ramp seconds of t* (weight min(1, t* / ramp)) and
  // over one predict_min_speed of closing speed (min(1, (|v| - min_speed) / min_speed)), so a
  // neighbour whose relative velocity flickers between approaching and receding does not switch
  // the whole term on and off from one step to the next (heading chatter, foot slips).
  // 0 = the switched term.
  float predict_ramp = 0.5f;  // seconds
  // The predictive term is evaluated for each character every predict_every steps (staggered:
  // character i on the steps where (step + i) % predict_every == 0) and its last sum reused in
  // between; 1 = every step, the default, because skipping steps let more pairs collide in the
  // crossing scene (docs/tuning.md).
  int predict_every = 1;
  // Steering rate (Hz): the simulation (crowd_simulation.h) evaluates these dynamics every
  // max(1, round(1 / (steer_hz dt))) of its steps, all characters at once, and holds each
  // character's heading rate and pace in between; the heading is still integrated every step, so
  // it moves continuously (its rate is piecewise constant). 10 Hz, the rate ORCA is commonly run
  // at; >= 1 / dt steers every step.
  float steer_hz = 10.0f;
  float tie_angle = 0.05f;      // rad, see above
  float max_turn_rate = 2.0f;   // rad/s, ~115 deg/s: a brisk turn on the spot
  // Grid cell, metres (~2 sigma_d). Enlarged to a thirtieth of the query radius where it is
  // smaller (a query then spans at most 64 rows of cells).
  float cell_size = 2.0f;
  // Speed (ours): a walker's pace is
  //     f = clamp(min_j (d_j - slow_stop) / (slow_distance + slow_time u_j), 0, 1)
  // over the neighbours j within +-slow_angle of its heading (d_j: distance, u_j: closing speed,
  // >= 0): a car-following rule with a time headway (the "intelligent driver model" of Treiber et
  // al. 2000 in its simplest form). Someone ahead who walks as fast (u = 0) slows a walker only
  // within slow_distance of slow_stop, someone coming closer from farther away in proportion to
  // how fast. The simulation scales the cadence by max(f, slow_min) and the stride by
  // f / max(f, slow_min), so the walking speed is f times the style's and a walker blocked at
  // slow_stop stands (CrowdSimulation). slow_distance = 0 turns it off.
  float slow_distance = 0.2f;   // metres: a co-walker's gap where slowing starts (1 m lattice: 0.4 m free)
  float slow_time = 0.5f;       // seconds: half a gait cycle of reaction (two walkers closing head-on
                                // at 2.6 m/s start slowing 2.1 m apart)
  float slow_stop = 0.6f;       // metres: ~2 body radii plus a margin
  float slow_angle = 0.5f;      // rad (~30 deg)
  float slow_min = 0.35f;       // the slowest cadence factor (below it the stride shortens)
};

struct CircleObstacle {
  glm::vec2 center{0.0f};
  float radius = 0.5f;
};
struct SegmentObstacle {
  glm::vec2 a{0.0f}, b{1.0f, 0.0f};
};

// Read-only inputs of one step, one entry per character.
struct NavigationInput {
  std::span<const glm::vec2> position;   // metres (x, z)
  std::span<const float> heading;        // radians
  std::span<const glm::vec2> velocity;   // m/s, used by the predictive term
  std::span<const float> goal_heading;   // radians; NaN = no goal (no goal term)
  std::span<const float> goal_gain;      // empty = params.goal_gain for all, else per character
};

// Which terms a step evaluates (tests switch terms off to compare).
struct NavigationTerms {
  bool goal = true, avoid = true, predict = true, obstacles = true;
};

class NavigationSystem {
 public:
  // Throws std::invalid_argument for non-positive widths, radii or cell size, or threads < 1.
  NavigationSystem(const NavigationParams& params, int threads = 1);

  void set_obstacles(std::vector<CircleObstacle> circles, std::vector<SegmentObstacle> segments);
  const NavigationParams& params() const { return params_; }

  // Writes d phi/dt (rad/s) for every character. Sizes must match (std::invalid_argument).
  // speed_factor (empty, or one per character) receives the pace f of the slow-down rule, [0, 1].
  void heading_rates(const NavigationInput& in, std::span<float> heading_rate,
                     NavigationTerms terms = {}, std::span<float> speed_factor = {});

  // Neighbour search only: builds the grid and counts, per character, the others within
  // `radius` (for the benchmark's neighbour-search share and for tests). Returns the total.
  int64_t count_neighbours(std::span<const glm::vec2> position, float radius);

  // The pair kernel's back end: nav::best_pair_back_end() unless set (std::invalid_argument
  // for one this CPU cannot run). Every back end gives the same results.
  void set_pair_back_end(nav::PairBackEnd b);
  nav::PairBackEnd pair_back_end() const { return back_end_; }

  // Time split of the last heading_rates call (seconds): grid build + sorted copy, terms.
  double last_grid_seconds() const { return grid_s_; }
  double last_terms_seconds() const { return terms_s_; }

 private:
  void sort_inputs(const NavigationInput& in);

  NavigationParams params_;
  SpatialGrid grid_;
  nav::PairBackEnd back_end_;
  const nav::PairLanes* lanes_;
  std::unique_ptr<WorkerPool> pool_;
  std::vector<CircleObstacle> circles_;
  std::vector<SegmentObstacle> segments_;
  // Inputs copied in grid order (structure of arrays), so the candidates of a row are contiguous.
  std::vector<float> sx_, sz_, svx_, svz_;
  std::vector<int32_t> sid_;
  // Predictive sums per character (original index) reused between refreshes, and the step count.
  std::vector<float> predict_held_;
  int64_t predict_step_ = 0;
  double grid_s_ = 0.0, terms_s_ = 0.0;
};

// Wraps an angle to (-pi, pi].
float wrap_angle(float a);
// atan2 approximation (max error 1e-5 rad), used in the inner loops.
float fast_atan2(float y, float x);

}  // namespace crowdsynth
