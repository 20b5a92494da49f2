#pragma once
// Hard separation of the characters' bodies (discs on the ground): after the steering and the
// locomotion have placed every root for the next step, separate() moves them apart so that no two
// are closer than the sum of their radii and none stands inside an obstacle (a circle's radius
// plus its own, a wall segment's distance its own radius), to within `tolerance`.
//
// The heading dynamics (navigation.h) only turn a walker and the slow-down rule only slows it, so
// nothing stopped two lateral neighbours from being squeezed into one place when an oncoming group
// pushed them together (1,000-character head-on crossing: 1,337 pairs closer than 0.30 m, min
// separation 0.0017 m). This is the guarantee on top: a position-based projection (the "position
// based dynamics" constraint projection of Mueller et al. 2007 for non-penetration), so the
// steering keeps its lanes and only the residual overlap of a step is removed.
//
// Method: candidate pairs are those closer than r_i + r_j + margin when the list is built
// (uniform grid), kept over the following calls while no character has moved more than margin / 2
// since (a Verlet list: a pair left out was more than r_i + r_j + margin apart, so it cannot have
// come closer than r_i + r_j), built again otherwise; then Jacobi iterations: every pair closer than its contact distance plus `tolerance`
// contributes half its shortfall to each end along the line between them (an obstacle the whole
// shortfall), each character moves by the mean of its contributions; after jacobi_iterations,
// Gauss-Seidel sweeps project each overlapping pair in turn. Until no pair is closer than its
// contact distance or after max_iterations. Both run in candidate order (grid order) on one
// thread, so the result is deterministic. A step allocates nothing once the buffers have grown to the crowd.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "crowd/navigation.h"
#include "crowd/spatial_grid.h"

namespace crowdsynth {

struct SeparationParams {
  // How far beyond touching (metres) an overlapping pair is pushed: 1 mm, so the iterations end
  // with every pair at least touching distance apart (the crowd targets allow 1 cm less).
  float tolerance = 0.001f;
  // Candidate margin (metres): pairs farther apart than r_i + r_j + margin when the candidate
  // list is built are not looked at, and the list is built again once a character has moved
  // margin / 2 since (walking, or pushed by the iterations). A walker at 1.3 m/s moves 2.2 cm per
  // 60 Hz step, so 0.05 m rebuilt the list at nearly every step; the default and its measurement
  // (navigation_bench, rebuilds and cost per step) are in docs/scenes.md.
  float margin = 0.25f;
  // Iteration cap of a step (all rounds): walking scenes need up to ~10 (measured); the cap only
  // bounds the cost of a pathological pile-up, which then keeps an overlap (residual).
  int max_iterations = 2000;
  // The first jacobi_iterations of a step are averaged Jacobi steps (order-free, and a lone
  // overlapping pair lands exactly at touching), the rest Gauss-Seidel sweeps in candidate order:
  // the Jacobi step stalls in a compressed pile (its pushes from opposite sides cancel), where
  // the sweeps converge (kSweepRelax in body_separation.cpp has the measurement).
  int jacobi_iterations = 50;
};

// What one separate() call did.
struct SeparationStats {
  int iterations = 0;
  int64_t pairs = 0;           // candidate pairs
  int rebuilds = 0;            // candidate lists built in this call
  int64_t moved = 0;           // characters moved
  float max_overlap = 0.0f;    // largest overlap before the projection, metres
  float residual = 0.0f;       // largest overlap left after it, metres
};

class BodySeparation {
 public:
  // Throws std::invalid_argument for a non-positive or non-finite tolerance or margin,
  // max_iterations < 1 or jacobi_iterations < 1 (the first pass measures max_overlap).
  explicit BodySeparation(SeparationParams params = {});

  void set_obstacles(std::vector<CircleObstacle> circles, std::vector<SegmentObstacle> segments);
  const SeparationParams& params() const { return params_; }

  // Moves `position` (metres, x z) apart as above; radius[i] > 0 is character i's body radius.
  // Non-finite positions are left alone. Sizes must match (std::invalid_argument). The candidate
  // list of the last call is reused where it is still valid (any positions and radii may be
  // passed: a change of count or radii, or a move beyond margin / 2, builds it again).
  SeparationStats separate(std::span<glm::vec2> position, std::span<const float> radius);

 private:
  void find_candidates(std::span<const glm::vec2> position, std::span<const float> radius, float r_max);
  // Whether the candidate list no longer covers `position` and `radius` (see above).
  bool stale(std::span<const glm::vec2> position, std::span<const float> radius) const;
  // Iterations on the candidates until none overlaps or `budget` (decremented) is spent.
  void iterate(std::span<glm::vec2> position, std::span<const float> radius, SeparationStats& st, int& budget);

  // One Jacobi pass: every overlap's contributions gathered into delta_ / contacts_, nothing
  // moved; one Gauss-Seidel sweep: every overlap projected in candidate order. Both return the
  // largest overlap they met.
  float gather(std::span<const glm::vec2> position, std::span<const float> radius);
  float sweep(std::span<glm::vec2> position, std::span<const float> radius);
  struct PairContact {
    size_t a = 0, b = 0;    // the candidate pair's characters
    bool touching = false;  // closer than r_a + r_b + tolerance (both finite)
    float overlap = 0.0f;   // r_a + r_b + tolerance - distance
    glm::vec2 u{0.0f};      // unit, from a to b
  };
  // Candidate pair k at `position`.
  PairContact pair_contact(std::span<const glm::vec2> position, std::span<const float> radius, size_t k) const;
  struct ObstacleContact {
    float overlap = 0.0f;  // beyond the tolerance
    glm::vec2 push{0.0f};  // unit, out of the obstacle
  };
  template <typename F>
  float for_each_obstacle_contact(std::span<const glm::vec2> position, std::span<const float> radius, F&& f) const;
  // Obstacle o (< circles: a circle, else a segment) against a body of radius r at p.
  ObstacleContact obstacle_contact(glm::vec2 p, float r, size_t o) const;

  SeparationParams params_;
  SpatialGrid grid_;
  std::vector<CircleObstacle> circles_;
  std::vector<SegmentObstacle> segments_;
  std::vector<int32_t> pair_a_, pair_b_;        // candidate pairs, a < b
  std::vector<int32_t> near_c_, near_o_;        // candidate (character, obstacle): o < circles = circle, else segment
  std::vector<glm::vec2> delta_, moved_;
  std::vector<glm::vec2> built_at_;   // positions the candidate list was built for
  std::vector<float> built_radius_;   // and the radii
  bool built_ = false;
  std::vector<int32_t> contacts_;
};

}  // namespace crowdsynth
