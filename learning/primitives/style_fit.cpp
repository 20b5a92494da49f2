#include "primitives/style_fit.h"

#include <cmath>
#include <stdexcept>

#include "anim/synergy_mixing.h"

namespace crowdsynth::learn {
namespace {

// Design matrix of DOF i at `shift`: T x (sources + 1), the delayed sources and a constant.
Eigen::MatrixXd design(const SynergyModel& model, int dof, double shift) {
  const int n = static_cast<int>(model.sources), T = static_cast<int>(model.samples);
  Eigen::MatrixXd a(T, n + 1);
  for (int t = 0; t < T; ++t) {
    for (int j = 0; j < n; ++j)
      a(t, j) = sample_source(model, j, t + shift - model.delays[size_t(dof) * n + size_t(j)]);
    a(t, n) = 1.0;
  }
  return a;
}

struct Solved {
  double sse = 0.0;
  Eigen::MatrixXd coefficients;  // learned x (sources + 1)
};

Solved solve(const SynergyModel& model, const Eigen::MatrixXd& cycle, double shift) {
  const int n = static_cast<int>(model.sources);
  Solved out;
  out.coefficients.resize(cycle.rows(), n + 1);
  for (int i = 0; i < cycle.rows(); ++i) {
    const Eigen::MatrixXd a = design(model, i, shift);
    const Eigen::VectorXd b = cycle.row(i).transpose();
    // Complete orthogonal decomposition: the minimum-norm solution where a source is degenerate.
    const Eigen::VectorXd c = a.completeOrthogonalDecomposition().solve(b);
    out.coefficients.row(i) = c.transpose();
    out.sse += (a * c - b).squaredNorm();
  }
  return out;
}

}  // namespace

StyleFit fit_style_to_model(const SynergyModel& model, const Eigen::MatrixXd& cycle,
                            double shift_step) {
  const int T = static_cast<int>(model.samples), n = static_cast<int>(model.sources);
  if (cycle.rows() != static_cast<Eigen::Index>(model.learned_count()) || cycle.cols() != T)
    throw std::invalid_argument("style fit: the cycle is " + std::to_string(cycle.rows()) + " x " +
                                std::to_string(cycle.cols()) + ", the model needs " +
                                std::to_string(model.learned_count()) + " x " + std::to_string(T));
  if (!(shift_step > 0.0 && shift_step <= 1.0))
    throw std::invalid_argument("style fit: shift_step must be in (0, 1]");
  const int steps = static_cast<int>(std::ceil(T / shift_step));
  double best_shift = 0.0, best_sse = solve(model, cycle, 0.0).sse;
  for (int k = 1; k < steps; ++k) {
    const double s = k * shift_step;
    const double e = solve(model, cycle, s).sse;
    if (e < best_sse) best_sse = e, best_shift = s;
  }
  // Golden-section refinement on [best - step, best + step] (the SSE is smooth in the shift).
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = best_shift - shift_step, hi = best_shift + shift_step;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = solve(model, cycle, x1).sse, f2 = solve(model, cycle, x2).sse;
  for (int it = 0; it < 40 && hi - lo > 1e-7; ++it) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1;
      x1 = hi - g * (hi - lo), f1 = solve(model, cycle, x1).sse;
    } else {
      lo = x1, x1 = x2, f1 = f2;
      x2 = lo + g * (hi - lo), f2 = solve(model, cycle, x2).sse;
    }
  }
  const double refined = f1 < f2 ? x1 : x2;
  const Solved r = solve(model, cycle, refined);
  const Solved& best = r.sse <= best_sse ? r : solve(model, cycle, best_shift);
  StyleFit fit;
  fit.shift = std::fmod(r.sse <= best_sse ? refined : best_shift, double(T));
  if (fit.shift < 0.0) fit.shift += T;
  fit.weights = best.coefficients.leftCols(n);
  fit.means = best.coefficients.col(n);
  const double sst = (cycle.colwise() - cycle.rowwise().mean()).squaredNorm();
  fit.vaf = sst > 0.0 ? 1.0 - best.sse / sst : 0.0;
  return fit;
}

Eigen::MatrixXd style_fit_cycle(const SynergyModel& model, const StyleFit& fit) {
  const int n = static_cast<int>(model.sources);
  Eigen::MatrixXd out(fit.means.size(), model.samples);
  for (int i = 0; i < fit.means.size(); ++i) {
    Eigen::VectorXd c(n + 1);
    c << fit.weights.row(i).transpose(), fit.means[i];
    out.row(i) = (design(model, i, fit.shift) * c).transpose();
  }
  return out;
}

}  // namespace crowdsynth::learn
