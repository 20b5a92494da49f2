#include "demixing/anechoic_als.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "demixing/delay_search.h"
#include "demixing/parallel_for.h"
#include "demixing/seeded_random.h"

namespace crowdsynth::learn {

namespace {

using cd = std::complex<double>;

// reseat_delays: starts in total per DOF (spread over the sources' best single-source grid
// peaks). 9 (3 per source at n = 3) re-placed every DOF of a 60-DOF, 6-group, 5-source synthetic
// mixture with the true sources from random delays, while a single greedy start left 35% of the
// DOFs in local minima (measured while writing this, see the report of the learning tests).
constexpr int kReseatStarts = 9;
// reseat_delays thresholds (relative residual / the median DOF's): periodic reseats try only
// clear outliers (a DOF in a local minimum of its delays typically fits 10-100x worse than the
// rest), a stalled ALS tries the worse half.
constexpr double kPeriodicReseatFactor = 2.0;
constexpr double kStalledReseatFactor = 1.0;
// ... and at most this share of the DOFs (the worst; at least 4): bounds the cost of a reseat
// when the model cannot fit many DOFs (too few sources), where it rarely helps.
constexpr double kPeriodicReseatShare = 0.125;
constexpr double kStalledReseatShare = 0.25;

int reseat_cap(double share, int dofs) {
  return std::max(4, static_cast<int>(std::ceil(share * dofs)));
}
// If that does not help: an exhaustive reseat (every whole-sample delay of the first source)
// of the worst outliers (3 x the median), at most 8 DOFs (~15 ms each at n = 3, 6 groups).
constexpr double kDeepReseatFactor = 3.0;
constexpr int kDeepReseatDofs = 8;
// Extrapolation factors: start 1 (one more step of the same size), x1.5 per success, at most 8
// (Bro's PARAFAC line search uses iteration^(1/3); growing on success is as effective here and
// needs no schedule; measured on the realistic synthetic problem of tests/learning).
constexpr double kExtrapolationStart = 1.0;
constexpr double kExtrapolationGrowth = 1.5;
constexpr double kExtrapolationMax = 8.0;
// Coordinate passes of solve_delays' per-DOF search: one pass per ALS iteration (the ALS loop
// repeats it).
constexpr int kDelayPasses = 1;
// Coordinate passes per multistart (multistart_delays): each pass moves every delay to its best
// place given the others, so a random start settles within a few; 8 is a bound, not tuned.
constexpr int kMultistartPasses = 8;

void store_dof(const SpectralProblem& p, const DofSpectra& d, const Eigen::VectorXd& tau, int i,
               SpectralState& x) {
  x.tau.row(i) = tau.transpose();
  for (int j = 0; j < x.sources(); ++j) x.tau(i, j) = wrap_delay(x.tau(i, j), p.samples);
  const Eigen::MatrixXd w = dof_weights(d, x.tau.row(i).transpose());
  for (int g = 0; g < p.groups; ++g) x.w.row(g * p.dofs + i) = w.row(g);
}

}  // namespace

void solve_weights(const SpectralProblem& p, SpectralState& x) {
  for (int i = 0; i < p.dofs; ++i) {
    const DofSpectra d = dof_spectra(p, x, i);
    const Eigen::MatrixXd w = dof_weights(d, x.tau.row(i).transpose());
    for (int g = 0; g < p.groups; ++g) x.w.row(g * p.dofs + i) = w.row(g);
  }
}

void solve_sources(const SpectralProblem& p, SpectralState& x) {
  const int n = x.sources();
  const int rows = p.rows();
  const double w1 = -2.0 * std::numbers::pi / p.samples;
  // Per-DOF delay steps exp(-i w_1 tau_ij), advanced one harmonic per k.
  Eigen::MatrixXcd step(p.dofs, n), phase(p.dofs, n);
  for (int i = 0; i < p.dofs; ++i)
    for (int j = 0; j < n; ++j) step(i, j) = std::polar(1.0, w1 * x.tau(i, j));
  phase = step;
  Eigen::MatrixXcd a(rows, n);
  for (int k = 0; k < p.harmonics; ++k) {
    for (int g = 0; g < p.groups; ++g) {
      a.middleRows(g * p.dofs, p.dofs) =
          x.w.middleRows(g * p.dofs, p.dofs).cast<cd>().cwiseProduct(phase);
    }
    const Eigen::MatrixXcd ra = p.row_weight.cast<cd>().asDiagonal() * a;
    const Eigen::MatrixXcd normal = ra.adjoint() * a;
    const Eigen::VectorXcd rhs = ra.adjoint() * p.y.col(k);
    x.s.col(k) = normal.completeOrthogonalDecomposition().solve(rhs);
    phase = phase.cwiseProduct(step);
  }
}

void solve_delays(const SpectralProblem& p, SpectralState& x, int threads) {
  // Each DOF reads the shared sources and writes only its own delays and weights.
  parallel_for(p.dofs, threads, [&](int i) {
    const DofSpectra d = dof_spectra(p, x, i);
    Eigen::VectorXd tau = x.tau.row(i).transpose();
    if (polish_delays(d, tau, true, kDelayPasses)) store_dof(p, d, tau, i, x);
  });
}

void reseat_delays(const SpectralProblem& p, SpectralState& x, double factor, bool exhaustive,
                   int max_dofs, int threads) {
  // Only DOFs whose relative residual is at least factor x the median DOF's are re-placed: a DOF
  // caught in a local minimum of its delays stands out against the rest.
  std::vector<double> rel(static_cast<std::size_t>(p.dofs));
  std::vector<DofSpectra> dofs;
  std::vector<double> now(static_cast<std::size_t>(p.dofs));
  for (int i = 0; i < p.dofs; ++i) {
    dofs.push_back(dof_spectra(p, x, i));
    const DofSpectra& d = dofs.back();
    now[static_cast<std::size_t>(i)] = dof_residual(d, x.tau.row(i).transpose());
    const double total = (d.y.rowwise().squaredNorm().array() * d.rho.array()).sum();
    rel[static_cast<std::size_t>(i)] = total > 0.0 ? now[static_cast<std::size_t>(i)] / total : 0.0;
  }
  std::vector<double> sorted = rel;
  std::nth_element(sorted.begin(), sorted.begin() + p.dofs / 2, sorted.end());
  const double median = sorted[static_cast<std::size_t>(p.dofs / 2)];
  const int branches = exhaustive ? 0 : std::max(1, kReseatStarts / x.sources());
  // Candidates, worst first (ties by DOF index), at most max_dofs of them.
  std::vector<int> order;
  for (int i = 0; i < p.dofs; ++i) {
    if (rel[static_cast<std::size_t>(i)] >= factor * median &&
        rel[static_cast<std::size_t>(i)] > 0.0) {
      order.push_back(i);
    }
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return rel[static_cast<std::size_t>(a)] > rel[static_cast<std::size_t>(b)];
  });
  if (max_dofs > 0 && static_cast<int>(order.size()) > max_dofs)
    order.resize(static_cast<std::size_t>(max_dofs));
  parallel_for(static_cast<int>(order.size()), threads, [&](int c) {
    const int i = order[static_cast<std::size_t>(c)];
    const DofSpectra& d = dofs[static_cast<std::size_t>(i)];
    double e = 0.0;
    const Eigen::VectorXd tau = reseat_dof(d, branches, &e);
    if (e < now[static_cast<std::size_t>(i)]) store_dof(p, d, tau, i, x);
  });
}

