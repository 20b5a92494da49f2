#pragma once
// The runtime's network of Van der Pol oscillators on the CPU: the dynamic primitives of
// docs/algorithms.md section 3 and the reference the GPU oscillator pass is tested against.
//
// For character c and source j (j = 0..S-1), with v = y':
//   y_cj'' + lambda (y_cj^2 - k) y_cj' + w0_c^2 y_cj
//       = alpha sum_{l != j} (y_cl' - y_cj')                    (within one character)
//       + beta  sum_{e in N(c)} w_e (y_{n(e)j}' - y_cj')          (same source, neighbours n(e))
// The neighbour graph is CSR (offsets, neighbours, optional per-edge weights w_e, default 1).
//
// Synchronization bound (Lohmiller & Slotine 1998; Wang & Slotine 2005): the uncoupled velocity
// dynamics expand at most at rate lambda k (at y = 0), and velocity coupling with gain g over a
// graph with Laplacian L contracts the directions transverse to the synchronous solution at rate
// g lambda_2(L) (the algebraic connectivity). g lambda_2(L) > lambda k therefore makes the
// synchronous solution globally attracting. Within a character the graph is complete (lambda_2 =
// S); the two couplings act on different directions (the combined Laplacian is the Kronecker sum
// alpha L_{K_S} (+) beta L_G, lambda_2 = min(alpha S, beta lambda_2(G))), so sources lock when
// alpha S > lambda k and each source locks across the crowd when beta lambda_2(G) > lambda k.
// Measured (tools/oscillator_study, 100 characters): the bound is sufficient, not necessary, and
// says nothing about speed. Below it identical characters often lock too, but a ring also keeps
// "twisted" states (phases winding around the ring, r ~ 0) as a second attractor (stable at 0.1 x
// the bound); above it they decay. Strong coupling overdamps the high Laplacian modes, which then
// decay at only ~w0^2 / (beta lambda_max): a 100-ring at 2 x the bound needs ~185 s to reach
// r > 0.99, at 0.1 x 11 s. Characters with different w0_c lock only when the coupling beats the
// detuning (and keep small phase offsets).
#include <cstdint>
#include <numbers>
#include <span>
#include <vector>

namespace crowdsynth {

// Network constants (units: seconds, radians, y in the oscillator's own units).
struct OscillatorParams {
  // Damping gain lambda (1/s, for k = 1). The amplitude relaxes to the limit cycle at rate about
  // lambda k (time constant 0.5 s = half a gait cycle at 2), while eps = lambda k / w0 = 0.33
  // keeps the cycle close to a sinusoid (period +0.7 %, eps^2/16). Ours (the paper gives no
  // values); the transients are measured by tools/oscillator_study.
  double lambda = 2.0;
  // Amplitude parameter k: the limit-cycle amplitude is ~2 sqrt(k). 1 because the source maps
  // normalize y by the amplitude (docs/algorithms.md section 3), so only the ratio matters.
  double k = 1.0;
  // Eigenfrequency (rad/s) a new character starts with: 2 pi / T_cycle, T_cycle = 1.05 s, the
  // middle of the CMU-16 straight-walk clip medians (0.9-1.2 s, learning/data/gait_cycles.cpp). The
  // learner measures the cycle of each model; this default stands in until a model says otherwise.
  // Per-character values live in OscillatorState::w0 (following changes cadence).
  double w0 = 2.0 * std::numbers::pi / 1.05;
  // Within-character velocity coupling (1/s). 1.5 gives alpha S - lambda k = 2.5 > 0 for S = 3
  // (twice the bound 2/3 plus a margin), so the three sources of a character lock in ~2 s.
  double alpha = 1.5;
  // Between-character velocity coupling (1/s). The bound depends on the graph: beta > lambda k /
  // lambda_2(G) (e.g. a 100-character ring needs beta > 507, which also needs dt < 1.4 ms, see
  // stable_substep_bound). 1.0 is the default of a network built without a scene (a scene sets its
  // own gain per coupling graph, SceneCoupling): on a random geometric graph of 100 (mean degree ~11, lambda_2 = 0.23) it is 0.11 x the bound and
  // locks identical characters in ~13 s; 4.4 (0.5 x) locks them in 4 s, +-5 % detuned ones too.
  // Check between_character_margin for the graph in use.
  double beta = 1.0;
  // Fixed substep (s). RK4 at w0 dt = 0.05 has a phase error of ~1e-7 rad per cycle; 1/120 s is
  // two substeps per 60 Hz frame and ~30x inside the RK4 stability limit of the defaults.
  double dt = 1.0 / 120.0;
};

// Neighbour graph between characters, CSR: the neighbours of character c are
// neighbours[offsets[c] .. offsets[c+1]), with weights[e] (or 1 when weights is empty).
// Coupling uses the edges as listed (a directed graph is allowed); the spectral functions below
// use the symmetric part (W + W^T) / 2, which is what the contraction bound sees.
struct CouplingGraph {
  std::vector<int32_t> offsets{0};
  std::vector<int32_t> neighbours;
  std::vector<float> weights;  // empty, or one per neighbour entry
  int nodes() const { return static_cast<int>(offsets.size()) - 1; }
};

// Builds a symmetric graph on `nodes` nodes from undirected edges (a, b), each listed once; each
// edge appears in the rows of both ends, rows in edge order. weights: empty or one per edge.
// Throws std::invalid_argument for out-of-range nodes, self loops or a weights size mismatch.
CouplingGraph coupling_graph_from_edges(int nodes, std::span<const std::pair<int, int>> edges,
                                        std::span<const float> weights = {});

// Structure-of-arrays state, characters x sources, index c * sources + j. T is float (the GPU's
// precision) or double (studies, references).
template <typename T>
struct OscillatorState {
  int characters = 0;
  int sources = 0;
  std::vector<T> y;        // characters * sources
  std::vector<T> ydot;     // characters * sources
  std::vector<T> w0;       // characters, rad/s
  int64_t substeps = 0;    // substeps taken since construction
  double pending_s = 0.0;  // frame time not yet covered by a whole substep (oscillator_advance)

