// The ALS steps of the anechoic demixer (learning/anechoic_als.h, delay_search.h,
// spectral_problem.h): each step solves its sub-problem exactly, and the spectral SSE equals the
// time-domain error of the trials.
#include "demixing/anechoic_als.h"

#include <gtest/gtest.h>

#include "demixing/delay_search.h"
#include "learning/demixing/synthetic_mixture.h"
#include "demixing/seeded_random.h"
#include "demixing/vaf.h"

namespace crowdsynth::learn {
namespace {

struct Planted {
  test::Synthetic s;
  SpectralProblem p;
  SpectralState truth;
};

Planted planted(double noise, int trials_per_group = 1) {
  test::SyntheticSpec spec;
  spec.dofs = 12;
  spec.groups = 3;
  spec.trials_per_group = trials_per_group;
  spec.samples = 40;
  spec.sources = 3;
  spec.harmonics = 5;
  spec.noise = noise;
  spec.seed = 8;
  Planted out{test::make_synthetic(spec), {}, {}};
  out.p = spectral_problem(group_means(out.s.trials), max_harmonic(spec.samples));
  out.truth = spectral_sources(out.p, out.s.truth);
  out.truth.w.resize(out.p.rows(), 3);
  for (int g = 0; g < 3; ++g)
    out.truth.w.middleRows(g * 12, 12) = out.s.truth.weights[static_cast<std::size_t>(g)];
  return out;
}

TEST(AnechoicAls, SpectralSseIsTheTimeDomainError) {
  const Planted u = planted(0.2, 3);
  SpectralState x = u.truth;
  x.w *= 0.9;  // some error
  x.tau.array() += 0.3;
  const MixtureModel m = to_mixture_model(u.p, x);
  VafSums sums;
  const std::vector<Eigen::MatrixXd> rec = reconstruct(m, u.s.trials);
  for (std::size_t r = 0; r < rec.size(); ++r) sums.add(u.s.trials[r].x, rec[r]);
  EXPECT_NEAR(spectral_sse(u.p, x), sums.sse, 1e-9 * sums.sse);
  EXPECT_NEAR(u.p.sst, sums.sst, 1e-9 * sums.sst);
}

TEST(AnechoicAls, EachStepSolvesItsSubproblem) {
  const Planted u = planted(0.0);
  SpectralState x = u.truth;
  x.s.setZero();
  solve_sources(u.p, x);
  EXPECT_LT((x.s - u.truth.s).norm(), 1e-9 * u.truth.s.norm());
  x = u.truth;
  x.w.setZero();
  solve_weights(u.p, x);
  EXPECT_LT((x.w - u.truth.w).norm(), 1e-9 * u.truth.w.norm());
  // Delays: each moved by up to 1 sample, then one delay step per DOF and source.
  x = u.truth;
  SeededRandom rng(1, 0);
  for (Eigen::Index i = 0; i < x.tau.size(); ++i) x.tau.data()[i] += rng.uniform() - 0.5;
  solve_weights(u.p, x);
  for (int it = 0; it < 50; ++it) solve_delays(u.p, x, 2);
  EXPECT_LT(spectral_sse(u.p, x), 1e-10 * u.p.sst);
}

TEST(AnechoicAls, RefineIsMonotoneAndConverges) {
  const Planted u = planted(0.1, 2);
  SpectralState x = u.truth;
  SeededRandom rng(2, 0);
  for (Eigen::Index i = 0; i < x.tau.size(); ++i) x.tau.data()[i] += 3.0 * rng.normal();
  for (Eigen::Index i = 0; i < x.s.size(); ++i) x.s.data()[i] *= 1.0 + 0.3 * rng.normal();
  AlsSettings s;
  s.reseat_every = 5;
  AlsReport r;
  refine(u.p, x, s, r);
  ASSERT_GT(r.sse_history.size(), 4u);
  for (std::size_t i = 1; i < r.sse_history.size(); ++i)
    EXPECT_LE(r.sse_history[i], r.sse_history[i - 1]);
  EXPECT_NEAR(r.sse_history.back(), spectral_sse(u.p, x), 1e-12 * u.p.sst);
  EXPECT_TRUE(r.converged);
}

TEST(DelaySearch, ReseatFindsAStuckDof) {
  // True sources, one DOF's delays scrambled so that no single delay can fix it: the reseat
  // must find the planted delays again.
  const Planted u = planted(0.0);
  SpectralState x = u.truth;
  x.tau.row(4) << x.tau(4, 1) + 11.0, x.tau(4, 2) - 7.0, x.tau(4, 0) + 17.0;
  const DofSpectra d = dof_spectra(u.p, x, 4);
  double e = 0.0;
  const Eigen::VectorXd tau = reseat_dof(d, 3, &e);
  const double total = (d.y.rowwise().squaredNorm().array() * d.rho.array()).sum();
  EXPECT_LT(e, 1e-10 * total);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(test::wrap(tau[j] - u.truth.tau(4, j), 40), 0.0, 1e-4);
}

TEST(DelaySearch, SingleSourceDelayIsAGlobalSearch) {
  // With one source, best_delay must find the delay from anywhere on the cycle.
  const Planted u = planted(0.0);
  SpectralState one;
  one.s = u.truth.s.topRows(1);
  DofSpectra d;
  d.samples = 40;
  d.s = one.s;
  d.rho = Eigen::VectorXd::Ones(2);
  d.y.resize(2, one.s.cols());
  const double tau_true = 23.37;
  const Eigen::VectorXcd f = delay_factors(tau_true, 40, 1, static_cast<int>(one.s.cols()));
  d.y.row(0) = 0.7 * one.s.row(0).cwiseProduct(f.transpose());
  d.y.row(1) = -1.3 * one.s.row(0).cwiseProduct(f.transpose());
  const DelayChoice c = best_delay(d, Eigen::VectorXd::Zero(1), 0, {}, true);
  EXPECT_NEAR(test::wrap(c.tau - tau_true, 40), 0.0, 1e-8);
  const Eigen::MatrixXd w = dof_weights(d, Eigen::VectorXd::Constant(1, c.tau));
  EXPECT_NEAR(w(0, 0), 0.7, 1e-8);
  EXPECT_NEAR(w(1, 0), -1.3, 1e-8);
}

}  // namespace
}  // namespace crowdsynth::learn
