#pragma once
// A planted anechoic mixture of the real learning problem's size and character: 58 DOFs of which
// 32 move, T = 64, 3 or 4 sources with walking-like spectra (most energy in harmonics 1-3, a
// little up to harmonic 8), integer and fractional delays, one style or several sharing sources
// and delays. Ground truth for the global-search tests (header only, like synthetic_mixture.h).
#include <Eigen/Dense>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "data/trial_set.h"
#include "demixing/mixture_model.h"
#include "demixing/seeded_random.h"

namespace crowdsynth::learn::test {

struct PlantedWalkSpec {
  int dofs = 58;
  int moving = 32;   // DOFs 0..moving-1 move; the rest hold a constant posture
  int samples = 64;  // T
  int sources = 3;
  int styles = 1;  // groups, sharing sources and delays
  int trials_per_style = 2;
  std::uint64_t seed = 1;
};

struct PlantedWalk {
  TrialSet trials;
  MixtureModel truth;  // unit-RMS sources, delays in [0, T) (zero for the still DOFs)
};

// Harmonic amplitudes: U(0.5, 1.5) / k for k = 1..3 and a quarter of that for k = 4..8, so
// harmonics 1-4 hold ~99.5% of the energy, as in the default config's gait cycles (its
// energy_fraction 0.995 band is harmonics 1..4). Delays
// are whole samples on even DOFs and fractional on odd ones. Weights are signed with magnitudes
// U(0.2, 1.2); each style scales them by U(0.5, 1.5) per DOF and source.
inline PlantedWalk make_planted_walk(const PlantedWalkSpec& spec) {
  SeededRandom rng(spec.seed, 777);
  const int t_len = spec.samples;
  PlantedWalk out;
  MixtureModel& m = out.truth;
  m.samples = t_len;
  m.sources.resize(spec.sources, t_len);
  constexpr int kHarmonics = 8;
  for (int j = 0; j < spec.sources; ++j) {
    double amp[kHarmonics];
    double phase[kHarmonics];
    for (int k = 0; k < kHarmonics; ++k) {
      amp[k] = (k < 3 ? 1.0 : 0.25) * (0.5 + rng.uniform()) / (k + 1);
      phase[k] = 2.0 * std::numbers::pi * rng.uniform();
    }
    for (int t = 0; t < t_len; ++t) {
      double v = 0.0;
      for (int k = 0; k < kHarmonics; ++k)
        v += amp[k] * std::cos(2.0 * std::numbers::pi * (k + 1) * t / t_len + phase[k]);
      m.sources(j, t) = v;
    }
    m.sources.row(j) /= std::sqrt(m.sources.row(j).squaredNorm() / t_len);
  }
  m.delays = Eigen::MatrixXd::Zero(spec.dofs, spec.sources);
  Eigen::MatrixXd base = Eigen::MatrixXd::Zero(spec.dofs, spec.sources);
  for (int i = 0; i < spec.moving; ++i) {
    for (int j = 0; j < spec.sources; ++j) {
      const double d = t_len * rng.uniform();
      m.delays(i, j) = i % 2 == 0 ? std::floor(d) : d;
      base(i, j) = (rng.uniform() < 0.5 ? -1.0 : 1.0) * (0.2 + rng.uniform());
    }
  }
  m.weights.resize(static_cast<std::size_t>(spec.styles));
  m.means.resize(spec.dofs, spec.styles);
  for (int g = 0; g < spec.styles; ++g) {
    Eigen::MatrixXd w = base;
    for (int i = 0; i < spec.dofs; ++i) {
      if (g > 0)
        for (int j = 0; j < spec.sources; ++j) w(i, j) *= 0.5 + rng.uniform();
      m.means(i, g) = 2.0 * rng.uniform() - 1.0;
    }
    m.weights[static_cast<std::size_t>(g)] = w;
  }
  for (int g = 0; g < spec.styles; ++g) {
    const Eigen::MatrixXd clean = reconstruct(m, g);
    for (int r = 0; r < spec.trials_per_style; ++r) out.trials.push_back(Trial{clean, g});
  }
  return out;
}

}  // namespace crowdsynth::learn::test
