#pragma once
// Refitting a learned model to other trials (held-out cycles, a new style) with its sources
// frozen, for any method (anechoic, PCA, FastICA: the latter two have zero delays).
#include <vector>

#include "demixing/mixture_model.h"
#include "data/trial_set.h"

namespace crowdsynth::learn {

// Weights and means with sources and delays frozen: per DOF and group of `trials`, a linear
// least-squares fit of the group's mean cycle on [1, s_1(t - tau_i1), ..., s_n(t - tau_in)]
// (the optimum over all the group's trials). The result has the groups of `trials`
// (0 .. max group). Throws std::invalid_argument for an invalid trial set or a trial whose
// DOF x T differs from the model's.
MixtureModel refit_weights(const MixtureModel& model, const TrialSet& trials);

struct RefitOptions {
  int max_iterations = 200;  // alternations of weights and delays
  double tolerance = 1e-9;   // stop when an alternation raises the VAF by less
};

struct RefitResult {
  MixtureModel model;
  double vaf = 0.0;  // pooled VAF on `trials`
  // SSE before the first step and after every step; non-increasing (anechoic_als.h).
  std::vector<double> sse_history;
  int iterations = 0;
  bool converged = false;
};

// Weights, means and delays with the sources frozen: the anechoic ALS steps (i) and (ii)
// (anechoic_als.h), delays shared by the groups of `trials`, started from the model's delays.
// The sources are used band-limited to harmonics below Nyquist (an even T's Nyquist bin cannot
// be shifted by a fraction of a sample); the returned model holds them so. Throws as
// refit_weights.
RefitResult refit_weights_and_delays(const MixtureModel& model, const TrialSet& trials,
                                     const RefitOptions& options = {});

}  // namespace crowdsynth::learn
