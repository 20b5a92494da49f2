// FastICA baseline (learning/fastica.h): temporal ICA, time samples as observations.
#include "demixing/fastica.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "demixing/pca.h"
#include "demixing/seeded_random.h"

namespace crowdsynth::learn {
namespace {

// Three independent non-Gaussian sources over T samples (uniform, Laplacian, a sub-Gaussian
// sinusoid of incommensurate frequency), mixed instantaneously into 8 rows.
struct Mixture {
  Eigen::MatrixXd sources;
  TrialSet trials;
};

Mixture mixture(int samples) {
  SeededRandom rng(42, 0);
  Mixture m;
  m.sources.resize(3, samples);
  for (int t = 0; t < samples; ++t) {
    m.sources(0, t) = 2.0 * rng.uniform() - 1.0;
    const double u = rng.uniform() - 0.5;
    m.sources(1, t) = (u < 0 ? 1.0 : -1.0) * std::log(1.0 - 2.0 * std::abs(u) + 1e-300);
    m.sources(2, t) = std::sin(2.0 * std::numbers::pi * 0.0137 * t + 0.4);
  }
  Eigen::MatrixXd a(8, 3);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 3; ++j) a(i, j) = rng.normal();
  Eigen::MatrixXd x = a * m.sources;
  for (int i = 0; i < 8; ++i) x.row(i).array() += i;  // row means must not matter
  m.trials = single_trial(x);
  return m;
}

double abs_corr(const Eigen::RowVectorXd& a, const Eigen::RowVectorXd& b) {
  const Eigen::RowVectorXd ac = a.array() - a.mean(), bc = b.array() - b.mean();
  return std::abs(ac.dot(bc)) / (ac.norm() * bc.norm());
}

TEST(FastIca, RecoversIndependentSources) {
  const Mixture m = mixture(2000);
  const FastIcaFit fit = fit_fastica(m.trials, 3);
  EXPECT_TRUE(fit.converged);
  std::vector<int> perm{0, 1, 2};
  double best = 0.0;
  do {
    double worst = 1.0;
    for (int j = 0; j < 3; ++j) {
      worst = std::min(worst, abs_corr(fit.model.sources.row(j),
                                       m.sources.row(perm[static_cast<std::size_t>(j)])));
    }
    best = std::max(best, worst);
  } while (std::next_permutation(perm.begin(), perm.end()));
  EXPECT_GE(best, 0.95);
  EXPECT_NEAR(model_vaf(fit.model, m.trials), 1.0, 1e-9);
}

TEST(FastIca, SpansThePcaSubspace) {
  const Mixture m = mixture(500);
  Eigen::MatrixXd x = m.trials[0].x;
  SeededRandom rng(7, 0);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] += 0.3 * rng.normal();
  const TrialSet noisy = single_trial(x);
  for (int n = 1; n <= 4; ++n) {
    EXPECT_NEAR(model_vaf(fit_fastica(noisy, n).model, noisy), pca_training_vaf(noisy, n).back(),
                1e-9)
        << n;
  }
}

TEST(FastIca, UnitRmsSourcesAndDeterministic) {
  const Mixture m = mixture(400);
  FastIcaOptions o;
  o.seed = 9;
  const FastIcaFit a = fit_fastica(m.trials, 3, o), b = fit_fastica(m.trials, 3, o);
  EXPECT_TRUE(a.model.sources == b.model.sources);
  EXPECT_TRUE(a.model.weights[0] == b.model.weights[0]);
  const Eigen::VectorXd rms = (a.model.sources.rowwise().squaredNorm() / 400.0).cwiseSqrt();
  EXPECT_LT((rms.array() - 1.0).abs().maxCoeff(), 1e-10);
}

TEST(FastIca, MoreSourcesThanRankThrow) {
  const Mixture m = mixture(200);  // rank 3
  EXPECT_THROW(fit_fastica(m.trials, 4), std::invalid_argument);
  EXPECT_THROW(fit_fastica(m.trials, 0), std::invalid_argument);
}

}  // namespace
}  // namespace crowdsynth::learn
