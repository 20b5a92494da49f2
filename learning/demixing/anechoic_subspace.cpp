#include "demixing/anechoic_subspace.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include "demixing/anechoic_als.h"
#include "demixing/seeded_random.h"

namespace crowdsynth::learn {

namespace {

using cd = std::complex<double>;

// Alternations per start: on the planted walks of tests/learning a start settles (J changes by
// < 1e-12) within 10-30; 60 is a bound, not tuned.
constexpr int kIterations = 60;
constexpr double kSettled = 1e-12;
// Delay grid points per harmonic of the band (the polynomial has at most K - 1 maxima per
// cycle), then Newton steps from the best grid point.
constexpr int kGridPerHarmonic = 16;
constexpr int kNewtonSteps = 4;
// Two maxima with spectra correlating at least this much (at the best shift) are one source.
constexpr double kSameSource = 0.99;
// Shift grid of that comparison, points per harmonic: a shift off by half a step (T / (128 K))
// keeps a whitened source's correlation with itself above 0.998 (the delay grid's 16 per
// harmonic, 0.98 at harmonic 8 of T = 64, let one planted source be taken twice).
constexpr int kSimilarityGridPerHarmonic = 64;
// Starts before start_subspace may give up (give_up_below): where the spans hold the sources
// most starts end at one of them (16 starts found all 4 planted sources of four styles in 6 of
// seeds 1-10, and with the give-up at 0.99 the start still runs on all ten), while on the default
// data the best scores are 0.77-0.87 (n = 2, 3), so 8 starts without a score near 1 say that
// the spans do not hold the sources.
constexpr int kProbeStarts = 8;
// DOFs holding less than this share of the largest DOF's energy are left out (still DOFs).
constexpr double kStillDof = 1e-12;

struct DofBasis {
  int dof = 0;
  double energy = 0.0;
  Eigen::MatrixXcd projection;  // K x K
};

// Coefficients c_d (d = 0 .. K-1) of |P D(tau) S|^2 = c_0 + 2 Re sum_{d>=1} c_d e^{i w d tau}.
void delay_polynomial(const Eigen::MatrixXcd& proj, const Eigen::VectorXcd& s,
                      Eigen::VectorXcd& c) {
  const Eigen::Index kk = s.size();
  c.setZero(kk);
  for (Eigen::Index k = 0; k < kk; ++k)
    for (Eigen::Index l = 0; l <= k; ++l) c[k - l] += std::conj(s[k]) * proj(k, l) * s[l];
}

// Value, first and second derivative in tau of the polynomial at tau (w = 2 pi / T).
void evaluate(const Eigen::VectorXcd& c, double w, double tau, double& f, double& f1, double& f2) {
  f = c[0].real();
  f1 = 0.0;
  f2 = 0.0;
  for (Eigen::Index d = 1; d < c.size(); ++d) {
    const double wd = w * static_cast<double>(d);
    const cd term = c[d] * std::polar(1.0, wd * tau);
    f += 2.0 * term.real();
    f1 -= 2.0 * wd * term.imag();
    f2 -= 2.0 * wd * wd * term.real();
  }
}

// The delay maximising the polynomial and its value.
double best_tau(const Eigen::VectorXcd& c, int samples, int grid, double& value) {
  const double w = 2.0 * std::numbers::pi / samples;
  double best = 0.0;
  value = -1.0;
  for (int m = 0; m < grid; ++m) {
    const double tau = static_cast<double>(samples) * m / grid;
    double f, f1, f2;
    evaluate(c, w, tau, f, f1, f2);
    if (f > value) {
      value = f;
      best = tau;
    }
  }
  for (int step = 0; step < kNewtonSteps; ++step) {
    double f, f1, f2;
    evaluate(c, w, best, f, f1, f2);
    if (f2 >= 0.0) break;
    const double h = static_cast<double>(samples) / grid;  // at most one grid step
    const double next = best - std::clamp(f1 / f2, -h, h);
    double g, g1, g2;
    evaluate(c, w, next, g, g1, g2);
    if (!(g > value)) break;
    value = g;
    best = next;
  }
  return best;
}

std::vector<DofBasis> dof_bases(const SpectralProblem& p, int rank) {
  std::vector<DofBasis> out;
  double largest = 0.0;
  for (int i = 0; i < p.dofs; ++i) {
    Eigen::MatrixXcd yi(p.groups, p.harmonics);
    for (int g = 0; g < p.groups; ++g) {
      const int r = g * p.dofs + i;
      yi.row(g) = std::sqrt(p.row_weight[r]) * p.y.row(r);
    }
    const double e = yi.squaredNorm();
    largest = std::max(largest, e);
    if (e == 0.0) continue;
    const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(yi, Eigen::ComputeThinV);
    // Row g of yi is sum_m U_gm sigma_m conj(V_m)^T: the rows span the conjugated V columns.
    const Eigen::MatrixXcd basis = svd.matrixV().leftCols(rank).conjugate();
    out.push_back({i, e, basis * basis.adjoint()});
  }
  std::erase_if(out, [&](const DofBasis& b) { return b.energy < kStillDof * largest; });
  return out;
}

struct Maximum {
  Eigen::VectorXcd s;
  Eigen::VectorXd tau;  // per DOF of the problem (0 for the left-out ones)
  double score = 0.0;
};

Maximum search_one(const SpectralProblem& p, const std::vector<DofBasis>& bases, double total,
                   Eigen::VectorXcd s) {
  const int kk = p.harmonics;
  const int grid = kGridPerHarmonic * kk;
  const double w = 2.0 * std::numbers::pi / p.samples;
  Maximum m;
  m.tau = Eigen::VectorXd::Zero(p.dofs);
  Eigen::VectorXcd c;
  double previous = -1.0;
  for (int it = 0; it < kIterations; ++it) {
    s.normalize();
    Eigen::MatrixXcd acc = Eigen::MatrixXcd::Zero(kk, kk);
    double score = 0.0;
    for (const DofBasis& b : bases) {
      delay_polynomial(b.projection, s, c);
      double value = 0.0;
      const double tau = best_tau(c, p.samples, grid, value);
      m.tau[b.dof] = tau;
      score += b.energy * value;
      Eigen::VectorXcd d(kk);
      for (int k = 0; k < kk; ++k) d[k] = std::polar(1.0, -w * (k + 1) * tau);
      acc += b.energy * (d.conjugate().asDiagonal() * b.projection * d.asDiagonal());
    }
    score /= total;
    m.s = s;
    m.score = score;
    if (score - previous < kSettled) break;
    previous = score;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> eig(acc);
    s = eig.eigenvectors().col(kk - 1);
  }
  return m;
}

// max over shifts of |<a, D(tau) b>| / (|a| |b|), on the delay grid.
double similarity(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  const Eigen::Index kk = a.size();
  const int grid = kSimilarityGridPerHarmonic * static_cast<int>(kk);
  double best = 0.0;
  for (int m = 0; m < grid; ++m) {
    cd acc = 0.0;
    for (Eigen::Index k = 0; k < kk; ++k)
      acc += std::conj(a[k]) * b[k] *
             std::polar(1.0, -2.0 * std::numbers::pi * static_cast<double>(k + 1) * m / grid);
    best = std::max(best, std::abs(acc));
  }
  return best / (a.norm() * b.norm());
}

// Global phase of each source: with the delays fixed, every DOF's complex least-squares
// coefficients of the delayed sources are W_i diag(e^{i phi}); phi_j = arg(sum rho C_j^2) / 2
// (up to pi, a sign the real weights absorb).
void set_phases(const SpectralProblem& p, SpectralState& x) {
  const int n = x.sources();
  const double w = 2.0 * std::numbers::pi / p.samples;
  Eigen::VectorXcd sum = Eigen::VectorXcd::Zero(n);
  for (int i = 0; i < p.dofs; ++i) {
    Eigen::MatrixXcd b(n, p.harmonics);
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < p.harmonics; ++k)
        b(j, k) = x.s(j, k) * std::polar(1.0, -w * (k + 1) * x.tau(i, j));
    const Eigen::MatrixXcd gram = b * b.adjoint();
    for (int g = 0; g < p.groups; ++g) {
      const int r = g * p.dofs + i;
      const Eigen::VectorXcd rhs = b.conjugate() * p.y.row(r).transpose();
      const Eigen::VectorXcd coef = gram.transpose().completeOrthogonalDecomposition().solve(rhs);
      sum += p.row_weight[r] * coef.cwiseProduct(coef);
    }
  }
  for (int j = 0; j < n; ++j) x.s.row(j) *= std::polar(1.0, 0.5 * std::arg(sum[j]));
}

}  // namespace

