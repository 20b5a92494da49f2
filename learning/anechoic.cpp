#include "anechoic.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include "anechoic_als.h"
#include "anechoic_marginals.h"
#include "anechoic_starts.h"
#include "pca.h"
#include "spectral_problem.h"

namespace crowdsynth::learn {

namespace {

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
  if (o.restarts < 0 || (o.restarts == 0 && !o.pca_start)) {
    throw std::invalid_argument("anechoic: need at least one start");
  }
  if (o.max_harmonic < 0) throw std::invalid_argument("anechoic: max_harmonic < 0");
  if (o.screen_iterations < 0 || o.max_iterations < 0) {
    throw std::invalid_argument("anechoic: negative iteration count");
  }
  const int k_all = max_harmonic(data.samples);
  const int k = o.max_harmonic == 0 ? k_all : std::min(o.max_harmonic, k_all);
  const SpectralProblem p = spectral_problem(data, k);
  const int k0 = std::min(energy_band(data, o.energy_fraction), k);

  AnechoicFit fit;
  fit.harmonics = k;
  fit.marginal_harmonics = k0;

  AlsSettings screen;
  screen.max_iterations = std::min(o.screen_iterations, o.max_iterations);
  screen.tolerance = o.tolerance;
  screen.reseat_every = o.reseat_every;

  std::vector<SpectralState> starts;
  if (o.stagewise_start) {
    AlsSettings joint = screen;
    joint.max_iterations = o.stagewise_iterations;
    starts.push_back(start_stagewise(p, o.sources, joint));
  }
  for (int r = 0; r < o.restarts; ++r) {
    MarginalSettings ms;
    ms.sources = o.sources;
    ms.harmonics = k0;
    ms.rounds = o.marginal_rounds;
    ms.nmf = o.nmf;
    MarginalStart m = start_from_marginals(p, ms, o.seed, static_cast<std::uint64_t>(r));
    std::vector<double> round_vaf;
    for (double s : m.sse_per_round) round_vaf.push_back(to_vaf(p, s));
    fit.marginal_round_vaf.push_back(round_vaf);
    starts.push_back(std::move(m.state));
  }
  if (o.pca_start && o.sources <= std::min(rows, data.samples - 1)) {
    starts.push_back(start_from_model(p, pca_model(stacked_svd(trials), o.sources)));
  }
  std::vector<AlsReport> reports(starts.size());
  int best = 0;
  for (std::size_t c = 0; c < starts.size(); ++c) {
    fit.start_vaf.push_back(to_vaf(p, spectral_sse(p, starts[c])));
    refine(p, starts[c], screen, reports[c]);
    fit.screened_vaf.push_back(to_vaf(p, reports[c].sse()));
    if (reports[c].sse() < reports[static_cast<std::size_t>(best)].sse()) best = static_cast<int>(c);
  }
  SpectralState x = std::move(starts[static_cast<std::size_t>(best)]);
  AlsReport report = std::move(reports[static_cast<std::size_t>(best)]);
  if (!report.converged) {
    AlsSettings rest;
    rest.max_iterations = o.max_iterations - report.iterations;
    rest.tolerance = o.tolerance;
    rest.reseat_every = o.reseat_every;
    refine(p, x, rest, report);
  }
  normalise(p, x);
  fit.model = to_mixture_model(p, x);
  canonicalize_sources(fit.model, data.trial_count);
  fit.best_start = best;
  fit.sse_history = std::move(report.sse_history);
  fit.iterations = report.iterations;
  fit.rejected_steps = report.rejected_steps;
  fit.converged = report.converged;
  fit.training_vaf = to_vaf(p, fit.sse_history.back());
  return fit;
}

}  // namespace crowdsynth::learn
