#pragma once
// Discrete Fourier transforms of periodic rows (FFTW, double precision).
//
// Convention (FFTW's forward transform):  X(k) = sum_{t=0}^{T-1} x(t) exp(-i 2 pi k t / T),
// inverse x(t) = (1/T) sum_k X(k) exp(+i 2 pi k t / T). A real row has X(T-k) = conj X(k), so
// only k = 0 .. T/2 (the "half spectrum") is stored.
// Delay: y(t) = x(t - d) (y lags x by d samples, d > 0 is a delay) has
//        Y(k) = exp(-i 2 pi k d / T) X(k),
// exact for integer d and the band-limited (trigonometric) interpolation for fractional d; the
// Nyquist bin of an even T, which a real signal cannot shift by a fraction, is multiplied by
// cos(pi d) (= (-1)^d for integer d, so integer delays are exact circular shifts).
//
// Plans are made with FFTW_ESTIMATE (the same plan on every run, so results are bitwise
// reproducible) under a mutex (the FFTW planner is not thread-safe), cached per size for the
// life of the process, and executed through FFTW's thread-safe new-array interface.
#include <Eigen/Dense>

namespace crowdsynth::learn {

// Half spectra of every row of x (rows x T): returns rows x (T/2 + 1), column k = harmonic k.
// Throws std::invalid_argument when x has no columns.
Eigen::MatrixXcd row_spectra(const Eigen::MatrixXd& x);

// Inverse of row_spectra: rows of length `samples` from half spectra. Columns beyond those given
// count as zero (so a band-limited spectrum needs only harmonics 0..K); the imaginary parts of the
// DC and Nyquist bins are ignored. Throws std::invalid_argument when samples < 1 or more than
// samples/2 + 1 columns are given.
Eigen::MatrixXd rows_from_spectra(const Eigen::MatrixXcd& half, int samples);

// Circular delay of each row r by delays[r] samples: y_r(t) = x_r(t - delays[r]) (see above).
// Throws std::invalid_argument when delays.size() != x.rows().
Eigen::MatrixXd delay_rows(const Eigen::MatrixXd& x, const Eigen::VectorXd& delays);

// exp(-i 2 pi k d / T) for k = first .. first + count - 1: the spectral factor of a delay d.
Eigen::VectorXcd delay_factors(double d, int samples, int first, int count);

}  // namespace crowdsynth::learn
