#pragma once
// The start of the anechoic demixer from the Wigner-Ville marginals (Omlor & Giese, NIPS 2006;
// JMLR 12:1111-1148, 2011; docs/algorithms.md section 2), on the harmonics 1..K0 that hold most of the
// energy (anechoic.h: energy_fraction):
//   (1) |X_r(k)|^2 = sum_j w_rj^2 |S_j(k)|^2        -> NMF (nmf.h): |w_rj|, |S_j(k)|
//   (2) |X_r|^2 d/dw arg X_r = sum_j w_rj^2 |S_j|^2 [d/dw arg S_j - tau_ij]
//       -> linear least squares in the phase derivatives of the sources and the delays.
// Sign of tau in (2): with our DFT (spectrum.h) a delay multiplies S_j(k) by exp(-i w_k tau),
// so arg X = arg S - w tau and d/dw arg X = d/dw arg S - tau (a "+ tau" in the literature belongs to
// the opposite transform sign).
// On the discrete harmonic grid, d/dw arg at k + 1/2 is the phase of the cross-spectrum
// X(k+1) conj X(k) over 2 pi / T, weighted by |X(k+1) X(k)| in place of |X|^2 (both identities
// hold for uncorrelated sources; for deterministic periodic sources the cross terms between
// sources do not vanish, see start_from_marginals).
// Integrating the phase derivative fixes each source's phases up to one constant per source,
// which the marginals cannot see; it is recovered afterwards from a complex least-squares fit
// of the weights (their phase must be 0 or pi). The signs of w come from a real least-squares
// fit given the sources and delays.
#include <cstdint>
#include <vector>

#include "demixing/nmf.h"
#include "demixing/spectral_problem.h"

namespace crowdsynth::learn {

struct MarginalSettings {
  int sources = 1;
  int harmonics = 1;  // K0 <= problem harmonics: harmonics used by (1) and (2)
  // Rounds of (1)-(2): round 1 uses the data's spectra; each further round subtracts the
  // cross terms between sources predicted by the current estimate from both identities and
  // solves again (warm start). The round with the lowest SSE is returned.
  int rounds = 3;
  NmfOptions nmf;
};

struct MarginalStart {
  SpectralState state;                // n x K sources (zero above K0), signed weights, delays
  std::vector<double> sse_per_round;  // SSE (spectral_sse) after each round
  double sse = 0.0;                   // the best round's
};

// The start for one restart: NMF from a random H drawn from SeededRandom(seed, stream).
// Throws std::invalid_argument unless 1 <= sources <= problem rows and
// 1 <= harmonics <= problem harmonics.
MarginalStart start_from_marginals(const SpectralProblem& p, const MarginalSettings& settings,
                                   std::uint64_t seed, std::uint64_t stream);

// Least-squares solution of (2) given A = w^2 (rows x n) and H = |S|^2 (n x K0): returns the
// phase derivatives (n x (K0-1), samples, at k + 1/2) and writes the delays (DOF x n, samples)
// into tau. cross: rows x (K0-1) cross-spectra X(k+1) conj X(k). The solution is fixed up to a
// common shift of each source and its delays; the one with sum_k phi'_j(k) = 0 is returned.
Eigen::MatrixXd solve_phase_derivatives(const SpectralProblem& p, const Eigen::MatrixXcd& cross,
                                        const Eigen::MatrixXd& a, const Eigen::MatrixXd& h,
                                        Eigen::MatrixXd& tau);

}  // namespace crowdsynth::learn
