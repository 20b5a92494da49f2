#include "demixing/anechoic_marginals.h"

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

// Rounds of the circular regression in solve_phase_derivatives. Single-source starts (no cross
// terms) on 10 synthetic problems: mean VAF 0.62 with 1 round, 0.85 with 4, no change with 12
// (some DOFs then stay in a wrong unwrapping).
constexpr int kUnwrapRounds = 4;

// Per-source constant phase: fit complex weights u_rj, whose phase should be 0 or pi for real
// weights; theta_j = arg(sum_r rho_r u_rj^2) / 2 is the least-squares axis of the u_rj.
void fix_constant_phases(const SpectralProblem& p, SpectralState& x) {
  const int n = x.sources();
  const std::vector<Eigen::MatrixXcd> q = delayed_spectra(p, x);
  Eigen::VectorXcd axis = Eigen::VectorXcd::Zero(n);
  Eigen::MatrixXcd b(n, p.harmonics);
  Eigen::MatrixXcd rhs(n, p.groups);
  for (int i = 0; i < p.dofs; ++i) {
    for (int j = 0; j < n; ++j) b.row(j) = q[static_cast<std::size_t>(j)].row(i);
    const Eigen::MatrixXcd normal = b.conjugate() * b.transpose();
    for (int g = 0; g < p.groups; ++g) {
      rhs.col(g) = b.conjugate() * p.y.row(g * p.dofs + i).transpose();
    }
    const Eigen::MatrixXcd u = normal.completeOrthogonalDecomposition().solve(rhs);
    for (int g = 0; g < p.groups; ++g) {
      axis += p.row_weight[g * p.dofs + i] * u.col(g).cwiseProduct(u.col(g));
    }
  }
  for (int j = 0; j < n; ++j) {
    if (std::abs(axis[j]) > 0.0) x.s.row(j) *= std::polar(1.0, 0.5 * std::arg(axis[j]));
  }
}

// Sources from |S|^2 and the phase derivatives (integrated from phase 0 at harmonic 1).
Eigen::MatrixXcd integrate_phases(const Eigen::MatrixXd& h, const Eigen::MatrixXd& dphi,
                                  int samples, int harmonics) {
  const Eigen::Index n = h.rows();
  Eigen::MatrixXcd s = Eigen::MatrixXcd::Zero(n, harmonics);
  for (Eigen::Index j = 0; j < n; ++j) {
    double phase = 0.0;
    s(j, 0) = std::sqrt(h(j, 0));
    for (Eigen::Index k = 1; k < h.cols(); ++k) {
      phase += 2.0 * std::numbers::pi * dphi(j, k - 1) / samples;
      s(j, k) = std::polar(std::sqrt(h(j, k)), phase);
    }
  }
  return s;
}

}  // namespace

