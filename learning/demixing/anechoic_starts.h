#pragma once
// Starting points for the anechoic ALS besides the Wigner-Ville marginals
// (anechoic_marginals.h). Internal to the learner (anechoic.cpp); public for tests.
#include "demixing/anechoic_als.h"
#include "demixing/mixture_model.h"
#include "demixing/spectral_problem.h"

namespace crowdsynth::learn {

// The instantaneous model (e.g. PCA, pca.h) as a start: its sources band-limited to the
// problem's harmonics, its weights, its delays (zero for PCA). Throws std::invalid_argument when
// the model's T, DOF count or group count differs from the problem's.
SpectralState start_from_model(const SpectralProblem& p, const MixtureModel& model);

// Stagewise start: sources added one at a time. Source m is fitted to the residual of the first
// m-1 as a one-source anechoic model (started from the residual's best rank-one fit with real
// weights and zero delays; with one source every delay update is an exact global search), then
// all m sources are refined jointly by `joint` ALS settings. Throws std::invalid_argument unless
// 1 <= sources <= problem rows.
SpectralState start_stagewise(const SpectralProblem& p, int sources, const AlsSettings& joint);

// Grow start: a fitted model with one source fewer plus one new source, fitted to its residual as
// in the stagewise start, then all sources refined jointly by `joint`. Throws
// std::invalid_argument when `fewer` does not match the problem or already has as many sources
// as the problem has rows.
SpectralState start_grow(const SpectralProblem& p, const SpectralState& fewer,
                         const AlsSettings& joint);

}  // namespace crowdsynth::learn
