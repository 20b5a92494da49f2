#include "demixing/anechoic.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "demixing/anechoic_als.h"
#include "demixing/anechoic_marginals.h"
#include "demixing/anechoic_starts.h"
#include "demixing/pca.h"
#include "demixing/spectral_problem.h"

namespace crowdsynth::learn {

namespace {

// Smallest coarse band for the starts: below 4 harmonics the delays of smooth sources are poorly
// determined (a single harmonic fixes a delay only modulo T/k and in sign with the weight).
constexpr int kMinCoarseHarmonics = 4;

double to_vaf(const SpectralProblem& p, double sse) {
  return p.sst > 0.0 ? 1.0 - sse / p.sst : (sse == 0.0 ? 1.0 : 0.0);
}

// Unit-RMS sources and mean-zero delays (section f of the brief; see anechoic.h).
void normalise(const SpectralProblem& p, SpectralState& x) {
  const int n = x.sources();
  for (int j = 0; j < n; ++j) {
    // RMS of a band-limited real signal from its half spectrum: (2 / T^2) sum_k |S(k)|^2.
    const double rms = std::sqrt(2.0 * x.s.row(j).squaredNorm()) / p.samples;
    if (rms > 0.0) {
      x.s.row(j) /= rms;
      x.w.col(j) *= rms;
    }
    // Weighted circular mean of the delays, weights = variance of the source in each DOF.
    std::complex<double> z(0.0, 0.0);
    double total = 0.0;
    for (int i = 0; i < p.dofs; ++i) {
      double e = 0.0;
      for (int g = 0; g < p.groups; ++g) {
        const int r = g * p.dofs + i;
        e += p.row_weight[r] * x.w(r, j) * x.w(r, j);
      }
      z += e * std::polar(1.0, 2.0 * std::numbers::pi * x.tau(i, j) / p.samples);
      total += e;
    }
    // Below 1e-9 of the total the mean direction is noise (delays spread round the cycle).
    const double mean =
        std::abs(z) > 1e-9 * total ? std::arg(z) * p.samples / (2.0 * std::numbers::pi) : 0.0;
    for (int i = 0; i < p.dofs; ++i) x.tau(i, j) = wrap_delay(x.tau(i, j) - mean, p.samples);
    // s'_j(t) = s_j(t - mean): S'(k) = exp(-i w_k mean) S(k).
    for (int k = 0; k < p.harmonics; ++k) {
      x.s(j, k) *= std::polar(1.0, -2.0 * std::numbers::pi * (k + 1) * mean / p.samples);
    }
  }
}

}  // namespace

AnechoicFit fit_anechoic(const TrialSet& trials, const AnechoicOptions& o) {
  const GroupMeans data = group_means(trials);
  const int rows = data.groups * data.dofs;
  if (o.sources < 1 || o.sources > rows) {
    throw std::invalid_argument("anechoic: sources must be in 1..DOF x groups");
  }
  if (o.restarts < 0) throw std::invalid_argument("anechoic: restarts < 0");
  if (o.max_harmonic < 0) throw std::invalid_argument("anechoic: max_harmonic < 0");
  if (o.max_iterations < 0) throw std::invalid_argument("anechoic: negative iteration count");
  const int k_all = max_harmonic(data.samples);
  const int k = o.max_harmonic == 0 ? k_all : std::min(o.max_harmonic, k_all);
  const int k0 = std::min(energy_band(data, o.energy_fraction), k);
  // The starts run on the coarse band 1..kc (the energy band, at least kMinCoarseHarmonics),
  // where an ALS iteration is several times cheaper; the winner is then refined on 1..k.
  const int kc = std::min(k, std::max(k0, kMinCoarseHarmonics));
  const SpectralProblem p = spectral_problem(data, kc);
  const SpectralProblem full = spectral_problem(data, k);

  AnechoicFit fit;
  fit.harmonics = k;
  fit.marginal_harmonics = k0;

  AlsSettings als;
  als.max_iterations = o.max_iterations;
  als.tolerance = o.tolerance;
  als.reseat_every = o.reseat_every;
  als.threads = o.threads;

  // Starts in order, each made when needed: stagewise, marginal 0 and 1, PCA, marginal 2...
  // (measured on the synthetic problems: stagewise found the planted solution most often with
  // 3 groups, the marginal starts with 6 groups; PCA less often in both).
  const bool use_pca = o.pca_start && o.sources <= std::min(rows, data.samples - 1);
  std::vector<int> kinds;  // 0 PCA, 1 stagewise, 2 + r marginal r
  if (o.stagewise_start) kinds.push_back(1);
  for (int r = 0; r < o.restarts; ++r) {
    if (r == 2 && use_pca) kinds.push_back(0);
    kinds.push_back(2 + r);
  }
  if (use_pca && o.restarts < 3) kinds.push_back(0);
  if (kinds.empty()) throw std::invalid_argument("anechoic: need at least one start");
  const auto make_start = [&](int kind) {
    if (kind == 0) return start_from_model(p, pca_model(stacked_svd(trials), o.sources));
    if (kind == 1) {
      AlsSettings joint = als;
      joint.max_iterations = o.stagewise_iterations;
      return start_stagewise(p, o.sources, joint);
    }
    MarginalSettings ms;
    ms.sources = o.sources;
    ms.harmonics = k0;
    ms.rounds = o.marginal_rounds;
    ms.nmf = o.nmf;
    MarginalStart m = start_from_marginals(p, ms, o.seed, static_cast<std::uint64_t>(kind - 2));
    std::vector<double> round_vaf;
    for (double e : m.sse_per_round) round_vaf.push_back(to_vaf(p, e));
    fit.marginal_round_vaf.push_back(round_vaf);
    return m.state;
  };
  // Each start is refined to convergence; the runs stop early once two of them agree on the
  // best VAF (within `agreement`): with local minima scattered far below the global one (as on
  // every synthetic problem we measured), two runs landing on the same lowest value have almost
  // surely found it.
  SpectralState x;
  AlsReport report;
  std::vector<double> finals;
  const double agree = o.agreement * p.sst;
  for (std::size_t c = 0; c < kinds.size(); ++c) {
    SpectralState start = make_start(kinds[c]);
    fit.start_kind.push_back(kinds[c] == 0 ? "pca" : kinds[c] == 1 ? "stagewise" : "marginal");
    fit.start_vaf.push_back(to_vaf(p, spectral_sse(p, start)));
    AlsReport r;
    refine(p, start, als, r);
    finals.push_back(r.sse());
    fit.final_vaf.push_back(to_vaf(p, r.sse()));
    if (c == 0 || r.sse() < report.sse()) {
      x = std::move(start);
      report = std::move(r);
      fit.best_start = static_cast<int>(c);
    }
    const double best = report.sse();
    const auto agreeing =
        std::count_if(finals.begin(), finals.end(), [&](double e) { return e <= best + agree; });
    if (agreeing >= 2 || static_cast<int>(finals.size()) >= o.max_runs) break;
  }
  fit.coarse_vaf = to_vaf(p, report.sse());
  // Full band: the sources' higher harmonics from least squares given the weights and delays,
  // then ALS on all harmonics (history restarts: a different SSE, the full band's).
  const auto lift = [&](const SpectralState& coarse) {
    SpectralState y = coarse;
    y.s = Eigen::MatrixXcd::Zero(o.sources, k);
    y.s.leftCols(kc) = coarse.s;
    if (k > kc) solve_sources(full, y);
    return y;
  };
  // The delays were placed on the coarse band: the full band only polishes (no reseats, whose
  // exhaustive form is costly with many harmonics and gained < 1e-4 VAF on the real data).
  AlsSettings fine = als;
  fine.max_iterations = o.fine_iterations;
  fine.reseat_every = 0;
  fine.reseat_when_stalled = false;
  if (k > kc) {
    x = lift(x);
    report = AlsReport{};
    refine(full, x, fine, report);
  }
  // Never worse than PCA: if the result fits worse than PCA with as many components (the PCA
  // start was not run, or PCA's components use harmonics above the coarse band), the PCA start
  // refined on the full band is tried and taken if better.
  if (use_pca) {
    const double pca_vaf = pca_training_vaf(trials, o.sources).back();
    if (to_vaf(full, report.sse()) < pca_vaf) {
      SpectralState y = start_from_model(full, pca_model(stacked_svd(trials), o.sources));
      AlsReport r;
      refine(full, y, fine, r);
      if (r.sse() < report.sse()) {
        x = std::move(y);
        report = std::move(r);
      }
    }
  }
  normalise(full, x);
  fit.model = to_mixture_model(full, x);
  canonicalize_sources(fit.model, data.trial_count);
  fit.sse_history = std::move(report.sse_history);
  fit.iterations = report.iterations;
  fit.rejected_steps = report.rejected_steps;
  fit.converged = report.converged;
  fit.training_vaf = to_vaf(full, fit.sse_history.back());
  return fit;
}

}  // namespace crowdsynth::learn
