// FFTW wrappers and the delay convention (learning/spectrum.h): y(t) = x(t - d) is a delay by
// +d samples and has spectrum exp(-i 2 pi k d / T) X(k).
#include "demixing/spectrum.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

namespace crowdsynth::learn {
namespace {

constexpr double kPi = std::numbers::pi;

// Band-limited test row: harmonics 1..3 (below Nyquist for T >= 8).
double signal(double t, int samples) {
  const double w = 2.0 * kPi / samples;
  return 0.7 * std::cos(w * t + 0.3) + 0.4 * std::sin(2 * w * t - 1.1) +
         0.2 * std::cos(3 * w * t + 2.0) + 0.5;
}

Eigen::MatrixXd rows_of(int samples, double shift) {
  Eigen::MatrixXd x(1, samples);
  for (int t = 0; t < samples; ++t) x(0, t) = signal(t - shift, samples);
  return x;
}

TEST(Spectrum, MatchesTheDefinition) {
  const int n = 12;
  const Eigen::MatrixXd x = rows_of(n, 0.0);
  const Eigen::MatrixXcd s = row_spectra(x);
  ASSERT_EQ(s.cols(), n / 2 + 1);
  for (int k = 0; k <= n / 2; ++k) {
    std::complex<double> direct(0.0, 0.0);
    for (int t = 0; t < n; ++t) direct += x(0, t) * std::polar(1.0, -2.0 * kPi * k * t / n);
    EXPECT_NEAR(std::abs(s(0, k) - direct), 0.0, 1e-12) << "k " << k;
  }
}

TEST(Spectrum, RoundTripEvenAndOdd) {
  for (int n : {15, 16}) {
    Eigen::MatrixXd x = Eigen::MatrixXd::Random(3, n);
    EXPECT_LT((rows_from_spectra(row_spectra(x), n) - x).norm(), 1e-12) << n;
  }
}

TEST(Spectrum, IntegerDelayIsACircularShift) {
  for (int n : {15, 16}) {
    Eigen::MatrixXd x = Eigen::MatrixXd::Random(2, n);
    Eigen::VectorXd d(2);
    d << 3.0, -5.0;
    const Eigen::MatrixXd y = delay_rows(x, d);
    for (int r = 0; r < 2; ++r) {
      for (int t = 0; t < n; ++t) {
        const int from = ((t - static_cast<int>(d[r])) % n + n) % n;  // y(t) = x(t - d)
        EXPECT_NEAR(y(r, t), x(r, from), 1e-12) << "T " << n << " row " << r << " t " << t;
      }
    }
  }
}

TEST(Spectrum, FractionalDelayOfBandLimitedRowIsExact) {
  const int n = 32;
  for (double d : {0.37, 2.5, -7.25, 40.1}) {
    const Eigen::MatrixXd y = delay_rows(rows_of(n, 0.0), Eigen::VectorXd::Constant(1, d));
    EXPECT_LT((y - rows_of(n, d)).cwiseAbs().maxCoeff(), 1e-12) << d;
  }
}

TEST(Spectrum, DelaySpectrumSign) {
  // The documented convention: Y(k) = exp(-i 2 pi k d / T) X(k).
  const int n = 32;
  const double d = 3.3;
  const Eigen::MatrixXcd x = row_spectra(rows_of(n, 0.0));
  const Eigen::MatrixXcd y = row_spectra(rows_of(n, d));
  const Eigen::VectorXcd f = delay_factors(d, n, 0, n / 2 + 1);
  for (int k = 1; k <= 3; ++k) EXPECT_NEAR(std::abs(y(0, k) - f[k] * x(0, k)), 0.0, 1e-10) << k;
}

TEST(Spectrum, BadSizesThrow) {
  EXPECT_THROW(row_spectra(Eigen::MatrixXd(2, 0)), std::invalid_argument);
  EXPECT_THROW(rows_from_spectra(Eigen::MatrixXcd(1, 10), 8), std::invalid_argument);
  EXPECT_THROW(delay_rows(Eigen::MatrixXd::Zero(2, 8), Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
}

}  // namespace
}  // namespace crowdsynth::learn
