// Refitting a model to held-out trials with its sources frozen (learning/refit.h).
#include "demixing/refit.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "demixing/anechoic.h"
#include "demixing/fastica.h"
#include "learning/demixing/synthetic_mixture.h"
#include "demixing/pca.h"
#include "demixing/seeded_random.h"
#include "demixing/vaf.h"

namespace crowdsynth::learn {
namespace {

test::SyntheticSpec spec_with_noise() {
  test::SyntheticSpec spec;
  spec.dofs = 30;
  spec.groups = 3;
  spec.trials_per_group = 4;
  spec.samples = 64;
  spec.sources = 3;
  spec.harmonics = 5;
  spec.noise = 0.1;
  spec.seed = 5;
  return spec;
}

// Alternate trials of every group go to training and held-out.
void split(const TrialSet& all, TrialSet& train, TrialSet& held) {
  std::vector<int> seen(16, 0);
  for (const Trial& t : all)
    (seen[static_cast<std::size_t>(t.group)]++ % 2 == 0 ? train : held).push_back(t);
}

TEST(Refit, HeldOutWeightsMatchTraining) {
  const test::Synthetic s = test::make_synthetic(spec_with_noise());
  TrialSet train, held;
  split(s.trials, train, held);
  AnechoicOptions o;
  o.sources = 3;
  const AnechoicFit fit = fit_anechoic(train, o);
  const double training = fit.training_vaf;
  const double held_weights = model_vaf(refit_weights(fit.model, held), held);
  const RefitResult both = refit_weights_and_delays(fit.model, held);
  std::printf("  anechoic: training %.5f, held-out weights %.5f, weights + delays %.5f\n", training,
              held_weights, both.vaf);
  // Same noise level in both halves: the held-out fit is as good up to the noise the training
  // fit absorbed (a few 1e-3 here).
  EXPECT_NEAR(held_weights, training, 0.01);
  EXPECT_GE(both.vaf, held_weights - 1e-9);
  EXPECT_NEAR(model_vaf(both.model, held), both.vaf, 1e-9);
  for (std::size_t i = 1; i < both.sse_history.size(); ++i) {
    EXPECT_LE(both.sse_history[i], both.sse_history[i - 1]);
  }
  // The baselines the same way.
  const MixtureModel pca = fit_pca(train, 3);
  EXPECT_NEAR(model_vaf(refit_weights(pca, held), held), model_vaf(pca, train), 0.02);
  const MixtureModel ica = fit_fastica(train, 3).model;
  EXPECT_NEAR(model_vaf(refit_weights(ica, held), held), model_vaf(ica, train), 0.02);
}

TEST(Refit, DelaysAreRecoveredWithSourcesFrozen) {
  test::SyntheticSpec spec = spec_with_noise();
  spec.noise = 0.0;
  spec.trials_per_group = 1;
  const test::Synthetic s = test::make_synthetic(spec);
  MixtureModel start = s.truth;
  SeededRandom rng(3, 0);
  for (Eigen::Index i = 0; i < start.delays.size(); ++i)
    start.delays.data()[i] += 2.0 * rng.normal();
  for (Eigen::MatrixXd& w : start.weights) w.setZero();
  const double weights_only = model_vaf(refit_weights(start, s.trials), s.trials);
  const RefitResult r = refit_weights_and_delays(start, s.trials);
  EXPECT_LT(weights_only, 0.99);
  EXPECT_GE(r.vaf, 1.0 - 1e-6);
  double worst = 0.0;
  for (int i = 0; i < spec.dofs; ++i)
    for (int j = 0; j < spec.sources; ++j)
      worst = std::max(
          worst, std::abs(test::wrap(r.model.delays(i, j) - s.truth.delays(i, j), spec.samples)));
  EXPECT_LT(worst, 0.01);
}

TEST(Refit, TheTrialsDecideTheGroups) {
  // A model of 3 groups refitted to trials of one new group: one weight matrix.
  const test::Synthetic s = test::make_synthetic(spec_with_noise());
  TrialSet one;
  for (const Trial& t : s.trials)
    if (t.group == 1) one.push_back(Trial{t.x, 0});
  const MixtureModel r = refit_weights(s.truth, one);
  ASSERT_EQ(r.group_count(), 1);
  EXPECT_LT((r.weights[0] - s.truth.weights[1]).cwiseAbs().maxCoeff(), 0.1);
}

TEST(Refit, SizeMismatchThrows) {
  const test::Synthetic s = test::make_synthetic(spec_with_noise());
  const TrialSet wrong{Trial{Eigen::MatrixXd::Zero(29, 64), 0}};
  EXPECT_THROW(refit_weights(s.truth, wrong), std::invalid_argument);
  EXPECT_THROW(refit_weights_and_delays(s.truth, wrong), std::invalid_argument);
  EXPECT_THROW(refit_weights(s.truth, {}), std::invalid_argument);
}

}  // namespace
}  // namespace crowdsynth::learn
