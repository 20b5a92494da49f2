#pragma once
// Non-negative matrix factorisation P ~ A H (A, H >= 0) with row weights, by hierarchical
// alternating least squares (HALS; Cichocki & Phan 2009, "Fast local algorithms for large scale
// nonnegative matrix and tensor factorizations"), which converges much faster than Lee & Seung's
// multiplicative updates. Minimises  sum_r rho_r sum_k (P_rk - sum_j A_rj H_jk)^2.
// Used for eq. (1) of the anechoic model (anechoic_marginals.h): P = power spectra, A = w^2,
// H = |S|^2.
#include <Eigen/Dense>

namespace crowdsynth::learn {

struct NmfOptions {
  // HALS sweeps, each O(rows K n). Measured on 5 synthetic power matrices (90 rows x 5
  // harmonics, 3 components): 300 sweeps came within 0.1% of the error after 5000 in 4, within
  // 1.7x in the fifth; enough for a start that the ALS refines.
  int iterations = 300;
  // Stop when the relative decrease of the weighted error over a sweep falls below this.
  double tolerance = 1e-10;
};

struct NmfResult {
  Eigen::MatrixXd a;   // rows x n, >= 0
  Eigen::MatrixXd h;   // n x K, >= 0
  double error = 0.0;  // weighted squared error at the end
  int iterations = 0;
};

// p: rows x K, non-negative; row_weight: rows, > 0; h_start: n x K, >= 0, the starting H (A is
// computed from it first, so the result does not depend on the row order through the start).
// a_start: optional rows x n start for A (empty: computed from h_start).
// Throws std::invalid_argument on mismatched sizes, negative entries or n < 1.
NmfResult nonnegative_factorization(const Eigen::MatrixXd& p, const Eigen::VectorXd& row_weight,
                                    const Eigen::MatrixXd& h_start, const Eigen::MatrixXd& a_start,
                                    const NmfOptions& options);

}  // namespace crowdsynth::learn
