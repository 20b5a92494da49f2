#include "demixing/nmf.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace crowdsynth::learn {

namespace {

// Floor that keeps HALS from locking a factor at exactly zero (Cichocki & Phan use 1e-16 in
// units of the data; relative here).
constexpr double kFloor = 1e-16;

double weighted_error(const Eigen::MatrixXd& p, const Eigen::VectorXd& rho,
                      const Eigen::MatrixXd& a, const Eigen::MatrixXd& h) {
  return ((p - a * h).rowwise().squaredNorm().array() * rho.array()).sum();
}

// One HALS sweep over the columns of A (row weights cancel per row).
void update_a(const Eigen::MatrixXd& p, const Eigen::MatrixXd& h, Eigen::MatrixXd& a,
              double floor) {
  const Eigen::MatrixXd ph = p * h.transpose();  // rows x n
  const Eigen::MatrixXd hh = h * h.transpose();  // n x n
  for (Eigen::Index j = 0; j < a.cols(); ++j) {
    if (hh(j, j) <= 0.0) continue;
    a.col(j) = (a.col(j) + (ph.col(j) - a * hh.col(j)) / hh(j, j)).cwiseMax(floor);
  }
}

void update_h(const Eigen::MatrixXd& p, const Eigen::VectorXd& rho, const Eigen::MatrixXd& a,
              Eigen::MatrixXd& h, double floor) {
  const Eigen::MatrixXd ra = rho.asDiagonal() * a;  // rows x n
  const Eigen::MatrixXd ap = ra.transpose() * p;    // n x K
  const Eigen::MatrixXd aa = ra.transpose() * a;    // n x n
  for (Eigen::Index j = 0; j < h.rows(); ++j) {
    if (aa(j, j) <= 0.0) continue;
    h.row(j) = (h.row(j) + (ap.row(j) - aa.row(j) * h) / aa(j, j)).cwiseMax(floor);
  }
}

}  // namespace

NmfResult nonnegative_factorization(const Eigen::MatrixXd& p, const Eigen::VectorXd& row_weight,
                                    const Eigen::MatrixXd& h_start, const Eigen::MatrixXd& a_start,
                                    const NmfOptions& options) {
  const Eigen::Index n = h_start.rows();
  if (n < 1) throw std::invalid_argument("nmf: no components");
  if (h_start.cols() != p.cols()) throw std::invalid_argument("nmf: H must be n x K");
  if (row_weight.size() != p.rows()) throw std::invalid_argument("nmf: one weight per row");
  if ((p.array() < 0.0).any() || (h_start.array() < 0.0).any() ||
      (row_weight.array() <= 0.0).any()) {
    throw std::invalid_argument("nmf: negative data, start or weight");
  }
  if (a_start.size() != 0 && (a_start.rows() != p.rows() || a_start.cols() != n)) {
    throw std::invalid_argument("nmf: A start must be rows x n");
  }
  NmfResult r;
  r.h = h_start;
  const double scale = p.size() ? p.maxCoeff() : 0.0;
  const double floor = kFloor * (scale > 0.0 ? scale : 1.0);
  if (a_start.size() != 0) {
    r.a = a_start;
  } else {
    // Start A from H: a few sweeps from a flat A whose product matches P's mean level.
    const double hmean = r.h.mean();
    const double level = (hmean > 0.0 && n > 0) ? p.mean() / (hmean * n) : 1.0;
    r.a = Eigen::MatrixXd::Constant(p.rows(), n, std::max(level, floor));
    for (int s = 0; s < 3; ++s) update_a(p, r.h, r.a, floor);
  }
  double previous = weighted_error(p, row_weight, r.a, r.h);
  const double total =
      std::max((p.rowwise().squaredNorm().array() * row_weight.array()).sum(), 1e-300);
  for (int it = 0; it < options.iterations; ++it) {
    update_h(p, row_weight, r.a, r.h, floor);
    update_a(p, r.h, r.a, floor);
    // Balance the scale of each component (A_j H_j is unchanged) so neither factor drifts.
    for (Eigen::Index j = 0; j < n; ++j) {
      const double na = r.a.col(j).norm();
      const double nh = r.h.row(j).norm();
      if (na > 0.0 && nh > 0.0) {
        const double s = std::sqrt(nh / na);
        r.a.col(j) *= s;
        r.h.row(j) /= s;
      }
    }
    const double e = weighted_error(p, row_weight, r.a, r.h);
    r.iterations = it + 1;
    const bool done = previous - e < options.tolerance * total;
    previous = e;
    if (done) break;
  }
  r.error = previous;
  return r;
}

}  // namespace crowdsynth::learn
