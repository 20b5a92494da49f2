// PCA baseline (learning/pca.h) and the frozen-component weight refit (learning/refit.h).
#include "demixing/pca.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "learning/demixing/synthetic_mixture.h"
#include "demixing/refit.h"
#include "demixing/vaf.h"

namespace crowdsynth::learn {
namespace {

test::Synthetic data(int groups, int trials_per_group, double noise) {
  test::SyntheticSpec spec;
  spec.dofs = 10;
  spec.groups = groups;
  spec.trials_per_group = trials_per_group;
  spec.samples = 32;
  spec.sources = 3;
  spec.noise = noise;
  spec.seed = 3;
  return test::make_synthetic(spec);
}

TEST(Pca, FullRankIsExact) {
  // One trial per group: rank <= min(rows, T - 1) = 20 for 2 groups x 10 DOFs, T = 32.
  const test::Synthetic s = data(2, 1, 0.2);
  const MixtureModel m = fit_pca(s.trials, 20);
  EXPECT_NEAR(model_vaf(m, s.trials), 1.0, 1e-9);
  EXPECT_NEAR(pca_training_vaf(s.trials, 20).back(), 1.0, 1e-9);
}

TEST(Pca, VafIsMonotoneAndMatchesTheModels) {
  const test::Synthetic s = data(2, 3, 0.1);
  const std::vector<double> curve = pca_training_vaf(s.trials, 8);
  for (std::size_t n = 1; n < curve.size(); ++n) EXPECT_GE(curve[n], curve[n - 1] - 1e-12);
  for (int n = 1; n <= 8; ++n) {
    EXPECT_NEAR(model_vaf(fit_pca(s.trials, n), s.trials), curve[static_cast<std::size_t>(n - 1)],
                1e-9)
        << n;
  }
}

TEST(Pca, ComponentsAreUnitRmsOrthogonalAndCanonical) {
  const test::Synthetic s = data(2, 3, 0.1);
  const MixtureModel m = fit_pca(s.trials, 4);
  const int t = m.samples;
  const Eigen::MatrixXd gram = m.sources * m.sources.transpose() / t;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(4, 4)).norm(), 1e-10);
  EXPECT_LT(m.sources.rowwise().mean().cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(m.delays.cwiseAbs().maxCoeff(), 0.0);
  for (int j = 0; j < 4; ++j) {
    double cubes = 0.0;
    for (const Eigen::MatrixXd& w : m.weights) cubes += w.col(j).array().cube().sum();
    EXPECT_GT(cubes, 0.0) << "sum of cubed weights of component " << j << " must be positive";
  }
}

TEST(Pca, RefitWithFrozenComponentsReproducesTraining) {
  const test::Synthetic s = data(2, 3, 0.1);
  const MixtureModel m = fit_pca(s.trials, 3);
  const MixtureModel r = refit_weights(m, s.trials);
  EXPECT_NEAR(model_vaf(r, s.trials), model_vaf(m, s.trials), 1e-10);
  for (std::size_t g = 0; g < m.weights.size(); ++g) {
    EXPECT_LT((r.weights[g] - m.weights[g]).norm(), 1e-9 * m.weights[g].norm());
  }
}

TEST(Pca, BadComponentCountsThrow) {
  const test::Synthetic s = data(1, 1, 0.1);
  EXPECT_THROW(fit_pca(s.trials, 0), std::invalid_argument);
  EXPECT_THROW(fit_pca(s.trials, 11), std::invalid_argument);  // > rows (10)
  EXPECT_NO_THROW(fit_pca(s.trials, 10));
}

}  // namespace
}  // namespace crowdsynth::learn
