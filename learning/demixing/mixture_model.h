#pragma once
// The learned model shared by every method (anechoic demixing, PCA, FastICA):
//     x^g_i(t) = m^g_i + sum_j w^g_ij s_j(t - tau_ij)
// i = DOF, g = group (style), j = source; t in samples of one cycle, shifts circular (period T,
// band-limited interpolation for fractional tau, see spectrum.h). PCA and FastICA are the
// instantaneous special case tau = 0.
#include <Eigen/Dense>
#include <vector>

#include "data/trial_set.h"

namespace crowdsynth::learn {

struct MixtureModel {
  int samples = 0;                       // T, samples per cycle
  Eigen::MatrixXd sources;               // n x T; each row zero-mean and unit RMS
  Eigen::MatrixXd delays;                // DOF x n, samples; tau_ij > 0 delays s_j in DOF i
  std::vector<Eigen::MatrixXd> weights;  // one DOF x n matrix per group, unit of the DOF
  Eigen::MatrixXd means;                 // DOF x groups, unit of the DOF

  int source_count() const { return static_cast<int>(sources.rows()); }
  int dof_count() const { return static_cast<int>(delays.rows()); }
  int group_count() const { return static_cast<int>(weights.size()); }
};

// Checks that all sizes agree (sources n x T with T >= 4, delays DOF x n, each weight DOF x n,
// means DOF x groups, at least one group) and all values are finite; throws
// std::invalid_argument naming the field otherwise.
void validate_model(const MixtureModel& model);

// s_j(t - tau_ij) for every DOF: element i is the n x T matrix of DOF i's delayed sources.
std::vector<Eigen::MatrixXd> delayed_sources(const MixtureModel& model);

// The model's cycle for one group: DOF x T. Throws std::invalid_argument for a group outside
// 0 .. group_count()-1 or an invalid model.
Eigen::MatrixXd reconstruct(const MixtureModel& model, int group);

// One reconstruction per trial (its group's cycle). Throws std::invalid_argument when a trial's
// size or group does not match the model.
std::vector<Eigen::MatrixXd> reconstruct(const MixtureModel& model, const TrialSet& trials);

// Pooled VAF (vaf.h) of the model on the trials; throws as reconstruct.
double model_vaf(const MixtureModel& model, const TrialSet& trials);

}  // namespace crowdsynth::learn

namespace crowdsynth::learn {

// Fixes the order and sign ambiguities of a fitted model so results are reproducible: sources
// are sorted by weighted weight energy sum_g group_weight[g] sum_i (w^g_ij)^2 (descending; with
// unit-RMS sources this is the variance each source carries, ignoring overlaps), and each source's
// sign is chosen so that the weighted sum of its cubed weights, sum_g group_weight[g] sum_i
// (w^g_ij)^3, is non-negative: the large weights decide, like "the largest weight positive", but
// two nearly equal largest weights of opposite sign cannot flip the result on a rounding
// difference. group_weight: one non-negative number per group (the trial counts). Delays move
// with their source. Throws std::invalid_argument on an invalid model or a wrong group_weight size.
void canonicalize_sources(MixtureModel& model, const Eigen::VectorXd& group_weight);

}  // namespace crowdsynth::learn