Eigen::MatrixXd solve_phase_derivatives(const SpectralProblem& p, const Eigen::MatrixXcd& cross,
                                        const Eigen::MatrixXd& a, const Eigen::MatrixXd& h,
                                        Eigen::MatrixXd& tau) {
  const int n = static_cast<int>(a.cols());
  const int mids = static_cast<int>(h.cols()) - 1;
  tau = Eigen::MatrixXd::Zero(p.dofs, n);
  if (mids < 1) return Eigen::MatrixXd(n, 0);
  const int dim = n * mids;
  const double to_samples = p.samples / (2.0 * std::numbers::pi);
  // c_rj(k) = A_rj sqrt(H_j(k) H_j(k+1)); measured group delay d_r(k) = arg Q_r(k) T / (2 pi),
  // known only modulo T; the equation's left side is |Q_r(k)| d_r(k).
  Eigen::MatrixXd hmid(n, mids);
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < mids; ++k) hmid(j, k) = std::sqrt(h(j, k) * h(j, k + 1));
  Eigen::MatrixXd mag(p.rows(), mids), measured(p.rows(), mids);
  for (int r = 0; r < p.rows(); ++r) {
    for (int k = 0; k < mids; ++k) {
      mag(r, k) = std::abs(cross(r, k));
      measured(r, k) = std::arg(cross(r, k)) * to_samples;
    }
  }
  const auto coefficients = [&](int r, int k) {
    return Eigen::VectorXd(a.row(r).transpose().cwiseProduct(hmid.col(k)));
  };

  // Least squares for one choice of unwrapped group delays d (rows x mids).
  const auto solve = [&](const Eigen::MatrixXd& d, Eigen::MatrixXd& tau_out) {
    // Per DOF: G(k) = sum_g rho c c^T, v(k) = sum_g rho c |Q| d (blocks of the normal equations).
    const auto dof_blocks = [&](int i, Eigen::MatrixXd& gs, Eigen::VectorXd& hv) {
      gs.setZero(dim, n);
      hv.setZero(dim);
      for (int g = 0; g < p.groups; ++g) {
        const int r = g * p.dofs + i;
        const double rho = p.row_weight[r];
        for (int k = 0; k < mids; ++k) {
          const Eigen::VectorXd c = coefficients(r, k);
          gs.middleRows(k * n, n) += rho * c * c.transpose();
          hv.segment(k * n, n) += rho * mag(r, k) * d(r, k) * c;
        }
      }
    };
    const auto block_sum = [&](const Eigen::MatrixXd& gs, const Eigen::VectorXd& hv,
                               Eigen::MatrixXd& btb, Eigen::VectorXd& bta) {
      btb.setZero(n, n);
      bta.setZero(n);
      for (int k = 0; k < mids; ++k) {
        btb += gs.middleRows(k * n, n);
        bta += hv.segment(k * n, n);
      }
    };
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(dim, dim);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(dim);
    Eigen::MatrixXd gs, btb;
    Eigen::VectorXd hv, bta;
    // Eliminate the delays of each DOF (a Schur complement): tau_i = (B^T B)^+ B^T (C phi - a).
    for (int i = 0; i < p.dofs; ++i) {
      dof_blocks(i, gs, hv);
      block_sum(gs, hv, btb, bta);
      const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> inv(btb);
      for (int k = 0; k < mids; ++k) m.block(k * n, k * n, n, n) += gs.middleRows(k * n, n);
      m -= gs * inv.solve(gs.transpose());
      rhs += hv - gs * inv.solve(bta);
    }
    // Gauge: phi'_j + c, tau_ij + c leave (2) unchanged, so M is singular along the all-ones
    // vector of each source; adding mu 1_j 1_j^T selects the solution with sum_k phi'_j(k) = 0
    // without biasing the others (rhs is orthogonal to 1_j). A 1e-12 relative ridge guards
    // other degeneracies (a source with no power at some harmonic).
    const double mu = m.trace() > 0.0 ? m.trace() / dim : 1.0;
    for (int j = 0; j < n; ++j)
      for (int k1 = 0; k1 < mids; ++k1)
        for (int k2 = 0; k2 < mids; ++k2) m(k1 * n + j, k2 * n + j) += mu;
    m.diagonal().array() += 1e-12 * mu;
    const Eigen::VectorXd phi = m.ldlt().solve(rhs);
    tau_out.resize(p.dofs, n);
    for (int i = 0; i < p.dofs; ++i) {
      dof_blocks(i, gs, hv);
      block_sum(gs, hv, btb, bta);
      tau_out.row(i) =
          btb.completeOrthogonalDecomposition().solve(gs.transpose() * phi - bta).transpose();
    }
    Eigen::MatrixXd dphi(n, mids);
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < mids; ++k) dphi(j, k) = phi[k * n + j];
    return dphi;
  };
  // The model's group delay of row r at k + 1/2: the c-weighted mean of phi'_j - tau_ij.
  const auto predicted = [&](const Eigen::MatrixXd& dphi, const Eigen::MatrixXd& t, int r, int k) {
    const Eigen::VectorXd c = coefficients(r, k);
    const double total = c.sum();
    if (!(total > 0.0)) return 0.0;
    double acc = 0.0;
    for (int j = 0; j < n; ++j) acc += c[j] * (dphi(j, k) - t(r % p.dofs, j));
    return acc / total;
  };
  // Residual of (2) with every measured delay wrapped to the nearest copy of the prediction:
  // invariant to the unknown multiples of T, so rounds can be compared.
  const auto circular_residual = [&](const Eigen::MatrixXd& dphi, const Eigen::MatrixXd& t) {
    double e = 0.0;
    for (int r = 0; r < p.rows(); ++r) {
      for (int k = 0; k < mids; ++k) {
        const double pred = predicted(dphi, t, r, k);
        const double c = coefficients(r, k).sum();
        const double diff =
            mag(r, k) * wrap_delay(measured(r, k) - pred, p.samples) + (mag(r, k) - c) * pred;
        e += p.row_weight[r] * diff * diff;
      }
    }
    return e;
  };
  // Round 1 takes the measured delays as they are (in (-T/2, T/2]); later rounds unwrap each
  // one to the copy nearest the current prediction and solve again (circular regression).
  Eigen::MatrixXd d = measured;
  Eigen::MatrixXd best_dphi = solve(d, tau), t;
  double best = circular_residual(best_dphi, tau);
  Eigen::MatrixXd dphi = best_dphi;
  t = tau;
  for (int round = 1; round < kUnwrapRounds; ++round) {
    for (int r = 0; r < p.rows(); ++r) {
      for (int k = 0; k < mids; ++k) {
        const double pred = predicted(dphi, t, r, k);
        d(r, k) = pred + wrap_delay(measured(r, k) - pred, p.samples);
      }
    }
    dphi = solve(d, t);
    const double e = circular_residual(dphi, t);
    if (e < best) {
      best = e;
      best_dphi = dphi;
      tau = t;
    }
  }
  return best_dphi;
}

