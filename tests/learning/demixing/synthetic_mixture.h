#pragma once
// Synthetic anechoic mixtures with known ground truth, and the matching of learned sources to
// true ones up to order, sign and circular shift. Shared by the learning tests (header only:
// tests/CMakeLists.txt builds one executable per *_test.cpp).
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <vector>

#include "demixing/mixture_model.h"
#include "demixing/seeded_random.h"
#include "demixing/spectrum.h"
#include "data/trial_set.h"

namespace crowdsynth::learn::test {

struct SyntheticSpec {
  int dofs = 20;
  int groups = 1;
  int trials_per_group = 1;
  int samples = 64;
  int sources = 3;
  int harmonics = 4;   // each source: harmonics 1..harmonics, amplitudes ~ 1/k
  double noise = 0.0;  // std of white noise added to every sample of every trial
  bool integer_delays = false;
  bool zero_delays = false;
  double decay = 1.0;  // amplitude of harmonic k ~ U(0.3, 1.3) / k^decay
  std::uint64_t seed = 1;
};

struct Synthetic {
  TrialSet trials;
  MixtureModel truth;  // unit-RMS sources, delays in [0, T)
};

inline Synthetic make_synthetic(const SyntheticSpec& spec) {
  SeededRandom rng(spec.seed, 12345);
  const int t_len = spec.samples;
  Synthetic out;
  MixtureModel& m = out.truth;
  m.samples = t_len;
  m.sources.resize(spec.sources, t_len);
  for (int j = 0; j < spec.sources; ++j) {
    std::vector<double> amp(static_cast<std::size_t>(spec.harmonics));
    std::vector<double> ph(static_cast<std::size_t>(spec.harmonics));
    for (int k = 0; k < spec.harmonics; ++k) {
      amp[static_cast<std::size_t>(k)] = (0.3 + rng.uniform()) / std::pow(k + 1, spec.decay);
      ph[static_cast<std::size_t>(k)] = 2.0 * std::numbers::pi * rng.uniform();
    }
    for (int t = 0; t < t_len; ++t) {
      double v = 0.0;
      for (int k = 0; k < spec.harmonics; ++k) {
        v += amp[static_cast<std::size_t>(k)] *
             std::cos(2.0 * std::numbers::pi * (k + 1) * t / t_len +
                      ph[static_cast<std::size_t>(k)]);
      }
      m.sources(j, t) = v;
    }
    m.sources.row(j) /= std::sqrt(m.sources.row(j).squaredNorm() / t_len);
  }
  m.delays.resize(spec.dofs, spec.sources);
  for (int i = 0; i < spec.dofs; ++i) {
    for (int j = 0; j < spec.sources; ++j) {
      double d = t_len * rng.uniform();
      if (spec.integer_delays) d = std::floor(d);
      m.delays(i, j) = spec.zero_delays ? 0.0 : d;
    }
  }
  m.weights.resize(static_cast<std::size_t>(spec.groups));
  m.means.resize(spec.dofs, spec.groups);
  for (int g = 0; g < spec.groups; ++g) {
    Eigen::MatrixXd w(spec.dofs, spec.sources);
    for (int i = 0; i < spec.dofs; ++i) {
      for (int j = 0; j < spec.sources; ++j) {
        w(i, j) = (rng.uniform() < 0.5 ? -1.0 : 1.0) * (0.5 + rng.uniform());
      }
      m.means(i, g) = 2.0 * rng.uniform() - 1.0;
    }
    m.weights[static_cast<std::size_t>(g)] = w;
  }
  for (int g = 0; g < spec.groups; ++g) {
    const Eigen::MatrixXd clean = reconstruct(m, g);
    for (int r = 0; r < spec.trials_per_group; ++r) {
      Eigen::MatrixXd x = clean;
      if (spec.noise > 0.0) {
        for (Eigen::Index a = 0; a < x.rows(); ++a)
          for (Eigen::Index b = 0; b < x.cols(); ++b) x(a, b) += spec.noise * rng.normal();
      }
      out.trials.push_back(Trial{x, g});
    }
  }
  return out;
}

// Best circular match of two rows: est(t) ~ sign * truth(t - shift), by normalised correlation
// over shifts on a 1/20-sample grid (Fourier interpolation).
struct RowMatch {
  double correlation = 0.0;  // |corr| at the best shift
  double sign = 1.0;
  double shift = 0.0;  // samples
};

inline RowMatch match_rows(const Eigen::RowVectorXd& est, const Eigen::RowVectorXd& truth) {
  const int t_len = static_cast<int>(est.size());
  Eigen::MatrixXd both(2, t_len);
  both.row(0) = est.array() - est.mean();
  both.row(1) = truth.array() - truth.mean();
  const Eigen::MatrixXcd spec = row_spectra(both);
  const double norm = both.row(0).norm() * both.row(1).norm();
  RowMatch best;
  const int steps = 20 * t_len;
  for (int m = 0; m < steps; ++m) {
    const double c = static_cast<double>(m) / 20.0;
    // sum_t est(t) truth(t - c) = (1/T) sum_k E(k) conj(B(k) e^{-i w c}), all k.
    double acc = 0.0;
    for (Eigen::Index k = 1; k < spec.cols(); ++k) {
      const double factor = (2 * k == t_len) ? 1.0 : 2.0;
      const std::complex<double> shifted =
          spec(1, k) * std::polar(1.0, -2.0 * std::numbers::pi * k * c / t_len);
      acc += factor * (spec(0, k) * std::conj(shifted)).real();
    }
    const double corr = acc / t_len / norm;
    if (std::abs(corr) > best.correlation) {
      best.correlation = std::abs(corr);
      best.sign = corr < 0.0 ? -1.0 : 1.0;
      best.shift = c;
    }
  }
  return best;
}

// Matching of estimated to true sources maximising the summed |correlation| (all permutations:
// fine for the n <= 5 of the tests). match[j] = the true source of estimated source j.
struct SourceMatch {
  std::vector<int> truth_of;
  std::vector<RowMatch> rows;
  double min_correlation = 1.0;
};

inline SourceMatch match_sources(const Eigen::MatrixXd& est, const Eigen::MatrixXd& truth) {
  const int n = static_cast<int>(est.rows());
  std::vector<std::vector<RowMatch>> table(static_cast<std::size_t>(n));
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      table[static_cast<std::size_t>(a)].push_back(match_rows(est.row(a), truth.row(b)));
  std::vector<int> perm(static_cast<std::size_t>(n));
  std::iota(perm.begin(), perm.end(), 0);
  SourceMatch best;
  double best_sum = -1.0;
  do {
    double s = 0.0;
    for (int a = 0; a < n; ++a)
      s += table[static_cast<std::size_t>(a)]
                [static_cast<std::size_t>(perm[static_cast<std::size_t>(a)])]
                    .correlation;
    if (s > best_sum) {
      best_sum = s;
      best.truth_of = perm;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  best.rows.clear();
  best.min_correlation = 1.0;
  for (int a = 0; a < n; ++a) {
    const RowMatch& r = table[static_cast<std::size_t>(a)]
                             [static_cast<std::size_t>(best.truth_of[static_cast<std::size_t>(a)])];
    best.rows.push_back(r);
    best.min_correlation = std::min(best.min_correlation, r.correlation);
  }
  return best;
}

inline double wrap(double tau, int samples) {
  double r = std::fmod(tau, static_cast<double>(samples));
  if (r > 0.5 * samples) r -= samples;
  if (r <= -0.5 * samples) r += samples;
  return r;
}

// Largest delay error (samples) over DOFs and sources after matching and removing each
// source's global shift (the circular mean of the errors). Only DOFs whose true weight in
// group 0 is at least min_weight count (a delay of a near-zero weight is not identifiable).
inline double max_delay_error(const MixtureModel& est, const MixtureModel& truth,
                              const SourceMatch& match, double min_weight = 0.0) {
  const int t_len = est.samples;
  double worst = 0.0;
  for (int j = 0; j < est.source_count(); ++j) {
    const int l = match.truth_of[static_cast<std::size_t>(j)];
    // est s_j(t) ~ sign s_l(t - c)  =>  tau_true = tau_est + c.
    std::vector<double> err;
    std::complex<double> z(0.0, 0.0);
    for (int i = 0; i < est.dof_count(); ++i) {
      if (std::abs(truth.weights[0](i, l)) < min_weight) continue;
      const double e = wrap(
          est.delays(i, j) + match.rows[static_cast<std::size_t>(j)].shift - truth.delays(i, l),
          t_len);
      err.push_back(e);
      z += std::polar(1.0, 2.0 * std::numbers::pi * e / t_len);
    }
    const double mean = std::arg(z) * t_len / (2.0 * std::numbers::pi);
    for (double e : err) worst = std::max(worst, std::abs(wrap(e - mean, t_len)));
  }
  return worst;
}

}  // namespace crowdsynth::learn::test
