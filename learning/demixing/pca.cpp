#include "demixing/pca.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace crowdsynth::learn {

StackedSvd stacked_svd(const TrialSet& trials) {
  return stacked_svd(group_means(trials));
}

StackedSvd stacked_svd(const GroupMeans& data) {
  StackedSvd out;
  out.data = data;
  const GroupMeans& gm = out.data;
  const int d = gm.dofs;
  out.means.resize(d, gm.groups);
  Eigen::MatrixXd centred = gm.cycles;
  for (int g = 0; g < gm.groups; ++g) {
    const double scale = std::sqrt(gm.trial_count[g]);
    for (int i = 0; i < d; ++i) {
      const Eigen::Index r = static_cast<Eigen::Index>(g) * d + i;
      const double mean = gm.cycles.row(r).mean();
      out.means(i, g) = mean;
      centred.row(r) = (centred.row(r).array() - mean) * scale;
    }
  }
  Eigen::BDCSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinU | Eigen::ComputeThinV);
  out.u = svd.matrixU();
  out.sigma = svd.singularValues();
  out.v = svd.matrixV();
  return out;
}

MixtureModel pca_model(const StackedSvd& svd, int n) {
  const GroupMeans& gm = svd.data;
  const int rows = gm.groups * gm.dofs;
  const int max_n = std::min(rows, gm.samples - 1);
  if (n < 1 || n > max_n) {
    throw std::invalid_argument("pca: " + std::to_string(n) + " components requested, need 1.." +
                                std::to_string(max_n));
  }
  const double sqrt_t = std::sqrt(static_cast<double>(gm.samples));
  MixtureModel m;
  m.samples = gm.samples;
  m.sources = sqrt_t * svd.v.leftCols(n).transpose();
  m.delays = Eigen::MatrixXd::Zero(gm.dofs, n);
  m.means = svd.means;
  m.weights.resize(static_cast<std::size_t>(gm.groups));
  for (int g = 0; g < gm.groups; ++g) {
    const double scale = 1.0 / (sqrt_t * std::sqrt(gm.trial_count[g]));
    m.weights[static_cast<std::size_t>(g)] =
        (svd.u.block(static_cast<Eigen::Index>(g) * gm.dofs, 0, gm.dofs, n) *
         svd.sigma.head(n).asDiagonal()) *
        scale;
  }
  canonicalize_sources(m, gm.trial_count);
  return m;
}

MixtureModel fit_pca(const TrialSet& trials, int n) {
  return pca_model(stacked_svd(trials), n);
}

std::vector<double> pca_training_vaf(const TrialSet& trials, int n_max) {
  return pca_training_vaf(stacked_svd(trials), n_max);
}

std::vector<double> pca_training_vaf(const StackedSvd& svd, int n_max) {
  pca_model(svd, n_max);  // validates n_max (cheap: n_max <= T)
  std::vector<double> out;
  const Eigen::Index r = svd.sigma.size();
  for (int n = 1; n <= n_max; ++n) {
    const double tail = svd.sigma.tail(r - n).squaredNorm();
    const double sse = svd.data.within_sse + tail;
    out.push_back(svd.data.sst > 0.0 ? 1.0 - sse / svd.data.sst : 1.0);
  }
  return out;
}

}  // namespace crowdsynth::learn
