#pragma once
// Anechoic demixing after Omlor & Giese (NIPS 2006; JMLR 12:1111-1148, 2011), docs/algorithms.md section 2:
//     x^g_i(t) = m^g_i + sum_j w^g_ij s_j(t - tau_ij)
// sources s_j and delays tau_ij shared by all trials and groups, weights W^g and mean m^g per
// group (trial_set.h), circular delays in samples (spectrum.h: tau > 0 delays the source),
// sources band-limited to harmonics 1..K.
// Pipeline (docs/learner.md, "Global search"): on a coarse band (the energy band, at least
// coarse_harmonics, with whitening up to the last harmonic above band_floor) whose harmonics are
// weighted alike (whiten), a subspace start (anechoic_subspace.h; with at least as many groups as
// sources, where it fits), a grow start (the best fit with one source fewer plus one), screened
// random starts, stagewise (anechoic_starts.h), Wigner-Ville marginal (anechoic_marginals.h,
// eq. 1-2) and PCA starts, each refined by alternating least squares (anechoic_als.h), until the
// best is confirmed by a second run or max_runs ran; the best is refined unweighted, then on the
// full band, with rounds of per-DOF delay multistarts. The ALS has local minima: on planted walks
// of the real size the planted sources are found in 9 of 10 seeds with one style and 3 sources,
// 10 of 10 with four styles (3 or 4 sources, the latter by the subspace start), none with one
// style and 4 sources (VAF 0.9988-0.9995; tests/learning/demixing/anechoic_planted_test.cpp,
// docs/learner.md).
// The result is normalised: unit-RMS sources, delays with (weighted circular) mean zero per
// source, wrapped into (-T/2, T/2], signs with a positive sum of cubed weights, sources ordered
// by the variance they carry (mixture_model.h: canonicalize_sources).
#include <cstdint>
#include <string>
#include <vector>

#include "demixing/mixture_model.h"
#include "demixing/nmf.h"
#include "data/trial_set.h"