MarginalStart start_from_marginals(const SpectralProblem& p, const MarginalSettings& settings,
                                   std::uint64_t seed, std::uint64_t stream) {
  const int n = settings.sources;
  const int k0 = settings.harmonics;
  if (n < 1 || n > p.rows()) throw std::invalid_argument("marginals: sources must be 1..rows");
  if (k0 < 1 || k0 > p.harmonics) {
    throw std::invalid_argument("marginals: harmonics must be 1..problem harmonics");
  }
  const Eigen::MatrixXcd y0 = p.y.leftCols(k0);
  Eigen::MatrixXd power = y0.cwiseAbs2();
  Eigen::MatrixXcd cross(p.rows(), std::max(k0 - 1, 0));
  for (int k = 0; k + 1 < k0; ++k) cross.col(k) = y0.col(k + 1).cwiseProduct(y0.col(k).conjugate());

  SeededRandom rng(seed, stream);
  // Random start for |S|^2 in [0.05, 1.05): positive so that no component starts dead.
  Eigen::MatrixXd h_start(n, k0);
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < k0; ++k) h_start(j, k) = 0.05 + rng.uniform();
  NmfResult nmf =
      nonnegative_factorization(power, p.row_weight, h_start, Eigen::MatrixXd(), settings.nmf);

  MarginalStart out;
  SpectralState x;
  for (int round = 0; round < std::max(settings.rounds, 1); ++round) {
    const Eigen::MatrixXd dphi = solve_phase_derivatives(p, cross, nmf.a, nmf.h, x.tau);
    x.s = integrate_phases(nmf.h, dphi, p.samples, p.harmonics);
    x.w = Eigen::MatrixXd::Zero(p.rows(), n);
    fix_constant_phases(p, x);
    solve_weights(p, x);
    const double sse = spectral_sse(p, x);
    out.sse_per_round.push_back(sse);
    if (round == 0 || sse < out.sse) {
      out.sse = sse;
      out.state = x;
    }
    if (round + 1 >= settings.rounds) break;
    // Cross terms between sources predicted by the current estimate, removed from (1) and (2).
    const std::vector<Eigen::MatrixXcd> q = delayed_spectra(p, x);
    Eigen::MatrixXcd total = Eigen::MatrixXcd::Zero(p.rows(), k0);
    Eigen::MatrixXd self_power = Eigen::MatrixXd::Zero(p.rows(), k0);
    Eigen::MatrixXcd self_cross = Eigen::MatrixXcd::Zero(p.rows(), std::max(k0 - 1, 0));
    for (int g = 0; g < p.groups; ++g) {
      for (int j = 0; j < n; ++j) {
        const Eigen::MatrixXcd z = x.w.col(j).segment(g * p.dofs, p.dofs).asDiagonal() *
                                   q[static_cast<std::size_t>(j)].leftCols(k0);
        total.middleRows(g * p.dofs, p.dofs) += z;
        self_power.middleRows(g * p.dofs, p.dofs) += z.cwiseAbs2();
        for (int k = 0; k + 1 < k0; ++k) {
          self_cross.col(k).segment(g * p.dofs, p.dofs) +=
              z.col(k + 1).cwiseProduct(z.col(k).conjugate());
        }
      }
    }
    power = (y0.cwiseAbs2() - (total.cwiseAbs2() - self_power)).cwiseMax(0.0);
    for (int k = 0; k + 1 < k0; ++k) {
      cross.col(k) = y0.col(k + 1).cwiseProduct(y0.col(k).conjugate()) -
                     (total.col(k + 1).cwiseProduct(total.col(k).conjugate()) - self_cross.col(k));
    }
    const double floor = 1e-12 * std::max(power.maxCoeff(), 1e-300);
    const Eigen::MatrixXd a_start = x.w.cwiseAbs2().cwiseMax(floor);
    const Eigen::MatrixXd h_warm = x.s.leftCols(k0).cwiseAbs2().cwiseMax(floor);
    nmf = nonnegative_factorization(power, p.row_weight, h_warm, a_start, settings.nmf);
  }
  return out;
}

}  // namespace crowdsynth::learn
