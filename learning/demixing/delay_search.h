#pragma once
// Placing delayed sources in one DOF (internal to the anechoic ALS, anechoic_als.h; public for
// tests). Given the source spectra S_j (harmonics 1..K) and the DOF's spectra in every group,
// the best weights for a set of delays are a linear least-squares fit (per group, real weights);
// what remains is a search over the delays, which is non-convex: the fit as a function of one
// delay is a ratio of trigonometric polynomials with up to ~K local maxima.
#include <Eigen/Dense>
#include <vector>

#include "demixing/spectral_problem.h"

namespace crowdsynth::learn {

// One DOF's data and the sources.
struct DofSpectra {
  Eigen::MatrixXcd y;   // groups x K: the DOF's row in every group
  Eigen::VectorXd rho;  // groups: least-squares weight (trials in the group)
  Eigen::MatrixXcd s;   // n x K source spectra
  int samples = 0;      // T
};

// DOF i of a problem with the sources of x.
DofSpectra dof_spectra(const SpectralProblem& p, const SpectralState& x, int i);

struct DelayChoice {
  double tau = 0.0;    // samples, not wrapped
  double gain = -1.0;  // variance added by the source at tau (weights of all sources re-fitted)
};

// Best delay of source j with the sources `others` at delays tau (other entries of tau unused):
// the gain (weighted variance the source adds, all weights re-fitted) on a grid of L points per
// cycle (L >= 8K, at most half samples) by one inverse FFT of length L per correlation row,
// refined by safeguarded Newton steps when
// `refine`. If `current` is given it receives the gain at tau[j]; if `peaks` is given it
// receives up to max_peaks grid local maxima, best first.
DelayChoice best_delay(const DofSpectra& d, const Eigen::VectorXd& tau, int j,
                       const std::vector<int>& others, bool refine, double* current = nullptr,
                       std::vector<DelayChoice>* peaks = nullptr, int max_peaks = 0);

// Least-squares weights (groups x n) for the delays tau, and the weighted squared spectral
// residual they leave.
Eigen::MatrixXd dof_weights(const DofSpectra& d, const Eigen::VectorXd& tau);
double dof_residual(const DofSpectra& d, const Eigen::VectorXd& tau);

// Coordinate passes: each delay moved to its best place given the others while that raises the
// fit (at most max_passes passes). Returns true if any delay moved.
bool polish_delays(const DofSpectra& d, Eigen::VectorXd& tau, bool refine, int max_passes);

// Re-placement from scratch: from each source alone at each of its `branches` best grid peaks
// (branches <= 0: at every whole-sample delay, exhaustive in the first source), the remaining
// sources added greedily (largest gain first), then coordinate passes; the best result (refined)
// is returned with its residual. Cost ~ n^2 x starts placements.
Eigen::VectorXd reseat_dof(const DofSpectra& d, int branches, double* residual);

}  // namespace crowdsynth::learn
