#include "demixing/spectral_problem.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include "demixing/spectrum.h"

namespace crowdsynth::learn {

int max_harmonic(int samples) {
  return (samples - 1) / 2;
}

namespace {
// Time-domain energy of each harmonic of a half spectrum: 2|X|^2/T, Nyquist |X|^2/T.
Eigen::VectorXd harmonic_energy(const GroupMeans& data, const Eigen::MatrixXcd& spec) {
  const int t_len = data.samples;
  Eigen::VectorXd e = Eigen::VectorXd::Zero(spec.cols());
  for (Eigen::Index k = 1; k < spec.cols(); ++k) {
    const double factor = (2 * k == t_len) ? 1.0 / t_len : 2.0 / t_len;
    for (int g = 0; g < data.groups; ++g) {
      for (int i = 0; i < data.dofs; ++i) {
        e[k] += factor * data.trial_count[g] * std::norm(spec(g * data.dofs + i, k));
      }
    }
  }
  return e;
}
}  // namespace

int energy_band(const GroupMeans& data, double fraction) {
  if (!(fraction > 0.0 && fraction <= 1.0)) {
    throw std::invalid_argument("energy_band: fraction must be in (0, 1]");
  }
  const Eigen::VectorXd e = harmonic_energy(data, row_spectra(data.cycles));
  const double total = e.sum();
  const int k_max = max_harmonic(data.samples);
  if (total <= 0.0) return 1;
  double acc = 0.0;
  for (int k = 1; k <= k_max; ++k) {
    acc += e[k];
    if (acc >= fraction * total) return k;
  }
  return k_max;
}

SpectralProblem spectral_problem(const GroupMeans& data, int harmonics) {
  if (harmonics < 1 || harmonics > max_harmonic(data.samples)) {
    throw std::invalid_argument("spectral_problem: harmonics must be in 1..floor((T-1)/2)");
  }
  SpectralProblem p;
  p.dofs = data.dofs;
  p.groups = data.groups;
  p.samples = data.samples;
  p.harmonics = harmonics;
  const Eigen::MatrixXcd spec = row_spectra(data.cycles);
  p.y = spec.middleCols(1, harmonics);
  p.row_weight.resize(p.rows());
  p.means.resize(p.dofs, p.groups);
  for (int g = 0; g < p.groups; ++g) {
    for (int i = 0; i < p.dofs; ++i) {
      p.row_weight[g * p.dofs + i] = data.trial_count[g];
      p.means(i, g) = data.cycles.row(g * p.dofs + i).mean();
    }
  }
  const Eigen::VectorXd e = harmonic_energy(data, spec);
  p.constant_sse = data.within_sse + e.tail(e.size() - 1 - harmonics).sum();
  p.sst = data.sst;
  return p;
}

std::vector<Eigen::MatrixXcd> delayed_spectra(const SpectralProblem& p, const SpectralState& x) {
  const int n = x.sources();
  const int kk = p.harmonics;
  std::vector<Eigen::MatrixXcd> out(static_cast<std::size_t>(n), Eigen::MatrixXcd(p.dofs, kk));
  for (int j = 0; j < n; ++j) {
    Eigen::MatrixXcd& q = out[static_cast<std::size_t>(j)];
    for (int i = 0; i < p.dofs; ++i) {
      // exp(-i w_1 tau)^k by recurrence: relative error ~k * 1e-16, far below any tolerance.
      const std::complex<double> step =
          std::polar(1.0, -2.0 * std::numbers::pi * x.tau(i, j) / p.samples);
      std::complex<double> f = step;
      for (int k = 0; k < kk; ++k) {
        q(i, k) = f * x.s(j, k);
        f *= step;
      }
    }
  }
  return out;
}

Eigen::MatrixXcd model_spectra(const SpectralProblem& p, const SpectralState& x) {
  Eigen::MatrixXcd m = Eigen::MatrixXcd::Zero(p.rows(), p.harmonics);
  const int n = x.sources();
  for (int i = 0; i < p.dofs; ++i) {
    for (int j = 0; j < n; ++j) {
      // exp(-i w_1 tau)^k by recurrence (relative error ~k * 1e-16).
      const std::complex<double> step =
          std::polar(1.0, -2.0 * std::numbers::pi * x.tau(i, j) / p.samples);
      std::complex<double> f = step;
      for (int k = 0; k < p.harmonics; ++k) {
        const std::complex<double> a = f * x.s(j, k);
        for (int g = 0; g < p.groups; ++g) m(g * p.dofs + i, k) += x.w(g * p.dofs + i, j) * a;
        f *= step;
      }
    }
  }
  return m;
}

double spectral_sse(const SpectralProblem& p, const SpectralState& x) {
  const Eigen::MatrixXcd m = model_spectra(p, x);
  double weighted = 0.0;
  for (int k = 0; k < p.harmonics; ++k)
    for (int r = 0; r < p.rows(); ++r) weighted += p.row_weight[r] * std::norm(p.y(r, k) - m(r, k));
  return p.constant_sse + 2.0 / p.samples * weighted;
}

double wrap_delay(double tau, int samples) {
  const double t = static_cast<double>(samples);
  double r = std::fmod(tau, t);
  if (r > 0.5 * t) r -= t;
  if (r <= -0.5 * t) r += t;
  return r;
}

MixtureModel to_mixture_model(const SpectralProblem& p, const SpectralState& x) {
  const int n = x.sources();
  MixtureModel m;
  m.samples = p.samples;
  Eigen::MatrixXcd half = Eigen::MatrixXcd::Zero(n, p.harmonics + 1);
  half.rightCols(p.harmonics) = x.s;
  m.sources = rows_from_spectra(half, p.samples);
  m.delays = x.tau;
  m.means = p.means;
  m.weights.resize(static_cast<std::size_t>(p.groups));
  for (int g = 0; g < p.groups; ++g) {
    m.weights[static_cast<std::size_t>(g)] = x.w.middleRows(g * p.dofs, p.dofs);
  }
  return m;
}

SpectralState spectral_sources(const SpectralProblem& p, const MixtureModel& model) {
  validate_model(model);
  if (model.samples != p.samples || model.dof_count() != p.dofs) {
    throw std::invalid_argument("spectral_sources: model and data differ in T or DOF count");
  }
  SpectralState x;
  x.s = row_spectra(model.sources).middleCols(1, p.harmonics);
  x.tau = model.delays;
  return x;
}

std::vector<double> harmonic_energy(const SpectralProblem& p) {
  std::vector<double> e(static_cast<std::size_t>(p.harmonics), 0.0);
  for (int k = 0; k < p.harmonics; ++k)
    for (int r = 0; r < p.rows(); ++r)
      e[static_cast<std::size_t>(k)] += p.row_weight[r] * std::norm(p.y(r, k));
  return e;
}

std::vector<double> whitening(const SpectralProblem& p, double exponent) {
  std::vector<double> f(static_cast<std::size_t>(p.harmonics), 1.0);
  if (exponent <= 0.0) return f;
  const std::vector<double> e = harmonic_energy(p);
  for (std::size_t k = 0; k < f.size(); ++k)
    if (e[k] > 0.0 && e[0] > 0.0) f[k] = std::min(1e3, std::pow(e[0] / e[k], 0.5 * exponent));
  return f;
}

SpectralProblem whitened(const SpectralProblem& p, const std::vector<double>& f) {
  SpectralProblem w = p;
  const std::vector<double> e = harmonic_energy(p);
  double before = 0.0;
  double after = 0.0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    w.y.col(static_cast<Eigen::Index>(k)) *= f[k];
    before += e[k];
    after += e[k] * f[k] * f[k];
  }
  w.sst = p.sst + 2.0 / p.samples * (after - before);
  return w;
}

}  // namespace crowdsynth::learn
