#include "demixing/anechoic.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "demixing/anechoic_als.h"
#include "demixing/anechoic_marginals.h"
#include "demixing/anechoic_starts.h"
#include "demixing/anechoic_subspace.h"
#include "demixing/pca.h"
#include "demixing/seeded_random.h"
#include "demixing/spectral_problem.h"

namespace crowdsynth::learn {

namespace {

double to_vaf(const SpectralProblem& p, double sse) {
  return p.sst > 0.0 ? 1.0 - sse / p.sst : (sse == 0.0 ? 1.0 : 0.0);
}

// Unit-RMS sources and mean-zero delays (see anechoic.h).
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

namespace {

// The best coarse-band run for one source count, and what the runs did.
struct CoarseSearch {
  SpectralState x;
  AlsReport report;
  std::vector<std::string> start_kind;
  std::vector<double> start_vaf;
  std::vector<double> final_vaf;
  std::vector<std::vector<double>> marginal_round_vaf;
  int best_start = 0;
};

// Rounds of per-DOF delay multistarts (anechoic_als.h: multistart_delays) each followed by ALS,
// on x in place, while a round lowers the SSE by more than the ALS tolerance. Returns the rounds
// run.
int multistart_rounds(const SpectralProblem& p, SpectralState& x, AlsReport& report,
                      const AnechoicOptions& o, const AlsSettings& als, std::uint64_t stream) {
  int rounds = 0;
  for (int round = 0; round < o.multistart_rounds && o.delay_multistarts > 0; ++round) {
    SpectralState y = x;
    multistart_delays(p, y, o.delay_multistarts,
                      o.seed ^ (0x9e3779b97f4a7c15ULL * (stream * 64 + round + 1)), o.threads);
    AlsReport r;
    refine(p, y, als, r);
    ++rounds;
    if (r.sse() >= report.sse() - o.tolerance * p.sst) break;
    x = std::move(y);
    report = std::move(r);
  }
  return rounds;
}

// Screened random starts: `count` states with random source spectra (complex normal / k, the
// 1/k fall-off of gait spectra), random delays and least-squares weights, each refined by
// `screen_iterations` ALS iterations; the best `keep` of them, in order of SSE.
std::vector<SpectralState> screened_random_starts(const SpectralProblem& p, int sources, int count,
                                                  int keep, int screen_iterations,
                                                  std::uint64_t seed, const AlsSettings& als) {
  std::vector<std::pair<double, SpectralState>> runs;
  for (int c = 0; c < count; ++c) {
    SeededRandom rng(seed, 1000 + static_cast<std::uint64_t>(sources) * 100 + c);
    SpectralState x;
    x.s.resize(sources, p.harmonics);
    for (int j = 0; j < sources; ++j)
      for (int k = 0; k < p.harmonics; ++k)
        x.s(j, k) = std::complex<double>(rng.normal(), rng.normal()) / static_cast<double>(k + 1);
    x.tau.resize(p.dofs, sources);
    for (int i = 0; i < p.dofs; ++i)
      for (int j = 0; j < sources; ++j) x.tau(i, j) = p.samples * rng.uniform();
    x.w = Eigen::MatrixXd::Zero(p.rows(), sources);
    solve_weights(p, x);
    AlsSettings screen = als;
    screen.max_iterations = screen_iterations;
    AlsReport r;
    refine(p, x, screen, r);
    runs.emplace_back(r.sse(), std::move(x));
  }
  std::stable_sort(runs.begin(), runs.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<SpectralState> out;
  for (int c = 0; c < keep && c < static_cast<int>(runs.size()); ++c)
    out.push_back(std::move(runs[c].second));
  return out;
}

constexpr int kSubspaceKind = -3;
// The subspace start runs where its sources' mean score J (anechoic_subspace.h; 1: every DOF's
// group spectra spanned exactly) is at least this. Measured: >= 0.9999 on the planted walks of
// four styles; 0.83-0.87 on the default data (n = 3), whose start there fitted the whitened
// coarse band better (0.6878 vs 0.6865) but the full band worse (training VAF 0.2977 vs 0.2991).
constexpr double kSubspaceScore = 0.99;
constexpr int kRandomKind = -2;
constexpr int kGrowKind = -1;
constexpr int kPcaKind = 0;
constexpr int kStagewiseKind = 1;  // 2 + r: marginal start r

// The subspace start (anechoic_subspace.h), run first: with at least as many groups as sources,
// where its sources fit the groups' spans (see kSubspaceScore); else none.
std::optional<SpectralState> fitting_subspace_start(const SpectralProblem& p, int sources,
                                                    const AnechoicOptions& o) {
  if (o.subspace_starts <= 0 || sources > p.groups) return std::nullopt;
  SubspaceStart s = start_subspace(p, sources, o.subspace_starts, o.seed, kSubspaceScore);
  const double mean = std::accumulate(s.score.begin(), s.score.end(), 0.0) / sources;
  if (mean < kSubspaceScore) return std::nullopt;
  return std::move(s.state);
}

const char* kind_name(int kind) {
  return kind == kSubspaceKind    ? "subspace"
         : kind == kRandomKind    ? "random"
         : kind == kGrowKind      ? "grow"
         : kind == kPcaKind       ? "pca"
         : kind == kStagewiseKind ? "stagewise"
                                  : "marginal";
}

// Starts for `sources` on the coarse problem p, each refined by ALS, until the best is confirmed
// (o.confirmations runs within o.agreement of it) or o.max_runs ran. With grow starts the search
// for sources - 1 runs first (recursively) and its best, plus one source, is the first start.
CoarseSearch search_coarse(const GroupMeans& data, const SpectralProblem& p, int k0, int sources,
                           const AnechoicOptions& o, const AlsSettings& als) {
  CoarseSearch out;
  const int rows = p.rows();
  const bool use_pca = o.pca_start && sources <= std::min(rows, p.samples - 1);
  std::vector<int> kinds;
  SpectralState fewer;
  if (o.grow_start && sources > 1) {
    fewer = search_coarse(data, p, k0, sources - 1, o, als).x;
    kinds.push_back(kGrowKind);
  }
  std::vector<SpectralState> randoms;
  if (o.random_starts > 0) {
    randoms = screened_random_starts(p, sources, o.random_starts, o.screened_keep,
                                     o.screen_iterations, o.seed, als);
    for (std::size_t r = 0; r < randoms.size(); ++r) kinds.push_back(kRandomKind);
  }
  if (o.stagewise_start) kinds.push_back(kStagewiseKind);
  for (int r = 0; r < o.restarts; ++r) {
    if (r == 2 && use_pca) kinds.push_back(kPcaKind);
    kinds.push_back(2 + r);
  }
  if (use_pca && o.restarts < 3) kinds.push_back(kPcaKind);
  if (kinds.empty()) throw std::invalid_argument("anechoic: need at least one start");
  std::size_t next_random = 0;
  const auto make_start = [&](int kind) {
    if (kind == kRandomKind) return randoms[next_random++];
    if (kind == kGrowKind) {
      AlsSettings joint = als;
      joint.max_iterations = o.stagewise_iterations;
      return start_grow(p, fewer, joint);
    }
    if (kind == kPcaKind) return start_from_model(p, pca_model(stacked_svd(data), sources));
    if (kind == kStagewiseKind) {
      AlsSettings joint = als;
      joint.max_iterations = o.stagewise_iterations;
      return start_stagewise(p, sources, joint);
    }
    MarginalSettings ms;
    ms.sources = sources;
    ms.harmonics = k0;
    ms.rounds = o.marginal_rounds;
    ms.nmf = o.nmf;
    MarginalStart m = start_from_marginals(p, ms, o.seed, static_cast<std::uint64_t>(kind - 2));
    std::vector<double> round_vaf;
    for (double e : m.sse_per_round) round_vaf.push_back(to_vaf(p, e));
    out.marginal_round_vaf.push_back(round_vaf);
    return m.state;
  };
  std::vector<double> finals;
  const double agree = o.agreement * p.sst;
  // Runs one start; returns true once the best is confirmed.
  const auto run = [&](int kind, SpectralState start) {
    const std::size_t c = finals.size();
    out.start_kind.push_back(kind_name(kind));
    out.start_vaf.push_back(to_vaf(p, spectral_sse(p, start)));
    AlsReport r;
    refine(p, start, als, r);
    finals.push_back(r.sse());
    out.final_vaf.push_back(to_vaf(p, r.sse()));
    if (c == 0 || r.sse() < out.report.sse()) {
      out.x = std::move(start);
      out.report = std::move(r);
      out.best_start = static_cast<int>(c);
    }
    const double best = out.report.sse();
    const auto agreeing =
        std::count_if(finals.begin(), finals.end(), [&](double e) { return e <= best + agree; });
    return agreeing >= o.confirmations;
  };
  bool confirmed = false;
  if (std::optional<SpectralState> s = fitting_subspace_start(p, sources, o))
    confirmed = run(kSubspaceKind, std::move(*s));
  for (std::size_t c = 0; c < kinds.size() && !confirmed; ++c) {
    if (static_cast<int>(finals.size()) >= o.max_runs) break;
    confirmed = run(kinds[c], make_start(kinds[c]));
  }
  return out;
}

}  // namespace

AnechoicFit fit_anechoic(const TrialSet& trials, const AnechoicOptions& o) {
  const GroupMeans data = group_means(trials, o.group_weight);
  const int rows = data.groups * data.dofs;
  if (o.sources < 1 || o.sources > rows) {
    throw std::invalid_argument("anechoic: sources must be in 1..DOF x groups");
  }
  if (o.restarts < 0) throw std::invalid_argument("anechoic: restarts < 0");
  if (o.max_harmonic < 0) throw std::invalid_argument("anechoic: max_harmonic < 0");
  if (o.max_iterations < 0) throw std::invalid_argument("anechoic: negative iteration count");
  if (o.coarse_harmonics < 1) throw std::invalid_argument("anechoic: coarse_harmonics < 1");
  if (o.confirmations < 1) throw std::invalid_argument("anechoic: confirmations < 1");
  if (o.delay_multistarts < 0 || o.multistart_rounds < 0)
    throw std::invalid_argument("anechoic: negative multistart count");
  const int k_all = max_harmonic(data.samples);
  const int k = o.max_harmonic == 0 ? k_all : std::min(o.max_harmonic, k_all);
  const int k0 = std::min(energy_band(data, o.energy_fraction), k);
  // The starts run on the coarse band 1..kc (the energy band, at least coarse_harmonics), where
  // an ALS iteration is several times cheaper; the winner is then refined on 1..k.
  // With whitening the band also reaches the last harmonic holding at least band_floor of
  // harmonic 1's energy (at most max_coarse_harmonics): those the weighting lifts.
  const SpectralProblem full = spectral_problem(data, k);
  int kw = 0;
  if (o.whiten > 0.0) {
    const std::vector<double> e = harmonic_energy(full);
    for (int h = 0; h < k && h < o.max_coarse_harmonics; ++h)
      if (e[static_cast<std::size_t>(h)] >= o.band_floor * e[0]) kw = h + 1;
  }
  const int kc = std::min(k, std::max({k0, o.coarse_harmonics, kw}));
  const SpectralProblem p = spectral_problem(data, kc);

  AnechoicFit fit;
  fit.harmonics = k;
  fit.marginal_harmonics = k0;
  fit.coarse_harmonics = kc;

  AlsSettings als;
  als.max_iterations = o.max_iterations;
  als.tolerance = o.tolerance;
  als.reseat_every = o.reseat_every;
  als.threads = o.threads;

  // The starts run on the whitened coarse band (see AnechoicOptions::whiten); their best is
  // mapped back (S(k) / f_k) and refined on the full, unweighted band below.
  const std::vector<double> f = whitening(p, o.whiten);
  CoarseSearch coarse = search_coarse(data, whitened(p, f), k0, o.sources, o, als);
  fit.start_kind = std::move(coarse.start_kind);
  fit.start_vaf = std::move(coarse.start_vaf);
  fit.final_vaf = std::move(coarse.final_vaf);
  fit.marginal_round_vaf = std::move(coarse.marginal_round_vaf);
  fit.best_start = coarse.best_start;
  SpectralState x = std::move(coarse.x);
  for (int h = 0; h < kc; ++h) x.s.col(h) /= f[static_cast<std::size_t>(h)];
  AlsReport report = std::move(coarse.report);
  if (o.whiten > 0.0) {
    // The coarse search's SSE was the weighted one: refine on the unweighted coarse band.
    report = AlsReport{};
    refine(p, x, als, report);
  }
  fit.coarse_vaf = to_vaf(p, report.sse());
  // Full band: the sources' higher harmonics from least squares given the weights and delays,
  // then ALS on all harmonics (history restarts: a different SSE, the full band's).
  const auto lift = [&](const SpectralState& c) {
    SpectralState y = c;
    y.s = Eigen::MatrixXcd::Zero(o.sources, k);
    y.s.leftCols(kc) = c.s;
    if (k > kc) solve_sources(full, y);
    return y;
  };
  // The full band polishes without the periodic and stalled reseats (their exhaustive form is
  // costly with many harmonics); the per-DOF delay multistarts below re-place the delays.
  AlsSettings fine = als;
  fine.max_iterations = o.fine_iterations;
  fine.reseat_every = 0;
  fine.reseat_when_stalled = false;
  if (k > kc) {
    x = lift(x);
    report = AlsReport{};
    refine(full, x, fine, report);
  }
  // Delay re-placement on the full band: every DOF's delays from delay_multistarts random
  // starts, then ALS; repeated while a round lowers the SSE by more than the ALS tolerance.
  fit.multistart_rounds_run = multistart_rounds(full, x, report, o, fine, 0);
  // Never worse than PCA: if the result fits worse than PCA with as many components (the PCA
  // start was not run, or PCA's components use harmonics above the coarse band), the PCA start
  // refined on the full band is tried and taken if better.
  const bool use_pca = o.pca_start && o.sources <= std::min(rows, data.samples - 1);
  if (use_pca) {
    const StackedSvd svd = stacked_svd(data);
    const double pca_vaf = pca_training_vaf(svd, o.sources).back();
    if (to_vaf(full, report.sse()) < pca_vaf) {
      SpectralState y = start_from_model(full, pca_model(svd, o.sources));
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
