#pragma once
// Variance accounted for: VAF = 1 - SSE / SST, SST taken about each row's own mean (so a model
// that reproduces only each row's mean has VAF 0; docs/algorithms.md section 2). Over a trial set the
// sums are pooled: SSE and SST add over trials, each trial's row about its own time mean.
#include <Eigen/Dense>
#include <vector>

#include "data/trial_set.h"

namespace crowdsynth::learn {

// Sums of one or more (data, reconstruction) pairs.
struct VafSums {
  double sse = 0.0;  // sum (x - x_hat)^2
  double sst = 0.0;  // sum (x - row mean of x)^2
  // 1 - sse / sst; 1 when sse == 0, -infinity when sst == 0 < sse.
  double vaf() const;
  // Adds one pair; x and x_hat must have the same size (std::invalid_argument otherwise).
  void add(const Eigen::MatrixXd& x, const Eigen::MatrixXd& x_hat);
};

// VAF of one matrix (rows = signals, columns = samples) and its reconstruction of the same size.
// Throws std::invalid_argument on a size mismatch.
double vaf(const Eigen::MatrixXd& x, const Eigen::MatrixXd& x_hat);

// Pooled VAF of a trial set and one reconstruction per trial (same order and sizes).
// Throws std::invalid_argument on a count or size mismatch.
double vaf(const TrialSet& trials, const std::vector<Eigen::MatrixXd>& reconstructions);

}  // namespace crowdsynth::learn
