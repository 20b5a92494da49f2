// Anechoic demixing (learning/anechoic.h and its parts): ground-truth recovery on synthetic
// mixtures, the sign convention of the delays, the properties every fit must have (monotone
// residual, determinism, invariance to the DOF order, never worse than the instantaneous model),
// and the output normalisation.
#include "demixing/anechoic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "demixing/anechoic_marginals.h"
#include "demixing/fastica.h"
#include "learning/demixing/synthetic_mixture.h"
#include "demixing/pca.h"
#include "demixing/spectral_problem.h"
#include "demixing/vaf.h"

namespace crowdsynth::learn {
namespace {

// The base synthetic problem: 30 DOFs x 3 groups (styles), T = 64, 3 sources of 5 harmonics
// (amplitudes ~ 1/k), weights |w| in [0.5, 1.5], delays uniform over the whole cycle.
test::SyntheticSpec base_spec() {
  test::SyntheticSpec spec;
  spec.dofs = 30;
  spec.groups = 3;
  spec.samples = 64;
  spec.sources = 3;
  spec.harmonics = 5;
  spec.seed = 1;
  return spec;
}

struct Recovery {
  AnechoicFit fit;
  test::SourceMatch match;
  double delay_error = 0.0;
};

Recovery recover(const test::Synthetic& s, AnechoicOptions o = {}) {
  o.sources = s.truth.source_count();
  Recovery r;
  r.fit = fit_anechoic(s.trials, o);
  r.match = test::match_sources(r.fit.model.sources, s.truth.sources);
  r.delay_error = test::max_delay_error(r.fit.model, s.truth, r.match);
  return r;
}

void expect_recovered(const Recovery& r, double min_vaf) {
  EXPECT_GE(r.match.min_correlation, 0.98);
  EXPECT_LE(r.delay_error, 1.0);
  EXPECT_GE(r.fit.training_vaf, min_vaf);
}

TEST(AnechoicDelays, SignConventionPositiveDelayLags) {
  // DOF 1 is the source delayed by +d samples relative to DOF 0: x_1(t) = s(t - d). The fit must
  // report tau_1 - tau_0 = +d (spectrum.h: a delay multiplies S(k) by exp(-i 2 pi k d / T)).
  for (double d : {5.0, 3.4, -11.75}) {
    test::SyntheticSpec spec;
    spec.dofs = 2;
    spec.sources = 1;
    spec.samples = 48;
    spec.zero_delays = true;
    test::Synthetic s = test::make_synthetic(spec);
    s.truth.delays(1, 0) = d;
    s.truth.weights[0] << 1.0, 0.8;
    s.trials = {Trial{reconstruct(s.truth, 0), 0}};
    AnechoicOptions o;
    o.sources = 1;
    const AnechoicFit fit = fit_anechoic(s.trials, o);
    const double est = fit.model.delays(1, 0) - fit.model.delays(0, 0);
    EXPECT_NEAR(test::wrap(est - d, 48), 0.0, 1e-6) << "d = " << d << ", estimated " << est;
    EXPECT_NEAR(fit.training_vaf, 1.0, 1e-9);
  }
}

TEST(AnechoicMarginals, SingleSourceStartFitsTheMixture) {
  // One source: no cross terms, so eq. (1) and (2) hold exactly and the start alone fits once
  // the measured phase derivatives are unwrapped (this checks the equations and the sign of tau
  // in eq. (2)). The unwrapping can fail for some DOFs: over 10 seeds the start's mean VAF is
  // 0.85 (see kUnwrapRounds); this seed unwraps fully.
  test::SyntheticSpec spec = base_spec();
  spec.sources = 1;
  const test::Synthetic s = test::make_synthetic(spec);
  const GroupMeans gm = group_means(s.trials);
  const SpectralProblem p = spectral_problem(gm, max_harmonic(gm.samples));
  MarginalSettings ms;
  ms.sources = 1;
  ms.harmonics = energy_band(gm, 0.995);
  const MarginalStart start = start_from_marginals(p, ms, 1, 0);
  EXPECT_GE(1.0 - start.sse / p.sst, 0.995);
  EXPECT_GE(1.0 - start.sse_per_round.front() / p.sst, 0.995);
}

TEST(Anechoic, RecoversFractionalDelays) {
  const test::Synthetic s = test::make_synthetic(base_spec());
  const Recovery r = recover(s);
  expect_recovered(r, 0.99);
  std::printf("  training VAF %.6f, best start %d, starts:", r.fit.training_vaf, r.fit.best_start);
  for (std::size_t c = 0; c < r.fit.start_vaf.size(); ++c)
    std::printf(" %s %.4f -> %.6f", r.fit.start_kind[c].c_str(), r.fit.start_vaf[c],
                r.fit.final_vaf[c]);
  std::printf("\n");
}

TEST(Anechoic, RecoversIntegerDelays) {
  test::SyntheticSpec spec = base_spec();
  spec.integer_delays = true;
  spec.seed = 2;
  expect_recovered(recover(test::make_synthetic(spec)), 0.99);
}

TEST(Anechoic, RecoversWithFewSamples) {
  test::SyntheticSpec spec = base_spec();
  spec.samples = 32;
  spec.seed = 2;
  expect_recovered(recover(test::make_synthetic(spec)), 0.99);
}

TEST(Anechoic, RecoversWithNoise) {
  // Noise std 0.1 on every sample of 4 trials per group. Nothing can explain the noise, so the
  // VAF ceiling is 1 - N sigma^2 / SST (N values); allow 1% of SST below it.
  test::SyntheticSpec spec = base_spec();
  spec.noise = 0.1;
  spec.trials_per_group = 4;
  const test::Synthetic s = test::make_synthetic(spec);
  const double n_values = static_cast<double>(s.trials.size()) * spec.dofs * spec.samples;
  const double ceiling = 1.0 - n_values * spec.noise * spec.noise / group_means(s.trials).sst;
  const Recovery r = recover(s);
  expect_recovered(r, ceiling - 0.01);
  EXPECT_LE(r.fit.training_vaf, ceiling + 0.01);
}

TEST(Anechoic, SuccessRateOverSeeds) {
  // The ALS has local minima; with the default starts the planted solution must be found for
  // at least 4 of 5 random problems (measured: 5 of 5 for this configuration).
  int found = 0;
  for (std::uint64_t seed = 11; seed <= 15; ++seed) {
    test::SyntheticSpec spec = base_spec();
    spec.seed = seed;
    const Recovery r = recover(test::make_synthetic(spec));
    const bool ok = r.match.min_correlation >= 0.98 && r.delay_error <= 1.0;
    std::printf("  seed %d: VAF %.6f, min correlation %.4f, delay error %.3f\n",
                static_cast<int>(seed), r.fit.training_vaf, r.match.min_correlation, r.delay_error);
    found += ok ? 1 : 0;
  }
  EXPECT_GE(found, 4);
}

TEST(Anechoic, ResidualHistoryNeverIncreases) {
  test::SyntheticSpec spec = base_spec();
  spec.noise = 0.05;
  const AnechoicFit fit = recover(test::make_synthetic(spec)).fit;
  ASSERT_GT(fit.sse_history.size(), 3u);
  for (std::size_t i = 1; i < fit.sse_history.size(); ++i) {
    EXPECT_LE(fit.sse_history[i], fit.sse_history[i - 1]) << "step " << i;
  }
  EXPECT_NEAR(1.0 - fit.sse_history.back() / group_means(test::make_synthetic(spec).trials).sst,
              fit.training_vaf, 1e-12);
}

TEST(Anechoic, TrainingVafMatchesTheTimeDomainModel) {
  test::SyntheticSpec spec = base_spec();
  spec.noise = 0.05;
  spec.trials_per_group = 2;
  const test::Synthetic s = test::make_synthetic(spec);
  const AnechoicFit fit = recover(s).fit;
  EXPECT_NEAR(model_vaf(fit.model, s.trials), fit.training_vaf, 1e-9);
}

TEST(Anechoic, SameSeedIsBitwiseIdenticalAndThreadCountDoesNotMatter) {
  test::SyntheticSpec spec = base_spec();
  spec.noise = 0.05;
  const test::Synthetic s = test::make_synthetic(spec);
  AnechoicOptions o;
  o.sources = 3;
  o.threads = 1;
  const AnechoicFit a = fit_anechoic(s.trials, o);
  const AnechoicFit b = fit_anechoic(s.trials, o);
  o.threads = 2;
  const AnechoicFit c = fit_anechoic(s.trials, o);
  for (const AnechoicFit* f : {&b, &c}) {
    EXPECT_TRUE(f->model.sources == a.model.sources);
    EXPECT_TRUE(f->model.delays == a.model.delays);
    EXPECT_TRUE(f->model.means == a.model.means);
    for (std::size_t g = 0; g < a.model.weights.size(); ++g) {
      EXPECT_TRUE(f->model.weights[g] == a.model.weights[g]);
    }
    EXPECT_EQ(f->sse_history, a.sse_history);
  }
}

TEST(Anechoic, DofOrderDoesNotMatter) {
  test::SyntheticSpec spec = base_spec();
  spec.noise = 0.02;
  const test::Synthetic s = test::make_synthetic(spec);
  std::vector<int> perm(static_cast<std::size_t>(spec.dofs));
  std::iota(perm.begin(), perm.end(), 0);
  std::reverse(perm.begin(), perm.end());
  std::swap(perm[3], perm[17]);
  TrialSet permuted;
  for (const Trial& t : s.trials) {
    Trial q{Eigen::MatrixXd(t.x.rows(), t.x.cols()), t.group};
    for (int i = 0; i < spec.dofs; ++i) q.x.row(i) = t.x.row(perm[static_cast<std::size_t>(i)]);
    permuted.push_back(std::move(q));
  }
  AnechoicOptions o;
  o.sources = 3;
  o.tolerance = 1e-10;  // converge far enough that both runs agree to the tolerances below
  const AnechoicFit a = fit_anechoic(s.trials, o);
  const AnechoicFit b = fit_anechoic(permuted, o);
  EXPECT_NEAR(a.training_vaf, b.training_vaf, 1e-6);
  // Same sources (same canonical order and sign), weights and delays permuted with the DOFs.
  const test::SourceMatch m = test::match_sources(b.model.sources, a.model.sources);
  EXPECT_GE(m.min_correlation, 0.999);
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(m.truth_of[static_cast<std::size_t>(j)], j);
    EXPECT_EQ(m.rows[static_cast<std::size_t>(j)].sign, 1.0);
  }
  for (int g = 0; g < spec.groups; ++g) {
    for (int i = 0; i < spec.dofs; ++i) {
      const int from = perm[static_cast<std::size_t>(i)];
      for (int j = 0; j < 3; ++j) {
        EXPECT_NEAR(b.model.weights[static_cast<std::size_t>(g)](i, j),
                    a.model.weights[static_cast<std::size_t>(g)](from, j), 1e-4);
        EXPECT_NEAR(test::wrap(b.model.delays(i, j) - a.model.delays(from, j), spec.samples), 0.0,
                    1e-3);
      }
    }
  }
}

TEST(Anechoic, NeverWorseThanTheInstantaneousModel) {
  // Zero delays: the data are an instantaneous mixture, the anechoic model contains it.
  // With delays: the anechoic model must beat PCA/ICA clearly at the true n.
  for (bool zero : {true, false}) {
    test::SyntheticSpec spec = base_spec();
    spec.zero_delays = zero;
    spec.noise = 0.02;
    const test::Synthetic s = test::make_synthetic(spec);
    for (int n : {2, 3}) {
      AnechoicOptions o;
      o.sources = n;
      const double anechoic = fit_anechoic(s.trials, o).training_vaf;
      const double ica = model_vaf(fit_fastica(s.trials, n).model, s.trials);
      const double pca = pca_training_vaf(s.trials, n).back();
      EXPECT_NEAR(ica, pca, 1e-9);
      EXPECT_GE(anechoic, ica - 1e-6) << "zero delays " << zero << ", n " << n;
      if (!zero && n == 3) {
        EXPECT_GE(anechoic, ica + 0.05);
      }
    }
  }
}

TEST(Anechoic, OutputIsNormalised) {
  test::SyntheticSpec spec = base_spec();
  spec.noise = 0.05;
  const test::Synthetic s = test::make_synthetic(spec);
  const AnechoicFit fit = recover(s).fit;
  const MixtureModel& m = fit.model;
  const int t_len = m.samples;
  double previous_energy = 1e300;
  for (int j = 0; j < m.source_count(); ++j) {
    EXPECT_NEAR(std::sqrt(m.sources.row(j).squaredNorm() / t_len), 1.0, 1e-9);
    EXPECT_NEAR(m.sources.row(j).mean(), 0.0, 1e-12);
    double energy = 0.0, cubes = 0.0;
    std::complex<double> z(0.0, 0.0);
    for (int i = 0; i < m.dof_count(); ++i) {
      double e = 0.0;
      for (const Eigen::MatrixXd& w : m.weights) {
        e += w(i, j) * w(i, j);  // one trial per group: equal group weights
        cubes += w(i, j) * w(i, j) * w(i, j);
      }
      energy += e;
      z += e * std::polar(1.0, 2.0 * std::numbers::pi * m.delays(i, j) / t_len);
      EXPECT_GT(m.delays(i, j), -0.5 * t_len);
      EXPECT_LE(m.delays(i, j), 0.5 * t_len);
    }
    EXPECT_GT(cubes, 0.0);
    EXPECT_NEAR(std::arg(z), 0.0, 1e-6) << "weighted circular mean delay of source " << j;
    EXPECT_LE(energy, previous_energy);
    previous_energy = energy;
  }
}

TEST(Anechoic, RealisticSizeIsAccurate) {
  // The size of the real learning problem: 60 DOFs x 6 styles, T = 96, ~100 cycles; 3 sources of
  // 6 harmonics, noise 0.05. Timing is printed, not asserted (benchmarks are separate).
  test::SyntheticSpec spec;
  spec.dofs = 60;
  spec.groups = 6;
  spec.trials_per_group = 17;
  spec.samples = 96;
  spec.sources = 3;
  spec.harmonics = 6;
  spec.noise = 0.05;
  spec.seed = 4;
  const test::Synthetic s = test::make_synthetic(spec);
  const double n_values = static_cast<double>(s.trials.size()) * spec.dofs * spec.samples;
  const double ceiling = 1.0 - n_values * spec.noise * spec.noise / group_means(s.trials).sst;
  const auto t0 = std::chrono::steady_clock::now();
  const Recovery r = recover(s);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "  60 DOF x 6 groups x 96 samples, %zu trials, n = 3: %.2f s, VAF %.5f (ceiling %.5f), "
      "%d ALS iterations\n",
      s.trials.size(), seconds, r.fit.training_vaf, ceiling, r.fit.iterations);
  expect_recovered(r, ceiling - 0.002);
}

