#include "demixing/vaf.h"

#include <limits>
#include <stdexcept>

namespace crowdsynth::learn {

double VafSums::vaf() const {
  if (sse == 0.0) return 1.0;
  if (sst == 0.0) return -std::numeric_limits<double>::infinity();
  return 1.0 - sse / sst;
}

void VafSums::add(const Eigen::MatrixXd& x, const Eigen::MatrixXd& x_hat) {
  if (x.rows() != x_hat.rows() || x.cols() != x_hat.cols()) {
    throw std::invalid_argument("vaf: data and reconstruction differ in size");
  }
  sse += (x - x_hat).squaredNorm();
  if (x.cols() > 0) sst += (x.colwise() - x.rowwise().mean()).squaredNorm();
}

double vaf(const Eigen::MatrixXd& x, const Eigen::MatrixXd& x_hat) {
  VafSums sums;
  sums.add(x, x_hat);
  return sums.vaf();
}

double vaf(const TrialSet& trials, const std::vector<Eigen::MatrixXd>& reconstructions) {
  if (trials.size() != reconstructions.size()) {
    throw std::invalid_argument("vaf: trial and reconstruction counts differ");
  }
  VafSums sums;
  for (std::size_t r = 0; r < trials.size(); ++r) sums.add(trials[r].x, reconstructions[r]);
  return sums.vaf();
}

}  // namespace crowdsynth::learn
