#include "demixing/delay_search.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "demixing/spectrum.h"

namespace crowdsynth::learn {

namespace {

using cd = std::complex<double>;

// Delay grid: L points per cycle, L = the smallest power of two >= 8 K (K = highest harmonic),
// at most 2T (half samples). The gain is a ratio of trigonometric polynomials of degree <= 2K,
// whose maxima lie at least T / (4K) apart, i.e. >= 2 grid steps, so the grid maximum lies in
// the basin of the best one and Newton steps confined to +-1 grid step reach it.
constexpr int kGridPerHarmonic = 8;
constexpr int kMaxOversampling = 2;

int grid_length(int harmonics, int samples) {
  int l = 16;
  while (l < kGridPerHarmonic * harmonics) l *= 2;
  return std::max(std::min(l, kMaxOversampling * samples), 2 * harmonics + 2);
}
// Newton steps: quadratic convergence from within a grid step; 8 reach ~1e-12 samples.
constexpr int kNewtonSteps = 8;
// A delayed source whose part outside the span of the others is below 1e-12 of its energy adds
// no new direction (round-off level of the Gram-Schmidt below).
constexpr double kSpanTolerance = 1e-12;

double real_dot(const Eigen::RowVectorXcd& a, const Eigen::RowVectorXcd& b) {
  return (a.conjugate().cwiseProduct(b)).sum().real();
}

Eigen::RowVectorXcd delayed(const DofSpectra& d, int j, double tau) {
  const int kk = static_cast<int>(d.s.cols());
  Eigen::RowVectorXcd a(kk);
  const cd step = std::polar(1.0, -2.0 * std::numbers::pi * tau / d.samples);
  cd f = step;
  for (int k = 0; k < kk; ++k) {
    a[k] = f * d.s(j, k);
    f *= step;
  }
  return a;
}

struct GainDerivatives {
  double g = 0.0, dg = 0.0, d2g = 0.0;
};

// gain(tau) = N / D, N = sum_g rho c_g^2, D = |S_j|^2 - sum_m d_m^2, with c, d the correlation
// rows of v (groups first) and their first two derivatives.
GainDerivatives gain_at(const Eigen::MatrixXcd& v, const Eigen::VectorXd& rho, double sigma2,
                        double tau, int samples) {
  const int groups = static_cast<int>(rho.size());
  const int kk = static_cast<int>(v.cols());
  const double w1 = 2.0 * std::numbers::pi / samples;
  // e^{-i w_k tau} for k = 1..K by recurrence, shared by all rows.
  thread_local Eigen::VectorXcd e;
  e.resize(kk);
  const cd step = std::polar(1.0, -w1 * tau);
  cd f = step;
  for (int k = 0; k < kk; ++k) {
    e[k] = f;
    f *= step;
  }
  double n0 = 0.0, n1 = 0.0, n2 = 0.0, d0 = sigma2, d1 = 0.0, d2 = 0.0;
  for (Eigen::Index r = 0; r < v.rows(); ++r) {
    double c = 0.0, c1 = 0.0, c2 = 0.0;
    for (int k = 0; k < kk; ++k) {
      const double w = w1 * (k + 1);
      const cd a = v(r, k) * e[k];
      c += a.real();
      c1 += w * a.imag();
      c2 -= w * w * a.real();
    }
    if (r < groups) {
      n0 += rho[r] * c * c;
      n1 += 2.0 * rho[r] * c * c1;
      n2 += 2.0 * rho[r] * (c1 * c1 + c * c2);
    } else {
      d0 -= c * c;
      d1 -= 2.0 * c * c1;
      d2 -= 2.0 * (c1 * c1 + c * c2);
    }
  }
  GainDerivatives out;
  if (!(d0 > kSpanTolerance * sigma2)) return out;
  out.g = n0 / d0;
  out.dg = (n1 - out.g * d1) / d0;
  out.d2g = (n2 - 2.0 * out.dg * d1 - out.g * d2) / d0;
  return out;
}

}  // namespace

DofSpectra dof_spectra(const SpectralProblem& p, const SpectralState& x, int i) {
  DofSpectra d;
  d.y.resize(p.groups, p.harmonics);
  d.rho.resize(p.groups);
  for (int g = 0; g < p.groups; ++g) {
    d.y.row(g) = p.y.row(g * p.dofs + i);
    d.rho[g] = p.row_weight[g * p.dofs + i];
  }
  d.s = x.s;
  d.samples = p.samples;
  return d;
}

DelayChoice best_delay(const DofSpectra& d, const Eigen::VectorXd& tau, int j,
                       const std::vector<int>& others, bool refine, double* current,
                       std::vector<DelayChoice>* peaks, int max_peaks) {
  const int kk = static_cast<int>(d.s.cols());
  const int groups = static_cast<int>(d.y.rows());
  const int grid = grid_length(kk, d.samples);
  const double step_samples = static_cast<double>(d.samples) / grid;
  const double sigma2 = d.s.row(j).squaredNorm();
  DelayChoice out;
  if (current) *current = 0.0;
  if (peaks) peaks->clear();
  if (!(sigma2 > 0.0)) return out;
  // Orthonormal basis of the other delayed sources (Gram-Schmidt in the real inner product).
  std::vector<Eigen::RowVectorXcd> basis;
  for (int l : others) {
    Eigen::RowVectorXcd u = delayed(d, l, tau[l]);
    const double norm0 = u.squaredNorm();
    for (const Eigen::RowVectorXcd& b : basis) u -= real_dot(b, u) * b;
    const double norm = u.squaredNorm();
    if (norm > kSpanTolerance * norm0 && norm > 0.0) basis.push_back(u / std::sqrt(norm));
  }
  // Correlation spectra V = conj(.) S_j of the projected data and of the basis.
  const int rows = groups + static_cast<int>(basis.size());
  Eigen::MatrixXcd v(rows, kk);
  for (int g = 0; g < groups; ++g) {
    Eigen::RowVectorXcd y = d.y.row(g);
    for (const Eigen::RowVectorXcd& b : basis) y -= real_dot(b, y) * b;
    v.row(g) = y.conjugate().cwiseProduct(d.s.row(j));
  }
  for (std::size_t m = 0; m < basis.size(); ++m) {
    v.row(groups + static_cast<Eigen::Index>(m)) = basis[m].conjugate().cwiseProduct(d.s.row(j));
  }
  const GainDerivatives at_current = gain_at(v, d.rho, sigma2, tau[j], d.samples);
  if (current) *current = at_current.g;
  // Re sum_k V(k) e^{-i 2 pi k m / L} (tau = m T / L) for all m: rows_from_spectra gives
  // (1/L)(H0 + 2 Re sum H(k) e^{+i...}), hence H = conj(V) L / 2.
  Eigen::MatrixXcd half = Eigen::MatrixXcd::Zero(rows, grid / 2 + 1);
  half.middleCols(1, kk) = v.conjugate() * (0.5 * grid);
  const Eigen::MatrixXd corr = rows_from_spectra(half, grid);
  Eigen::VectorXd gains(grid);
  int best_m = 0;
  for (int m = 0; m < grid; ++m) {
    double num = 0.0, den = sigma2;
    for (int g = 0; g < groups; ++g) num += d.rho[g] * corr(g, m) * corr(g, m);
    for (int r = groups; r < rows; ++r) den -= corr(r, m) * corr(r, m);
    gains[m] = den > kSpanTolerance * sigma2 ? num / den : 0.0;
    if (gains[m] > gains[best_m]) best_m = m;
  }
  if (peaks) {
    for (int m = 0; m < grid; ++m) {
      if (gains[m] > gains[(m + grid - 1) % grid] && gains[m] >= gains[(m + 1) % grid]) {
        peaks->push_back({m * step_samples, gains[m]});
      }
    }
    std::stable_sort(peaks->begin(), peaks->end(),
                     [](const DelayChoice& a, const DelayChoice& b) { return a.gain > b.gain; });
    if (static_cast<int>(peaks->size()) > max_peaks)
      peaks->resize(static_cast<std::size_t>(max_peaks));
  }
  const double h = step_samples;
  double centre = best_m * step_samples;
  GainDerivatives cur;
  // When the current delay is within a grid step of the grid maximum and at least as good, it
  // is the better start (it is usually already converged from the previous iteration).
  const double offset = wrap_delay(tau[j] - centre, d.samples);
  if (std::abs(offset) <= h && at_current.g >= gains[best_m]) {
    centre += offset;
    cur = at_current;
  } else {
    cur = gain_at(v, d.rho, sigma2, centre, d.samples);
  }
  out.tau = centre;
  out.gain = cur.g;
  if (!refine) return out;
  // Safeguarded Newton: steps confined to +-1 grid step of the start, accepted only if the gain
  // rises (else halved); stops below 1e-10 samples.
  for (int it = 0; it < kNewtonSteps; ++it) {
    double step = cur.d2g < 0.0 ? -cur.dg / cur.d2g : (cur.dg > 0.0 ? 0.25 * h : -0.25 * h);
    if (!std::isfinite(step) || std::abs(step) < 1e-10) break;
    bool moved = false;
    for (int halving = 0; halving < 4; ++halving, step *= 0.5) {
      const double next = std::clamp(out.tau + step, centre - h, centre + h);
      const GainDerivatives trial = gain_at(v, d.rho, sigma2, next, d.samples);
      if (trial.g > cur.g) {
        out.tau = next;
        cur = trial;
        moved = true;
        break;
      }
    }
    if (!moved) break;
  }
  out.gain = cur.g;
  return out;
}

Eigen::MatrixXd dof_weights(const DofSpectra& d, const Eigen::VectorXd& tau) {
  const int n = static_cast<int>(d.s.rows());
  Eigen::MatrixXcd b(n, d.s.cols());
  for (int j = 0; j < n; ++j) b.row(j) = delayed(d, j, tau[j]);
  const Eigen::MatrixXd normal = (b.conjugate() * b.transpose()).real();
  const Eigen::MatrixXd rhs = (b.conjugate() * d.y.transpose()).real();  // n x groups
  return normal.completeOrthogonalDecomposition().solve(rhs).transpose();
}

double dof_residual(const DofSpectra& d, const Eigen::VectorXd& tau) {
  const int n = static_cast<int>(d.s.rows());
  Eigen::MatrixXcd b(n, d.s.cols());
  for (int j = 0; j < n; ++j) b.row(j) = delayed(d, j, tau[j]);
  const Eigen::MatrixXd normal = (b.conjugate() * b.transpose()).real();
  const Eigen::MatrixXd rhs = (b.conjugate() * d.y.transpose()).real();
  const Eigen::MatrixXd w = normal.completeOrthogonalDecomposition().solve(rhs);  // n x groups
  const Eigen::MatrixXcd e = d.y - w.transpose().cast<cd>() * b;
  return (e.rowwise().squaredNorm().array() * d.rho.array()).sum();
}

bool polish_delays(const DofSpectra& d, Eigen::VectorXd& tau, bool refine, int max_passes) {
  const int n = static_cast<int>(d.s.rows());
  bool any = false;
  for (int pass = 0; pass < max_passes; ++pass) {
    bool moved = false;
    for (int j = 0; j < n; ++j) {
      std::vector<int> others;
      for (int l = 0; l < n; ++l)
        if (l != j) others.push_back(l);
      double now = 0.0;
      const DelayChoice c = best_delay(d, tau, j, others, refine, &now);
      // A move must gain more than round-off (1e-12 relative) so that passes terminate.
      if (c.gain > now + 1e-12 * std::abs(now)) {
        tau[j] = c.tau;
        moved = true;
      }
    }
    any = any || moved;
    if (!moved) break;
  }
  return any;
}

Eigen::VectorXd reseat_dof(const DofSpectra& d, int branches, double* residual) {
  const int n = static_cast<int>(d.s.rows());
  // Coordinate passes per start: grid-only, at most 6 (measured: 2-3 reach a fixed point).
  constexpr int kPasses = 6;
  Eigen::VectorXd best_tau = Eigen::VectorXd::Zero(n);
  double best = -1.0;
  for (int first = 0; first < n; ++first) {
    std::vector<DelayChoice> starts;
    if (branches > 0) {
      best_delay(d, Eigen::VectorXd::Zero(n), first, {}, false, nullptr, &starts, branches);
    } else {
      // Exhaustive: every grid point (whole samples) for the first source.
      for (int m = 0; m < d.samples; ++m) starts.push_back({static_cast<double>(m), 0.0});
    }
    for (const DelayChoice& start : starts) {
      Eigen::VectorXd tau = Eigen::VectorXd::Zero(n);
      tau[first] = start.tau;
      std::vector<int> chosen{first};
      std::vector<bool> used(static_cast<std::size_t>(n), false);
      used[static_cast<std::size_t>(first)] = true;
      for (int stage = 1; stage < n; ++stage) {
        int pick = -1;
        DelayChoice pick_choice;
        for (int j = 0; j < n; ++j) {
          if (used[static_cast<std::size_t>(j)]) continue;
          const DelayChoice c = best_delay(d, tau, j, chosen, false);
          if (pick < 0 || c.gain > pick_choice.gain) {
            pick = j;
            pick_choice = c;
          }
        }
        used[static_cast<std::size_t>(pick)] = true;
        chosen.push_back(pick);
        tau[pick] = pick_choice.tau;
      }
      polish_delays(d, tau, false, kPasses);
      const double e = dof_residual(d, tau);
      if (best < 0.0 || e < best) {
        best = e;
        best_tau = tau;
      }
    }
  }
  polish_delays(d, best_tau, true, kPasses);
  if (residual) *residual = dof_residual(d, best_tau);
  return best_tau;
}

}  // namespace crowdsynth::learn