void multistart_delays(const SpectralProblem& p, SpectralState& x, int starts, std::uint64_t seed,
                       int threads) {
  const int n = x.sources();
  parallel_for(p.dofs, threads, [&](int i) {
    const DofSpectra d = dof_spectra(p, x, i);
    Eigen::VectorXd best = x.tau.row(i).transpose();
    double best_e = dof_residual(d, best);
    const double start_e = best_e;
    SeededRandom rng(seed, static_cast<std::uint64_t>(i));
    for (int s = 0; s < starts; ++s) {
      Eigen::VectorXd tau(n);
      for (int j = 0; j < n; ++j) tau[j] = p.samples * rng.uniform();
      polish_delays(d, tau, true, kMultistartPasses);
      const double e = dof_residual(d, tau);
      if (e < best_e) {
        best_e = e;
        best = tau;
      }
    }
    if (best_e < start_e) store_dof(p, d, best, i, x);
  });
}

void refine(const SpectralProblem& p, SpectralState& x, const AlsSettings& settings,
            AlsReport& report) {
  double sse = spectral_sse(p, x);
  report.converged = false;
  if (report.sse_history.empty()) report.sse_history.push_back(sse);
  const double stop = settings.tolerance * p.sst;
  const int threads = resolve_threads(settings.threads);
  const auto step = [&](const auto& solve) {
    SpectralState candidate = x;
    solve(p, candidate);
    const double s = spectral_sse(p, candidate);
    if (s <= sse && std::isfinite(s)) {
      x = std::move(candidate);
      sse = s;
    } else {
      ++report.rejected_steps;
    }
    report.sse_history.push_back(sse);
  };
  SpectralState previous = x;  // state after the previous iteration (for extrapolation)
  double alpha = kExtrapolationStart;
  for (int it = 0; it < settings.max_iterations; ++it) {
    const double before = sse;
    // Extrapolation along the last iteration's change (Bro 1998's line search for PARAFAC ALS):
    // x + alpha (x - x_previous), delays moved along their wrapped change; kept only if the SSE
    // drops, alpha grows while it works and resets when it fails.
    if (settings.extrapolate && it > 0) {
      SpectralState jump = x;
      jump.s += alpha * (x.s - previous.s);
      jump.w += alpha * (x.w - previous.w);
      for (Eigen::Index i = 0; i < x.tau.rows(); ++i) {
        for (Eigen::Index j = 0; j < x.tau.cols(); ++j) {
          jump.tau(i, j) = wrap_delay(
              x.tau(i, j) + alpha * wrap_delay(x.tau(i, j) - previous.tau(i, j), p.samples),
              p.samples);
        }
      }
      const double s = spectral_sse(p, jump);
      if (s < sse && std::isfinite(s)) {
        x = std::move(jump);
        sse = s;
        alpha = std::min(alpha * kExtrapolationGrowth, kExtrapolationMax);
      } else {
        alpha = kExtrapolationStart;
      }
      report.sse_history.push_back(sse);
    }
    previous = x;
    if (settings.update_weights) step(solve_weights);
    if (settings.update_delays) {
      step([&](const SpectralProblem& q, SpectralState& y) { solve_delays(q, y, threads); });
    }
    if (settings.update_sources) step(solve_sources);
    if (settings.update_delays && settings.reseat_every > 0 &&
        (report.iterations + 1) % settings.reseat_every == 0) {
      step([&](const SpectralProblem& q, SpectralState& y) {
        reseat_delays(q, y, kPeriodicReseatFactor, false, reseat_cap(kPeriodicReseatShare, q.dofs),
                      threads);
      });
      ++report.reseats;
    }
    ++report.iterations;
    if (before - sse <= stop) {
      // Stalled: try to move DOFs out of local minima of their own delays; go on if it helped.
      if (settings.update_delays && settings.reseat_when_stalled) {
        const double stalled = sse;
        step([&](const SpectralProblem& q, SpectralState& y) {
          reseat_delays(q, y, kStalledReseatFactor, false, reseat_cap(kStalledReseatShare, q.dofs),
                        threads);
        });
        ++report.reseats;
        if (stalled - sse > stop) continue;
        step([&](const SpectralProblem& q, SpectralState& y) {
          reseat_delays(q, y, kDeepReseatFactor, true, kDeepReseatDofs, threads);
        });
        ++report.reseats;
        if (stalled - sse > stop) continue;
      }
      report.converged = true;
      break;
    }
  }
}

}  // namespace crowdsynth::learn