SubspaceStart start_subspace(const SpectralProblem& p, int sources, int starts, std::uint64_t seed,
                             double give_up_below) {
  if (sources < 1 || sources > p.groups)
    throw std::invalid_argument("subspace start: sources must be in 1..groups");
  if (starts < 1) throw std::invalid_argument("subspace start: starts < 1");
  const int rank = std::min(sources, p.harmonics);
  // The search runs on the whitened problem (every harmonic of the data counts alike; a no-op on
  // an already whitened one): unwhitened, harmonic 1 dominates J and one of the 4 sources of a
  // planted walk (seed 1) was never reached from 32 starts.
  const std::vector<double> f = whitening(p, 1.0);
  const SpectralProblem q = whitened(p, f);
  const std::vector<DofBasis> bases = dof_bases(q, rank);
  double total = 0.0;
  for (const DofBasis& b : bases) total += b.energy;
  std::vector<Maximum> maxima;
  for (int c = 0; c < starts; ++c) {
    if (c == kProbeStarts && give_up_below > 0.0 &&
        std::none_of(maxima.begin(), maxima.end(),
                     [&](const Maximum& m) { return m.score >= give_up_below; }))
      break;
    SeededRandom rng(seed, 3000 + static_cast<std::uint64_t>(c));
    Eigen::VectorXcd s(p.harmonics);
    for (int k = 0; k < p.harmonics; ++k)
      s[k] = cd(rng.normal(), rng.normal()) / static_cast<double>(k + 1);
    if (bases.empty()) {
      maxima.push_back({s.normalized(), Eigen::VectorXd::Zero(p.dofs), 0.0});
      continue;
    }
    maxima.push_back(search_one(q, bases, total, s));
  }
  std::stable_sort(maxima.begin(), maxima.end(),
                   [](const Maximum& a, const Maximum& b) { return a.score > b.score; });
  std::vector<std::size_t> chosen;
  for (std::size_t c = 0; c < maxima.size() && static_cast<int>(chosen.size()) < sources; ++c) {
    const bool same = std::any_of(chosen.begin(), chosen.end(), [&](std::size_t q) {
      return similarity(maxima[q].s, maxima[c].s) >= kSameSource;
    });
    if (!same) chosen.push_back(c);
  }
  for (std::size_t c = 0; c < maxima.size() && static_cast<int>(chosen.size()) < sources; ++c)
    if (std::find(chosen.begin(), chosen.end(), c) == chosen.end()) chosen.push_back(c);
  // Fewer starts than sources: the remaining sources repeat the best maxima.
  for (std::size_t c = 0; static_cast<int>(chosen.size()) < sources; ++c)
    chosen.push_back(c % maxima.size());
  SubspaceStart out;
  SpectralState& x = out.state;
  x.s.resize(sources, p.harmonics);
  x.tau.resize(p.dofs, sources);
  for (int j = 0; j < sources; ++j) {
    const Maximum& m = maxima[chosen[static_cast<std::size_t>(j)]];
    for (int k = 0; k < p.harmonics; ++k) x.s(j, k) = m.s[k] / f[static_cast<std::size_t>(k)];
    x.tau.col(j) = m.tau;
    out.score.push_back(m.score);
  }
  set_phases(p, x);
  x.w = Eigen::MatrixXd::Zero(p.rows(), sources);
  solve_weights(p, x);
  return out;
}

}  // namespace crowdsynth::learn
