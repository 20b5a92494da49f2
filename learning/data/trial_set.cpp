#include "data/trial_set.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace crowdsynth::learn {

void validate_trials(const TrialSet& trials) {
  if (trials.empty()) throw std::invalid_argument("trial set: no trials");
  const Eigen::Index rows = trials[0].x.rows();
  const Eigen::Index cols = trials[0].x.cols();
  if (rows < 1) throw std::invalid_argument("trial set: trial 0 has no DOFs");
  if (cols < 4) {
    throw std::invalid_argument("trial set: trial 0 has " + std::to_string(cols) +
                                " samples per cycle, need at least 4");
  }
  int max_group = -1;
  for (std::size_t r = 0; r < trials.size(); ++r) {
    const Trial& t = trials[r];
    const std::string name = "trial set: trial " + std::to_string(r);
    if (t.x.rows() != rows || t.x.cols() != cols) {
      throw std::invalid_argument(name + " is " + std::to_string(t.x.rows()) + "x" +
                                  std::to_string(t.x.cols()) + ", trial 0 is " +
                                  std::to_string(rows) + "x" + std::to_string(cols));
    }
    if (t.group < 0) throw std::invalid_argument(name + " has a negative group");
    if (!t.x.allFinite()) throw std::invalid_argument(name + " has a non-finite value");
    if (t.group > max_group) max_group = t.group;
  }
  std::vector<int> count(static_cast<std::size_t>(max_group) + 1, 0);
  for (const Trial& t : trials) ++count[static_cast<std::size_t>(t.group)];
  for (std::size_t g = 0; g < count.size(); ++g) {
    if (count[g] == 0) {
      throw std::invalid_argument("trial set: group " + std::to_string(g) +
                                  " has no trials (groups must be 0.." + std::to_string(max_group) +
                                  ")");
    }
  }
}

int group_count(const TrialSet& trials) {
  int max_group = -1;
  for (const Trial& t : trials) max_group = std::max(max_group, t.group);
  return max_group + 1;
}

GroupMeans group_means(const TrialSet& trials, const std::vector<double>& group_weight) {
  validate_trials(trials);
  GroupMeans out;
  out.dofs = static_cast<int>(trials[0].x.rows());
  out.samples = static_cast<int>(trials[0].x.cols());
  out.groups = group_count(trials);
  if (!group_weight.empty()) {
    if (group_weight.size() != static_cast<std::size_t>(out.groups))
      throw std::invalid_argument("group_means: " + std::to_string(group_weight.size()) +
                                  " group weights for " + std::to_string(out.groups) + " groups");
    for (std::size_t g = 0; g < group_weight.size(); ++g)
      if (!(std::isfinite(group_weight[g]) && group_weight[g] > 0.0))
        throw std::invalid_argument("group_means: group " + std::to_string(g) + " has weight " +
                                    std::to_string(group_weight[g]) + " (must be finite and > 0)");
  }
  const auto weight = [&](int g) {
    return group_weight.empty() ? 1.0 : group_weight[static_cast<std::size_t>(g)];
  };
  const int d = out.dofs;
  out.cycles = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(out.groups) * d, out.samples);
  out.trial_count = Eigen::VectorXd::Zero(out.groups);
  for (const Trial& t : trials) {
    out.cycles.middleRows(static_cast<Eigen::Index>(t.group) * d, d) += t.x;
    out.trial_count[t.group] += 1.0;
  }
  for (int g = 0; g < out.groups; ++g) {
    out.cycles.middleRows(static_cast<Eigen::Index>(g) * d, d) /= out.trial_count[g];
  }
  for (const Trial& t : trials) {
    const double w = weight(t.group);
    out.within_sse +=
        w * (t.x - out.cycles.middleRows(static_cast<Eigen::Index>(t.group) * d, d)).squaredNorm();
    out.sst += w * (t.x.colwise() - t.x.rowwise().mean()).squaredNorm();
  }
  for (int g = 0; g < out.groups; ++g) out.trial_count[g] *= weight(g);
  return out;
}

TrialSet single_trial(const Eigen::MatrixXd& x) {
  return TrialSet{Trial{x, 0}};
}

}  // namespace crowdsynth::learn