  // All y = ydot = 0 (the unstable equilibrium: set a state before stepping) and w0_c = w0.
  // Throws std::invalid_argument for characters < 0, sources < 1 or w0 <= 0.
  OscillatorState(int characters, int sources, double w0);
  int size() const { return characters * sources; }
};

// Scratch for oscillator_step: RK4 stage states and slopes, created once for a state's sizes so
// that a step allocates nothing. The contents mean nothing between calls.
template <typename T>
struct OscillatorWorkspace {
  // Throws std::invalid_argument for characters < 0 or sources < 1.
  OscillatorWorkspace(int characters, int sources);
  int characters = 0;
  int sources = 0;
  std::vector<T> stage_y, stage_v;  // state at which the current slope is evaluated
  std::vector<T> slope_v;           // v' at the stage state (y' is stage_v itself)
  std::vector<T> sum_y, sum_v;      // k1 + 2 k2 + 2 k3 + k4
};

// Throws std::invalid_argument (naming the field) unless the offsets are non-decreasing from 0
// to neighbours.size(), every neighbour is a node index and weights are empty or one per
// neighbour. Allocates nothing unless it throws.
void validate_coupling_graph(const CouplingGraph& graph);

// Throws std::invalid_argument (naming the field) unless lambda >= 0, k > 0, alpha >= 0,
// beta >= 0, dt > 0, every w0_c > 0, the arrays match the sizes, the workspace matches the state
// and, when graph is given, graph->nodes() == characters, offsets are non-decreasing from 0,
// neighbours are in range and weights are empty or one per neighbour. Call once at setup (and
// after changing the graph); the per-frame functions only assert.
template <typename T>
void validate_oscillator_network(const OscillatorState<T>& state, const OscillatorParams& params,
                                 const CouplingGraph* graph,
                                 const OscillatorWorkspace<T>& workspace);

// Advances every character by one classic RK4 substep of params.dt. Two-phase: every slope is
// computed from the previous stage's state only, so the result does not depend on character
// order (bitwise, as long as each character's neighbour list keeps its order). graph = nullptr
// (or beta = 0) turns the between-character coupling off. Allocates nothing; the preconditions
// of validate_oscillator_network are asserted.
template <typename T>
void oscillator_step(OscillatorState<T>& state, const OscillatorParams& params,
                     const CouplingGraph* graph, OscillatorWorkspace<T>& workspace);

// The substeps a frame of frame_s seconds covers, the rule oscillator_advance and the GPU twin
// share: frame_s (if > 0) is added to pending_s, floor(pending_s / dt) substeps are taken (a
// remainder within 1e-6 of a substep counts as whole) and pending_s keeps the rest. At most
// kMaxSubstepsPerAdvance are taken (2^20: 2.4 h of the default 1/120 s substeps, 105 s of the
// smallest a model may hold, 1e-4 s); the time past the cap is dropped (pending_s = 0), so an
// absurd frame time neither overflows the count nor runs for hours. dt must be > 0.
inline constexpr int kMaxSubstepsPerAdvance = 1 << 20;
int take_substeps(double& pending_s, double dt, double frame_s);

// Advances by a frame of frame_s seconds in whole substeps of the fixed params.dt: the frame time
// is added to state.pending_s and floor(pending_s / dt) substeps are run (a remainder within 1e-6
// of a substep counts as whole, so 60 frames of 1/60 s give 120 substeps of 1/120 s). The state
// therefore depends only on the number of substeps, not on how the time was cut into frames, and
// lags the frame time by pending_s < dt. Cost is proportional to frame_s up to take_substeps's
// cap. Returns the number of substeps run. frame_s < 0 counts as 0.
template <typename T>
int oscillator_advance(OscillatorState<T>& state, const OscillatorParams& params,
                       const CouplingGraph* graph, OscillatorWorkspace<T>& workspace,
                       double frame_s);

// Phase theta = atan2(-y'/w0, y) in (-pi, pi] (increases with time: y = A cos(w0 t) -> w0 t).
double oscillator_phase(double y, double ydot, double w0);
// Amplitude estimate sqrt(y^2 + (y'/w0)^2): exact for a sinusoid, 2 sqrt(k) on average along the
// limit cycle with a ripple of order eps = lambda k / w0 (the cycle is not a sinusoid).
double oscillator_amplitude(double y, double ydot, double w0);

// Kuramoto order parameter r = |mean_c exp(i theta_cj)| over all characters for one source
// (1 = all in phase, ~1/sqrt(N) for independent phases). 0 for a state without characters.
template <typename T>
double order_parameter(const OscillatorState<T>& state, int source);

// Algebraic connectivity lambda_2 of the Laplacian L = D - W of the symmetric part of `graph`,
// by Lanczos with full reorthogonalization on the complement of the constant vector (random
// start, fixed seed), then Sturm bisection on the tridiagonal matrix.
struct AlgebraicConnectivity {
  double lambda2 = 0.0;   // smallest Ritz value: lambda_2 when converged, else an upper bound
  double residual = 0.0;  // ||L x - lambda2 x|| of its Ritz vector (an eigenvalue lies this close)
  double lambda_max = 0.0;  // largest Ritz value: a lower bound on the largest eigenvalue, exact
                            // with `exact` (the large end converges much faster than lambda_2)
  int iterations = 0;       // Lanczos steps taken
  bool exact = false;       // the Krylov space became invariant (always when nodes <= iterations+1)
};
// Memory 8 nodes max_iterations bytes and time O(nodes max_iterations^2): exact (to rounding) for
// graphs up to max_iterations + 1 nodes; beyond that the value converges fast for well-connected
// graphs and slowly for long rings or paths (check residual). 0 for a disconnected graph.
// Throws std::invalid_argument for a malformed graph or max_iterations < 1; 0 for nodes < 2.
AlgebraicConnectivity algebraic_connectivity(const CouplingGraph& graph, int max_iterations = 500);

// Upper bound on the largest Laplacian eigenvalue (Gershgorin: 2 x the largest weighted degree of
// the symmetric part).
double laplacian_max_eigenvalue_bound(const CouplingGraph& graph);

// gain * lambda2 - lambda k: > 0 guarantees synchronization over a graph with that lambda_2.
double contraction_margin(double gain, double lambda2, const OscillatorParams& params);
// The within-character margin: complete graph of `sources` nodes, lambda_2 = sources.
double within_character_margin(const OscillatorParams& params, int sources);
// The between-character margin for a neighbour graph with algebraic connectivity lambda2.
double between_character_margin(const OscillatorParams& params, double lambda2);

// Largest substep for which explicit RK4 stays stable on the stiffest (velocity) direction,
// 2.78 / (alpha S + beta lambda_max + lambda (y_max^2 - k)), with y_max = 2.2 sqrt(k) (the limit
// cycle peak with a 10 % margin) and lambda_max bounded by Gershgorin (graph may be null). Use a
// dt well below it (accuracy needs more than stability).
double stable_substep_bound(const OscillatorParams& params, int sources,
                            const CouplingGraph* graph);

}  // namespace crowdsynth
