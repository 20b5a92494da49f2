// VAF (learning/vaf.h) and the trial-set reductions it relies on (learning/trial_set.h).
#include "demixing/vaf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "data/trial_set.h"

namespace crowdsynth::learn {
namespace {

Eigen::MatrixXd ramp(int rows, int cols, double scale) {
  Eigen::MatrixXd x(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) x(r, c) = scale * std::sin(0.3 * (r + 1) * c) + r;
  return x;
}

TEST(Vaf, PerfectReconstructionIsOne) {
  const Eigen::MatrixXd x = ramp(3, 20, 1.0);
  EXPECT_DOUBLE_EQ(vaf(x, x), 1.0);
}

TEST(Vaf, RowMeansAloneGiveZero) {
  const Eigen::MatrixXd x = ramp(3, 20, 1.0);
  const Eigen::MatrixXd means = x.rowwise().mean().replicate(1, x.cols());
  EXPECT_NEAR(vaf(x, means), 0.0, 1e-12);
}

TEST(Vaf, KnownValue) {
  // SST about each row's mean: rows (1, 3, 1, 3) and (0, 0, 2, 2), four deviations of 1 each
  // -> SST = 8; two errors of 1 -> SSE = 2 -> VAF = 0.75.
  Eigen::MatrixXd x(2, 4), xh(2, 4);
  x << 1, 3, 1, 3, 0, 0, 2, 2;
  xh = x;
  xh(0, 0) += 1.0;
  xh(1, 3) -= 1.0;
  EXPECT_NEAR(vaf(x, xh), 1.0 - 2.0 / 8.0, 1e-15);
}

TEST(Vaf, PooledOverTrialsAddsSums) {
  const Eigen::MatrixXd a = ramp(2, 10, 1.0), b = ramp(2, 10, 2.0);
  Eigen::MatrixXd ah = a, bh = b;
  ah(0, 3) += 0.5;
  bh(1, 7) -= 0.25;
  VafSums sums;
  sums.add(a, ah);
  sums.add(b, bh);
  const TrialSet trials{Trial{a, 0}, Trial{b, 0}};
  EXPECT_DOUBLE_EQ(vaf(trials, {ah, bh}), sums.vaf());
  EXPECT_NEAR(sums.sse, 0.25 + 0.0625, 1e-15);
}

TEST(Vaf, MismatchesThrow) {
  const Eigen::MatrixXd x = ramp(2, 10, 1.0);
  EXPECT_THROW(vaf(x, Eigen::MatrixXd(2, 9)), std::invalid_argument);
  EXPECT_THROW(vaf(TrialSet{Trial{x, 0}}, {}), std::invalid_argument);
}

TEST(Vaf, ConstantDataWithErrorIsMinusInfinity) {
  const Eigen::MatrixXd x = Eigen::MatrixXd::Ones(2, 5);
  EXPECT_EQ(vaf(x, x), 1.0);
  EXPECT_EQ(vaf(x, x * 2.0), -std::numeric_limits<double>::infinity());
}

TEST(TrialSet, ValidationNamesTheTrial) {
  const Eigen::MatrixXd x = ramp(2, 8, 1.0);
  EXPECT_THROW(validate_trials({}), std::invalid_argument);
  EXPECT_THROW(validate_trials({Trial{Eigen::MatrixXd(2, 3), 0}}), std::invalid_argument);
  try {
    validate_trials({Trial{x, 0}, Trial{ramp(3, 8, 1.0), 0}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("trial 1"), std::string::npos) << e.what();
  }
  // Groups must be 0..G-1 without gaps.
  EXPECT_THROW(validate_trials({Trial{x, 0}, Trial{x, 2}}), std::invalid_argument);
  EXPECT_THROW(validate_trials({Trial{x, -1}}), std::invalid_argument);
  Eigen::MatrixXd bad = x;
  bad(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(validate_trials({Trial{bad, 0}}), std::invalid_argument);
}

TEST(TrialSet, GroupMeansAndScatter) {
  const Eigen::MatrixXd a = ramp(2, 8, 1.0), b = ramp(2, 8, 3.0), c = ramp(2, 8, -1.0);
  const GroupMeans gm = group_means({Trial{a, 0}, Trial{b, 1}, Trial{c, 0}});
  EXPECT_EQ(gm.groups, 2);
  EXPECT_EQ(gm.dofs, 2);
  EXPECT_EQ(gm.cycles.rows(), 4);
  EXPECT_DOUBLE_EQ(gm.trial_count[0], 2.0);
  EXPECT_DOUBLE_EQ(gm.trial_count[1], 1.0);
  const Eigen::MatrixXd m0 = 0.5 * (a + c);
  EXPECT_LT((gm.cycles.topRows(2) - m0).norm(), 1e-14);
  EXPECT_LT((gm.cycles.bottomRows(2) - b).norm(), 1e-14);
  EXPECT_NEAR(gm.within_sse, (a - m0).squaredNorm() + (c - m0).squaredNorm(), 1e-12);
}

// A group weight counts each of the group's trials as if repeated: the means stay the group's
// own, counts and sums of squares scale.
TEST(TrialSet, GroupWeightsCountTrialsAsRepeated) {
  const Eigen::MatrixXd a = ramp(2, 8, 1.0), b = ramp(2, 8, 3.0), c = ramp(2, 8, -1.0);
  const GroupMeans w = group_means({Trial{a, 0}, Trial{b, 1}, Trial{c, 0}}, {1.0, 3.0});
  const GroupMeans r =
      group_means({Trial{a, 0}, Trial{b, 1}, Trial{c, 0}, Trial{b, 1}, Trial{b, 1}});
  EXPECT_DOUBLE_EQ(w.trial_count[0], 2.0);
  EXPECT_DOUBLE_EQ(w.trial_count[1], 3.0);
  EXPECT_LT((w.cycles - r.cycles).norm(), 1e-14);
  EXPECT_NEAR(w.within_sse, r.within_sse, 1e-12);
  EXPECT_NEAR(w.sst, r.sst, 1e-12);
  const GroupMeans half = group_means({Trial{a, 0}, Trial{b, 1}, Trial{c, 0}}, {0.5, 1.0});
  EXPECT_DOUBLE_EQ(half.trial_count[0], 1.0);
  EXPECT_LT((half.cycles.topRows(2) - 0.5 * (a + c)).norm(), 1e-14);
  EXPECT_THROW(group_means({Trial{a, 0}, Trial{b, 1}}, {1.0}), std::invalid_argument);
  EXPECT_THROW(group_means({Trial{a, 0}, Trial{b, 1}}, {1.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(group_means({Trial{a, 0}, Trial{b, 1}}, {1.0, std::nan("")}), std::invalid_argument);
}

}  // namespace
}  // namespace crowdsynth::learn