TEST(Anechoic, BadOptionsThrow) {
  const test::Synthetic s = test::make_synthetic(base_spec());
  AnechoicOptions o;
  o.sources = 0;
  EXPECT_THROW(fit_anechoic(s.trials, o), std::invalid_argument);
  o.sources = 91;  // > 30 DOFs x 3 groups
  EXPECT_THROW(fit_anechoic(s.trials, o), std::invalid_argument);
  o.sources = 2;
  o.restarts = 0;
  o.pca_start = false;
  o.stagewise_start = false;
  o.grow_start = false;
  o.random_starts = 0;
  EXPECT_THROW(fit_anechoic(s.trials, o), std::invalid_argument);
  o = AnechoicOptions{};
  o.energy_fraction = 0.0;
  EXPECT_THROW(fit_anechoic(s.trials, o), std::invalid_argument);
  EXPECT_THROW(fit_anechoic({}, AnechoicOptions{}), std::invalid_argument);
}

// Group weights: an integer weight fits as the repeated trials do, and a larger weight makes the
// shared sources fit that group better. Two sources for three planted ones, so the fit must
// trade the groups off.
TEST(Anechoic, GroupWeightActsAsRepeatedTrials) {
  test::SyntheticSpec spec = base_spec();
  spec.noise = 0.05;
  const test::Synthetic s = test::make_synthetic(spec);
  AnechoicOptions o;
  o.sources = 2;
  const AnechoicFit plain = fit_anechoic(s.trials, o);
  TrialSet repeated = s.trials;
  for (const Trial& t : s.trials)
    if (t.group == 0)
      for (int r = 0; r < 7; ++r) repeated.push_back(t);
  const AnechoicFit copies = fit_anechoic(repeated, o);
  o.group_weight = {8.0, 1.0, 1.0};
  const AnechoicFit weighted = fit_anechoic(s.trials, o);
  EXPECT_NEAR(weighted.training_vaf, copies.training_vaf, 1e-6);
  EXPECT_NEAR(model_vaf(weighted.model, repeated), copies.training_vaf, 1e-6);
  TrialSet group0;
  for (const Trial& t : s.trials)
    if (t.group == 0) group0.push_back(t);
  const auto group0_vaf = [&](const AnechoicFit& f) {
    std::vector<Eigen::MatrixXd> x;
    for (std::size_t r = 0; r < group0.size(); ++r) x.push_back(reconstruct(f.model, 0));
    return vaf(group0, x);
  };
  EXPECT_GT(group0_vaf(weighted), group0_vaf(plain) + 1e-3);
  // The unweighted pooled VAF is what the weighting gives up.
  EXPECT_LT(model_vaf(weighted.model, s.trials), plain.training_vaf);
  o.group_weight = {1.0, 1.0};
  EXPECT_THROW(fit_anechoic(s.trials, o), std::invalid_argument);
}

}  // namespace
}  // namespace crowdsynth::learn
