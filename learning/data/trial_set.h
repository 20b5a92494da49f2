#pragma once
// The learner's input: a set of trials. A trial is one gait cycle of every learned DOF, resampled
// to T samples (a DOF x T matrix; columns are samples of one period, so time shifts are circular
// within a trial). Each trial belongs to a group g (a style): all trials share the sources and
// the delays, a group has its own weights and mean posture. "Shared weights" is one group;
// "weights per trial" is one group per trial.
#include <Eigen/Dense>
#include <vector>

namespace crowdsynth::learn {

struct Trial {
  Eigen::MatrixXd x;  // DOF x T, in the DOF's own unit (radians, metres)
  int group = 0;      // 0 .. groups - 1
};

using TrialSet = std::vector<Trial>;

// Checks that the set is non-empty, every trial has the same size with at least 1 DOF and at
// least 4 samples (so that harmonic 1 lies below Nyquist), every value is finite, and the groups
// are exactly 0 .. G-1, each with at least one trial. Throws std::invalid_argument naming the
// first offending trial.
void validate_trials(const TrialSet& trials);

// Per-group mean cycles. Because every trial of a group has the same model, the least-squares
// fit to all trials equals a fit to the group means weighted by the trial counts, plus a constant
// (the scatter of the trials about their group mean); every learner below uses this reduction.
struct GroupMeans {
  int dofs = 0;
  int groups = 0;
  int samples = 0;
  // (groups * dofs) x samples; row g * dofs + i is DOF i of group g ("stacked rows").
  Eigen::MatrixXd cycles;
  // groups: number of trials per group (the least-squares weight of the group's rows), times
  // the group's weight where group_means was given one.
  Eigen::VectorXd trial_count;
  // Sum over trials of |x - group mean|^2: the part of the error no model can remove (each
  // trial times its group's weight, as is sst).
  double within_sse = 0.0;
  // Sum over trials and rows of |x_i(t) - mean_t x_i|^2 (each trial's row about its own mean):
  // the SST of the pooled VAF (see vaf.h).
  double sst = 0.0;
};

// Group means of a valid trial set (validated here; throws as validate_trials).
// group_weight: empty (every trial counts once), or one finite factor > 0 per group by which each
// of the group's trials counts, as if repeated that many times: trial_count, within_sse and sst
// become sums of weighted trials, the group mean cycles stay the plain means of the group's own
// trials. Throws std::invalid_argument for a wrong size or a factor that is not finite and > 0.
GroupMeans group_means(const TrialSet& trials, const std::vector<double>& group_weight = {});

// Number of groups (max group + 1) of a valid trial set.
int group_count(const TrialSet& trials);

// Convenience: one trial (one group) holding the matrix x (rows = signals, columns = samples).
TrialSet single_trial(const Eigen::MatrixXd& x);

}  // namespace crowdsynth::learn
