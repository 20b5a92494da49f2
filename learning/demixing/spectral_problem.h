#pragma once
// The anechoic model in the Fourier domain, where delays are exact and the model is linear in
// each factor. Internal to the learner (anechoic_*.cpp, refit.cpp); public for tests.
//
// Rows are the stacked group means (trial_set.h: row r = g * DOF + i). With the DFT convention
// of spectrum.h, for harmonics k = 1 .. K (K below Nyquist):
//     Y_r(k) ~ sum_j w_rj exp(-i 2 pi k tau_ij / T) S_j(k)
// (k = 0 is the mean, fitted exactly by the row mean). By Parseval the time-domain squared error
// of all trials is
//     SSE = constant + (2 / T) sum_r rho_r sum_{k=1..K} |Y_r(k) - Yhat_r(k)|^2,
// rho_r = trials in the row's group, constant = within-group scatter + the energy above K.
#include <Eigen/Dense>
#include <vector>

#include "demixing/mixture_model.h"
#include "data/trial_set.h"

namespace crowdsynth::learn {

struct SpectralProblem {
  int dofs = 0;
  int groups = 0;
  int samples = 0;             // T
  int harmonics = 0;           // K
  Eigen::MatrixXcd y;          // rows x K; column k-1 is harmonic k
  Eigen::VectorXd row_weight;  // rows
  Eigen::MatrixXd means;       // DOF x groups (row means of the group means)
  double constant_sse = 0.0;   // SSE no band-limited model can remove
  double sst = 0.0;            // pooled SST (vaf.h)
  int rows() const { return groups * dofs; }
};

// Harmonics below Nyquist: floor((T - 1) / 2).
int max_harmonic(int samples);

// The smallest K such that harmonics 1..K hold at least `fraction` of the row-weighted
// non-DC energy of the group means (at least 1; at most max_harmonic). Throws
// std::invalid_argument unless 0 < fraction <= 1.
int energy_band(const GroupMeans& data, double fraction);

// The problem for harmonics 1..harmonics. Throws std::invalid_argument unless
// 1 <= harmonics <= max_harmonic(T).
SpectralProblem spectral_problem(const GroupMeans& data, int harmonics);

// The unknowns: source spectra, signed weights of every stacked row, delays per DOF (samples,
// shared by all groups).
struct SpectralState {
  Eigen::MatrixXcd s;   // n x K
  Eigen::MatrixXd w;    // rows x n
  Eigen::MatrixXd tau;  // DOF x n
  int sources() const { return static_cast<int>(s.rows()); }
};

// exp(-i 2 pi k tau_ij / T) S_j(k): element j is the DOF x K matrix of source j's delayed
// spectra.
std::vector<Eigen::MatrixXcd> delayed_spectra(const SpectralProblem& p, const SpectralState& x);

// Model spectra, rows x K.
Eigen::MatrixXcd model_spectra(const SpectralProblem& p, const SpectralState& x);

// The time-domain SSE over all trials (see above).
double spectral_sse(const SpectralProblem& p, const SpectralState& x);

// Wraps a delay into (-T/2, T/2].
double wrap_delay(double tau, int samples);

// Time-domain model (sources from the band-limited spectra, means from the problem).
MixtureModel to_mixture_model(const SpectralProblem& p, const SpectralState& x);

// Source spectra (harmonics 1..K, i.e. band-limited: DC and anything above K dropped) and delays
// of a model; weights are left empty. Throws std::invalid_argument when the model's T or DOF
// count differs from the problem's.
SpectralState spectral_sources(const SpectralProblem& p, const MixtureModel& model);

// Row-weighted energy of each harmonic of the data, sum_r rho_r |Y_r(k)|^2 (element k-1:
// harmonic k).
std::vector<double> harmonic_energy(const SpectralProblem& p);

// Whitening factors f_k = (E_1 / E_k)^(exponent / 2), E_k = harmonic_energy, capped at 1e3 (1
// where E_k is zero or exponent <= 0). Exponent 1 makes every harmonic of the data count alike.
std::vector<double> whitening(const SpectralProblem& p, double exponent);

// The problem with harmonic k's spectra scaled by f_k: its SSE weights harmonic k's error by
// f_k^2, and (S(k) f_k, W, tau) fits it as (S(k), W, tau) fits p. SST and constant are rescaled
// so that VAFs and tolerances stay relative to the weighted energy.
SpectralProblem whitened(const SpectralProblem& p, const std::vector<double>& f);

}  // namespace crowdsynth::learn
