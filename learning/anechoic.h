#pragma once
// Anechoic demixing after Omlor & Giese (NIPS 2006; JMLR 12:1111-1148, 2011), ALGORITHMS.md 2:
//     x^g_i(t) = m^g_i + sum_j w^g_ij s_j(t - tau_ij)
// sources s_j and delays tau_ij shared by all trials and groups, weights W^g and mean m^g per
// group (trial_set.h), circular delays in samples (spectrum.h: tau > 0 delays the source),
// sources band-limited to harmonics 1..K.
// Pipeline: per restart, a start from the Wigner-Ville marginals (anechoic_marginals.h, eq. 1-2
// on the harmonics holding energy_fraction of the energy), plus one start from PCA with zero
// delays (so the result is never worse than the instantaneous model); each start is refined by
// alternating least squares (anechoic_als.h) for screen_iterations, the best one to convergence.
// The result is normalised: unit-RMS sources, delays with (weighted circular) mean zero per
// source, wrapped into (-T/2, T/2], the largest weight of each source positive, sources ordered
// by the variance they carry.
#include <cstdint>
#include <vector>

#include "mixture_model.h"
#include "nmf.h"
#include "trial_set.h"

namespace crowdsynth::learn {

struct AnechoicOptions {
  int sources = 3;
  // Starts from the marginals, NMF seeded with (seed, 0), (seed, 1), ...: 4 was enough to find
  // the planted solution in every synthetic test (tests/learning/anechoic_test.cpp).
  int restarts = 4;
  // One more start from PCA with all delays zero.
  bool pca_start = true;
  // One more start adding sources one at a time (anechoic_starts.h), with this many joint ALS
  // iterations after each addition.
  bool stagewise_start = true;
  int stagewise_iterations = 20;
  std::uint64_t seed = 1;
  // Harmonics for eq. (1)-(2): those holding this fraction of the energy (ALGORITHMS.md 2a).
  double energy_fraction = 0.995;
  // Band limit of the sources (largest harmonic); 0: every harmonic below Nyquist, the same band
  // PCA and FastICA can use, so VAFs are comparable.
  int max_harmonic = 0;
  // Rounds of eq. (1)-(2) with cross-term correction (anechoic_marginals.h).
  int marginal_rounds = 3;
  // ALS iterations of every start before the best is chosen, and in total for the best.
  int screen_iterations = 30;
  int max_iterations = 400;
  // ALS stops when an iteration raises the VAF by less than this (1e-6: further iterations
  // change sources by < 1e-3 correlation on our synthetic mixtures, and real data are noisier).
  double tolerance = 1e-6;
  // Re-place every DOF's delays from scratch (anechoic_als.h: reseat_delays) after every
  // reseat_every-th ALS iteration, and whenever the ALS stalls.
  int reseat_every = 5;
  NmfOptions nmf;
};

struct AnechoicFit {
  MixtureModel model;
  double training_vaf = 0.0;  // pooled VAF on the training trials (vaf.h)
  // VAF of each start before and after screening, in the order: stagewise (if enabled), the
  // marginal starts 0..restarts-1, PCA (if enabled).
  std::vector<double> start_vaf;
  std::vector<double> screened_vaf;
  std::vector<std::vector<double>> marginal_round_vaf;  // per marginal start, per round
  int best_start = 0;
  // The best start's ALS SSE history (anechoic_als.h), screening included: non-increasing.
  std::vector<double> sse_history;
  int iterations = 0;
  int rejected_steps = 0;
  bool converged = false;
  int marginal_harmonics = 0;  // K0 of eq. (1)-(2)
  int harmonics = 0;           // K, the band of the sources
};

// Fits the model. Throws std::invalid_argument for an invalid trial set (trial_set.h), or
// unless 1 <= sources <= DOF x groups, restarts >= 0 with at least one start,
// 0 < energy_fraction <= 1, 0 <= max_harmonic (values above floor((T-1)/2) are clamped).
// Deterministic: the same data, options and seed give a bitwise identical result.
AnechoicFit fit_anechoic(const TrialSet& trials, const AnechoicOptions& options = {});

}  // namespace crowdsynth::learn
