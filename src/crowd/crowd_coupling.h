#pragma once
// The between-character coupling graph of a scene (docs/algorithms.md section 3, "the same velocity
// coupling between characters ... makes crowds synchronize"): the union of
//   - group membership: per group, complete (<= 64 members), a ring (i, i+1 mod n) or a random
//     graph (each member draws `degree` partners in its group; seeded). A random graph is an
//     expander: its algebraic connectivity stays O(1) as the group grows, so the contraction
//     bound holds at a gain independent of group size, which a neighbour lattice cannot give;
//   - neighbours within `radius` (rebuilt as characters move, from a uniform grid);
//   - explicit pairs.
// A pair listed by several sources gets the sum of their gains. Edge weights are gain / beta of
// the model's oscillators, so beta * weight is the scene's gain (1/s). Rows list group edges,
// then pairs, then neighbours, each in increasing partner order: the graph is deterministic.
//
// Stability: explicit RK4 at the model's substep needs beta lambda_max small enough
// (stable_substep_bound). After a rebuild, if the bound falls below 2 substeps, every weight is
// scaled down to meet it and weight_scale() < 1 reports it.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "anim/oscillator_network.h"
#include "crowd/scene.h"
#include "crowd/spatial_grid.h"

namespace crowdsynth {

// One connected component of the coupling graph (characters joined by coupling edges).
struct ComponentReport {
  int size = 0;                // characters
  int first = 0;               // lowest character index in it
  double lambda2 = 0.0;        // algebraic connectivity of the component alone
  double lambda2_residual = 0.0;
  bool lambda2_exact = false;
  double margin = 0.0;         // beta lambda2 - lambda k: > 0: this component synchronizes
};

struct CouplingReport {
  int edges = 0;               // undirected edges (listed pairs)
  double lambda2 = 0.0;        // algebraic connectivity of the weighted graph
  double lambda2_residual = 0.0;
  bool lambda2_exact = false;
  double margin = 0.0;         // beta lambda2 - lambda k (> 0: synchronization guaranteed)
  double substep_bound = 0.0;  // stable_substep_bound, seconds
  double weight_scale = 1.0;   // < 1: weights reduced for stability
  // Per connected component with >= 2 characters (groups coupled separately: the whole graph's
  // lambda_2 is 0, but each group can still be guaranteed to synchronize), largest first.
  std::vector<ComponentReport> components;
  int uncoupled = 0;           // characters without any coupling edge
  double min_component_margin = 0.0;  // over `components` (0 when there are none)
  int components_positive = 0; // components with margin > 0
};

class CrowdCoupling {
 public:
  // group_of[c]: the scene group of character c. Throws std::invalid_argument for size mismatches.
  CrowdCoupling(const Scene& scene, std::span<const int> group_of, const OscillatorParams& oscillator, int sources);

  // True when the scene couples anyone at all.
  bool active() const { return active_; }
  // Rebuilds the graph for the given positions. Allocates nothing once the edge buffers have grown.
  void rebuild(std::span<const glm::vec2> position);
  const CouplingGraph& graph() const { return graph_; }
  double weight_scale() const { return scale_; }
  // Spectral check of the current graph (Lanczos, up to max_iterations; expensive for large
  // crowds: call at setup and at the end, not per step).
  // Also per connected component (CouplingReport::components).
  CouplingReport report(int max_iterations) const;

 private:
  void component_reports(int max_iterations, CouplingReport& r) const;
  struct Edge {
    int32_t a, b;
    float w;
  };
  OscillatorParams osc_;
  int sources_;
  bool active_ = false;
  float radius_ = 0.0f, radius_weight_ = 0.0f;
  std::vector<Edge> fixed_;   // group and pair edges, a < b
  std::vector<Edge> edges_;   // fixed + neighbours of the last rebuild
  std::vector<int32_t> degree_;
  SpatialGrid grid_;
  CouplingGraph graph_;
  double scale_ = 1.0;
};

}  // namespace crowdsynth
