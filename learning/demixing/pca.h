#pragma once
// Principal component analysis of periodic cycles: the instantaneous model
//     x^g_i(t) = m^g_i + sum_j w^g_ij s_j(t)
// with temporal components s_j shared by all trials and weights per group (trial_set.h). The
// best rank-n fit in the least-squares sense over all trials is the truncated SVD of the
// row-centred group means, each group's rows scaled by sqrt(its trial count) (Eckart-Young).
// Refitting weights on held-out data with the components frozen: refit_weights (refit.h).
#include <Eigen/Dense>
#include <vector>

#include "demixing/mixture_model.h"
#include "data/trial_set.h"

namespace crowdsynth::learn {

// The SVD  sqrt(n_g) (Y - m) = U diag(sigma) V^T  of the stacked group means Y (rows g*DOF + i,
// columns the T samples; trial_set.h) about each row's mean m. Thin: min(rows, T) columns.
struct StackedSvd {
  GroupMeans data;
  Eigen::MatrixXd means;  // DOF x groups
  Eigen::MatrixXd u;      // rows x r
  Eigen::VectorXd sigma;  // r, descending
  Eigen::MatrixXd v;      // T x r
};

// Throws as group_means (trial_set.h).
StackedSvd stacked_svd(const TrialSet& trials);

// The same of group means already formed (e.g. with group weights: trial_set.h); n_g is then
// the weighted count.
StackedSvd stacked_svd(const GroupMeans& data);

// Model from the first n singular triplets: sources sqrt(T) v_j (zero-mean, unit RMS, orthogonal),
// weights u_j sigma_j / sqrt(T n_g), zero delays, signs and order by canonicalize_sources.
// Throws std::invalid_argument unless 1 <= n <= min(rows, T - 1) (the centred data's largest
// possible rank); components beyond the data's actual rank get zero weights.
MixtureModel pca_model(const StackedSvd& svd, int n);

// pca_model(stacked_svd(trials), n).
MixtureModel fit_pca(const TrialSet& trials, int n);

// Training VAF (pooled, vaf.h) for n = 1 .. n_max from one SVD: element n-1 is the VAF of
// fit_pca(trials, n). Non-decreasing in n. Throws as pca_model for n_max.
std::vector<double> pca_training_vaf(const TrialSet& trials, int n_max);

// The same from one SVD (the VAF of its group means, weighted where they are).
std::vector<double> pca_training_vaf(const StackedSvd& svd, int n_max);

}  // namespace crowdsynth::learn
