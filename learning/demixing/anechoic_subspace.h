#pragma once
// Subspace start of the anechoic search, for data with at least as many groups as sources.
// Internal to the learner (anechoic.cpp); public for tests.
//
// For DOF i the groups x K matrix of its spectra is Y_i = W_i B_i, row j of B_i the delayed
// source spectrum exp(-i 2 pi k tau_ij / T) S_j(k) (spectral_problem.h). When W_i has rank n
// (groups >= n) every delayed source lies in the span of Y_i's rows, so each source can be
// searched alone: S maximising
//     J(S) = sum_i e_i max_tau |P_i D(tau) S|^2 / (|S|^2 sum_i e_i),
// P_i the projection onto the span of Y_i's n leading (conjugated) right singular vectors, e_i
// the DOF's energy, D(tau) = diag(exp(-i 2 pi k tau / T)); J = 1 exactly at a true source of
// noise-free data. The search alternates the per-DOF delays (|P_i D(tau) S|^2 is a
// trigonometric polynomial of degree K - 1 in tau: maximised on a grid, then Newton steps) and
// S (the leading eigenvector of sum_i e_i D(tau_i)^H P_i D(tau_i)), from random starts, on the
// whitened problem (spectral_problem.h: whitening with exponent 1).
#include <cstdint>
#include <vector>

#include "demixing/spectral_problem.h"

namespace crowdsynth::learn {

struct SubspaceStart {
  SpectralState state;        // the start: sources, their delays, least-squares weights
  std::vector<double> score;  // J of each chosen source, in the order of state's sources
};

// The `sources` best distinct maxima of J (two maxima are the same source when their spectra
// correlate >= 0.99 at the best shift) of `starts` random starts (stream (seed, c) of
// seeded_random.h for start c), each source's global phase set from the least-squares complex
// weights (the model's weights are real, J does not see the phase), weights then fitted by
// least squares. With fewer distinct maxima than sources the best remaining ones fill up.
// With give_up_below > 0 the search stops after 8 starts if none scored at least that (the
// spans do not hold the sources; the start is then as good as the scores say). Deterministic.
// Throws std::invalid_argument unless 1 <= sources <= groups and starts >= 1.
SubspaceStart start_subspace(const SpectralProblem& p, int sources, int starts, std::uint64_t seed,
                             double give_up_below = 0.0);

}  // namespace crowdsynth::learn
