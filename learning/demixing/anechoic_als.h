#pragma once
// Refinement of the anechoic model by alternating least squares on the residual (docs/algorithms.md section
// 2; close to FADA, Chiovetto, d'Avella & Giese): (i) signed weights given sources and delays,
// (ii) delays by circular cross-correlation, (iii) source spectra by linear least squares per
// harmonic. All in the Fourier domain (spectral_problem.h), where fractional delays are exact
// for band-limited sources and the residual equals the time-domain SSE of all trials.
// Every step is checked: if it would increase the SSE it is rejected and the old values kept,
// so the recorded SSE history never increases. An extrapolation step along the last
// iteration's change speeds up the slow "swamps" of ALS; delay re-placement steps escape
// local minima of single DOFs.
#include <cstdint>
#include <vector>

#include "demixing/spectral_problem.h"

namespace crowdsynth::learn {

// Signed weights of every stacked row given sources and delays: a real n x n least-squares
// problem per row (one factorisation per DOF, shared by its groups). Unchecked; rank-deficient
// systems get the minimum-norm solution.
void solve_weights(const SpectralProblem& p, SpectralState& x);

// Delays given sources, one (source, DOF) at a time, with all weights of the DOF re-fitted: the
// delay of source j in DOF i maximises the variance it adds to the other sources' fit, a ratio
// of circular cross-correlations (of the data projected off the other sources, and of the other
// sources, with source j), evaluated on a grid by one FFT per correlation row and refined by
// Newton steps (delay_search.h: best_delay); the old delay is kept unless strictly worse.
// Unchecked here (no update can increase the SSE in exact arithmetic; refine() checks).
void solve_delays(const SpectralProblem& p, SpectralState& x, int threads = 1);

// Escape from local minima of single DOFs (sources right, a DOF's delays jointly wrong, so no
// single delay can improve): for every DOF whose relative residual is at least factor x the
// median DOF's (the worst max_dofs of them; 0: all), the delays are re-placed from scratch
// (delay_search.h: reseat_dof, exhaustive or from the best peaks) and kept only if the DOF's
// error drops. Unchecked.
void reseat_delays(const SpectralProblem& p, SpectralState& x, double factor, bool exhaustive,
                   int max_dofs, int threads = 1);

// Per-DOF delay multistart: for every DOF, `starts` delay vectors drawn uniformly over the cycle
// (stream (seed, DOF index) of seeded_random.h), each polished by coordinate passes
// (delay_search.h: polish_delays); the best replaces the DOF's delays and weights if it lowers
// the DOF's residual. Unlike reseat_delays it tries every DOF, not only outliers: a DOF whose
// delays are all off by a similar amount fits no worse than the median. Unchecked (with the
// sources fixed no DOF's residual increases, so the SSE does not).
void multistart_delays(const SpectralProblem& p, SpectralState& x, int starts, std::uint64_t seed,
                       int threads = 1);

// Source spectra given weights and delays: an n x n complex least-squares problem per harmonic
// (X_r(k) = sum_j w_rj exp(-i 2 pi k tau_ij / T) S_j(k) is linear in S_j(k)). Unchecked.
void solve_sources(const SpectralProblem& p, SpectralState& x);

struct AlsSettings {
  int max_iterations = 500;
  // Stop when one iteration lowers the SSE by less than tolerance x SST (a VAF change).
  double tolerance = 1e-9;
  bool update_weights = true;
  bool update_delays = true;
  bool update_sources = true;
  // When an iteration stalls, run reseat_delays (the worse half of the DOFs, then an exhaustive
  // one for the worst outliers) and continue if it helped.
  bool reseat_when_stalled = true;
  // Before each iteration, try extrapolating along the previous iteration's change (kept only
  // if it lowers the SSE; appends to the history).
  bool extrapolate = true;
  // Also run reseat_delays after every reseat_every-th iteration (0: never).
  int reseat_every = 0;
  // Threads for the per-DOF delay searches (parallel_for.h; 0: all cores). The result does not
  // depend on it.
  int threads = 1;
};

struct AlsReport {
  // SSE (time domain, all trials, squared DOF units) before the first step and after every step
  // (3 per iteration when all are enabled); non-increasing.
  std::vector<double> sse_history;
  int iterations = 0;
  int rejected_steps = 0;
  int reseats = 0;  // reseat_delays steps run (each also appends to sse_history)
  bool converged = false;
  double sse() const { return sse_history.empty() ? 0.0 : sse_history.back(); }
};

// Runs up to settings.max_iterations iterations (weights, delays, sources in that order, each
// if enabled; reseat_delays when stalled) on x in place, appending to report (so a refinement
// can be continued).
void refine(const SpectralProblem& p, SpectralState& x, const AlsSettings& settings,
            AlsReport& report);

}  // namespace crowdsynth::learn
