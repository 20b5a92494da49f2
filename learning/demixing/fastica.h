#pragma once
// FastICA (Hyvarinen 1999, "Fast and robust fixed-point algorithms for independent component
// analysis"), symmetric (parallel) version with the logcosh contrast, g(u) = tanh(u).
//
// Which ICA: temporal ICA. The n sources are time courses s_j(t) that are statistically
// independent over time: each of the T samples of a cycle is one observation of the source
// vector s(t), the DOF rows (stacked over groups, trial_set.h) are the mixtures,
//     x^g(t) = m^g + W^g s(t).
// (Spatial ICA would instead make the weight vectors over DOFs independent.) The data are
// whitened by PCA to n dimensions (pca.h: the same weighted SVD), so the model spans the same
// subspace as PCA with n components: the same VAF, rotated to maximally non-Gaussian sources.
// Refitting weights on held-out data with the sources frozen: refit_weights (refit.h).
#include <cstdint>

#include "demixing/mixture_model.h"
#include "data/trial_set.h"

namespace crowdsynth::learn {

struct FastIcaOptions {
  // Fixed-point iterations: five times scikit-learn's default (200); rarely reached.
  int max_iterations = 1000;
  // Stop when max_j |1 - |<w_j new, w_j old>|| < tolerance (scikit-learn uses 1e-4; we want
  // converged, reproducible sources and the cost is negligible at T ~ 100).
  double tolerance = 1e-10;
  // Seed of the random orthogonal start (seeded_random.h).
  std::uint64_t seed = 1;
};

struct FastIcaFit {
  MixtureModel model;  // sources zero-mean, unit RMS; zero delays; canonicalize_sources applied
  int iterations = 0;
  bool converged = false;
};

// Fits n independent sources. Throws std::invalid_argument unless 1 <= n <= the rank of the
// centred stacked data (numerically: singular values above 1e-12 x the largest), or when the
// trial set is invalid (trial_set.h). Deterministic for a given seed.
FastIcaFit fit_fastica(const TrialSet& trials, int n, const FastIcaOptions& options = {});

}  // namespace crowdsynth::learn
