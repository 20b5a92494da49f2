#include "demixing/fastica.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "demixing/pca.h"
#include "demixing/seeded_random.h"

namespace crowdsynth::learn {

namespace {

// (W W^T)^{-1/2} W: the nearest orthogonal matrix (symmetric decorrelation).
Eigen::MatrixXd symmetric_decorrelation(const Eigen::MatrixXd& w) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(w * w.transpose());
  const Eigen::VectorXd inv_sqrt = es.eigenvalues().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  return es.eigenvectors() * inv_sqrt.asDiagonal() * es.eigenvectors().transpose() * w;
}

}  // namespace

FastIcaFit fit_fastica(const TrialSet& trials, int n, const FastIcaOptions& options) {
  const StackedSvd svd = stacked_svd(trials);
  const GroupMeans& gm = svd.data;
  // Rank threshold 1e-12 relative: far above double rounding of an SVD (~1e-15), far below any
  // real component.
  Eigen::Index rank = 0;
  while (rank < svd.sigma.size() && svd.sigma[rank] > 1e-12 * svd.sigma[0]) ++rank;
  if (rank > gm.samples - 1) rank = gm.samples - 1;
  if (n < 1 || n > rank) {
    throw std::invalid_argument("fastica: " + std::to_string(n) +
                                " sources requested, the data have rank " + std::to_string(rank));
  }
  const int t_len = gm.samples;
  const double sqrt_t = std::sqrt(static_cast<double>(t_len));
  // White data: z = sqrt(T) V_n^T, so z z^T / T = I.
  const Eigen::MatrixXd z = sqrt_t * svd.v.leftCols(n).transpose();

  SeededRandom rng(options.seed, 0);
  Eigen::MatrixXd w(n, n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) w(a, b) = rng.normal();
  w = symmetric_decorrelation(w);

  FastIcaFit fit;
  for (int it = 0; it < options.max_iterations; ++it) {
    const Eigen::MatrixXd u = w * z;  // n x T
    const Eigen::MatrixXd g = u.array().tanh().matrix();
    const Eigen::VectorXd g_prime_mean = (1.0 - g.array().square()).rowwise().mean();
    Eigen::MatrixXd w_new = g * z.transpose() / t_len - g_prime_mean.asDiagonal() * w;
    w_new = symmetric_decorrelation(w_new);
    const double change =
        ((w_new * w.transpose()).diagonal().cwiseAbs().array() - 1.0).abs().maxCoeff();
    w = w_new;
    fit.iterations = it + 1;
    if (change < options.tolerance) {
      fit.converged = true;
      break;
    }
  }

  MixtureModel& m = fit.model;
  m.samples = t_len;
  m.sources = w * z;  // unit variance, zero mean (z's rows are)
  m.delays = Eigen::MatrixXd::Zero(gm.dofs, n);
  m.means = svd.means;
  // Mixing: x_c = U_n S_n V_n^T / sqrt(n_g) = (U_n S_n W^T / sqrt(T n_g)) s.
  const Eigen::MatrixXd mixing =
      svd.u.leftCols(n) * svd.sigma.head(n).asDiagonal() * w.transpose() / sqrt_t;
  m.weights.resize(static_cast<std::size_t>(gm.groups));
  for (int g = 0; g < gm.groups; ++g) {
    m.weights[static_cast<std::size_t>(g)] =
        mixing.middleRows(static_cast<Eigen::Index>(g) * gm.dofs, gm.dofs) /
        std::sqrt(gm.trial_count[g]);
  }
  canonicalize_sources(m, gm.trial_count);
  return fit;
}

}  // namespace crowdsynth::learn