namespace crowdsynth::learn {

struct AnechoicOptions {
  int sources = 3;
  // Starts: one stagewise (anechoic_starts.h), `restarts` from the Wigner-Ville marginals with
  // NMF seeded by (seed, 0), (seed, 1), ..., one from PCA with all delays zero, run in the order
  // stagewise, marginal 0, marginal 1, PCA, marginal 2, ... Each is refined to convergence; the
  // runs stop once two agree on the best VAF (see agreement) or after max_runs runs. If the
  // result fits worse than PCA, the PCA start is refined too (so it never is, up to PCA's Nyquist
  // bin). Single runs found the planted solution of our harder synthetic problems (30 DOFs x 3
  // groups) in 37-70% of the cases, depending on the start; 4 runs missed it in 1 of 10.
  bool pca_start = true;
  bool stagewise_start = true;
  int restarts = 4;
  std::uint64_t seed = 1;
  // Stop starting new runs when two runs' VAFs are within this of the best: distinct local
  // minima of the synthetic tests differed by > 1e-3; on the real data (default config) all runs
  // ended within ~1e-4 of each other, where more runs are wasted time.
  double agreement = 1e-4;
  // Joint ALS iterations after each source the stagewise start adds.
  int stagewise_iterations = 20;
  // Harmonics for eq. (1)-(2): those holding this fraction of the energy (docs/algorithms.md section 2).
  double energy_fraction = 0.995;
  // Band limit of the sources (largest harmonic); 0: every harmonic below Nyquist, the same band
  // PCA and FastICA can use, so VAFs are comparable.
  int max_harmonic = 0;
  // Rounds of eq. (1)-(2) with cross-term correction (anechoic_marginals.h).
  int marginal_rounds = 3;
  // ALS iterations per start (on the coarse band, see fine_iterations), at most max_runs starts
  // run.
  int max_iterations = 300;
  int max_runs = 4;
  // The starts are refined on the coarse band (harmonics 1..max(energy band, coarse_harmonics)),
  // which is several times cheaper per iteration; the best is then refined for at most
  // fine_iterations ALS iterations on the full band (1..max_harmonic), without delay reseats.
  // Below 6 harmonics the coarse band's delays of walking-like sources fall into a wrong basin
  // (docs/learner.md, "Global search").
  int coarse_harmonics = 6;
  // Whitening of the coarse search: harmonic k's error weighted by (E_1 / E_k)^whiten (E_k its
  // energy in the data; 0: unweighted). Harmonics 1-3 of a walk fix a DOF's weights and delays
  // almost alone, so unweighted starts fit them and settle for any sources that do; the weak
  // harmonics tell the true ones apart (docs/learner.md, "Global search").
  double whiten = 1.0;
  // With whitening the coarse band reaches the last harmonic holding >= band_floor of harmonic
  // 1's energy, at most max_coarse_harmonics (the weights are capped at 1e3).
  double band_floor = 1e-4;
  int max_coarse_harmonics = 16;
  int fine_iterations = 100;
  // Subspace start (anechoic_subspace.h): where the data have at least as many groups as sources
  // and the other runs ended without confirmation, one more run from it: each source alone as a
  // maximum of its fit to every DOF's span of group spectra, from subspace_starts random starts
  // (0: off), if its sources fit those spans (mean score >= 0.99; the default data score
  // 0.83-0.87, so their model does not change). On the planted 4-source walks of four styles the
  // ALS starts end in distinct local minima (1 of 10 planted) and this start finds every true
  // source (10 of 10; docs/learner.md, "Planted solutions").
  int subspace_starts = 64;
  // Grow start: the best fit with sources - 1 (searched first, recursively) plus one source fitted
  // to its residual, run before the other starts.
  bool grow_start = true;
  // Screened random starts: random_starts random states, each refined by screen_iterations ALS
  // iterations; the best screened_keep of them run as starts (after the grow start).
  int random_starts = 12;
  int screened_keep = 2;
  int screen_iterations = 15;
  // The best run is confirmed when this many runs (itself included) end within `agreement`.
  int confirmations = 2;
  // Full-band delay re-placement: per round, every DOF's delays from this many random starts
  // (anechoic_als.h: multistart_delays), then ALS; rounds stop when one gains < tolerance.
  int delay_multistarts = 16;
  int multistart_rounds = 3;
  // ALS stops when an iteration raises the VAF by less than this (1e-6: further iterations
  // change sources by < 1e-3 correlation on our synthetic mixtures, and real data are noisier).
  double tolerance = 1e-6;
  // Re-place every outlying DOF's delays from scratch (anechoic_als.h: reseat_delays) after
  // every reseat_every-th ALS iteration (0: only when the ALS stalls).
  int reseat_every = 5;
  // Threads for the per-DOF delay searches (0: all cores); results do not depend on it.
  int threads = 0;
  // Per-group weights of the least-squares fit (data/trial_set.h: group_means): empty, every
  // trial counts once; else one finite factor > 0 per group by which each of its trials counts,
  // as if repeated that many times (pipeline/learn_config.h: "style_balance"). The groups' means
  // and their weights' least-squares fits given the sources and delays are unchanged by it; the
  // shared sources and delays fit the groups in proportion to count x factor. training_vaf is
  // then the weighted pooled VAF.
  std::vector<double> group_weight;
  NmfOptions nmf;
};

struct AnechoicFit {
  MixtureModel model;
  double training_vaf = 0.0;  // pooled VAF on the training trials (vaf.h), group_weight'ed
  // Per start run, in order: its kind ("subspace", "grow", "random", "stagewise", "marginal",
  // "pca"), VAF before the ALS and after it.
  std::vector<std::string> start_kind;
  std::vector<double> start_vaf;
  std::vector<double> final_vaf;
  std::vector<std::vector<double>> marginal_round_vaf;  // per marginal start run, per round
  int best_start = 0;                                   // index into the runs above
  // VAF of the best run on the coarse band (energy above the band counts as error).
  double coarse_vaf = 0.0;
  // The final ALS SSE history (anechoic_als.h; the full-band refinement when the band is wider
  // than the coarse one, else the best run's): non-increasing.
  std::vector<double> sse_history;
  int iterations = 0;
  int rejected_steps = 0;
  bool converged = false;
  int marginal_harmonics = 0;  // K0 of eq. (1)-(2)
  int coarse_harmonics = 0;    // Kc, the band of the starts
  int multistart_rounds_run = 0;
  int harmonics = 0;           // K, the band of the sources
};

// Fits the model. Throws std::invalid_argument for an invalid trial set (trial_set.h) or
// group_weight (trial_set.h: group_means), or
// unless 1 <= sources <= DOF x groups, restarts >= 0 with at least one start,
// 0 < energy_fraction <= 1, 0 <= max_harmonic (values above floor((T-1)/2) are clamped).
// Deterministic: the same data, options and seed give a bitwise identical result, whatever the
// number of threads.
AnechoicFit fit_anechoic(const TrialSet& trials, const AnechoicOptions& options = {});

}  // namespace crowdsynth::learn
