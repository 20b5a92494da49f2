#include "demixing/spectrum.h"

#include <fftw3.h>

#include <cmath>
#include <complex>
#include <cstdlib>
#include <map>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <tuple>

namespace crowdsynth::learn {

namespace {

std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

// 64-byte aligned buffer (at least FFTW's SIMD alignment, so every buffer has the alignment the
// cached plans were made for), freed on scope exit. Not fftw_malloc: FFTW documents only its
// execute functions as thread-safe.
constexpr std::size_t kAlignment = 64;

template <typename T>
class FftwBuffer {
 public:
  explicit FftwBuffer(std::size_t n)
      : data_(static_cast<T*>(std::aligned_alloc(
            kAlignment, (sizeof(T) * (n ? n : 1) + kAlignment - 1) / kAlignment * kAlignment))) {
    if (!data_) throw std::bad_alloc();
  }
  ~FftwBuffer() { std::free(data_); }
  FftwBuffer(const FftwBuffer&) = delete;
  FftwBuffer& operator=(const FftwBuffer&) = delete;
  T* get() const { return data_; }

 private:
  T* data_;
};

enum class PlanKind { kForward, kInverse };

// Plans by (kind, length, rows), made once with FFTW_ESTIMATE on aligned buffers and executed
// with the new-array interface on other, equally aligned buffers, which FFTW documents as
// thread-safe. At most a few dozen distinct sizes occur in a learning run. The cache lives for the
// whole process and is never destroyed (a function-static map would be torn down before the
// LeakSanitizer check at exit, leaving FFTW's plan memory unreachable, i.e. reported as leaked).
fftw_plan cached_plan(PlanKind kind, int n, int rows) {
  static auto& cache = *new std::map<std::tuple<int, int, int>, fftw_plan>();
  std::lock_guard<std::mutex> lock(planner_mutex());
  const auto key = std::make_tuple(static_cast<int>(kind), n, rows);
  const auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const int half = n / 2 + 1;
  FftwBuffer<double> time(static_cast<std::size_t>(rows) * n);
  FftwBuffer<fftw_complex> spec(static_cast<std::size_t>(rows) * half);
  int len = n;
  fftw_plan plan = kind == PlanKind::kForward
                       ? fftw_plan_many_dft_r2c(1, &len, rows, time.get(), nullptr, 1, n,
                                                spec.get(), nullptr, 1, half, FFTW_ESTIMATE)
                       : fftw_plan_many_dft_c2r(1, &len, rows, spec.get(), nullptr, 1, half,
                                                time.get(), nullptr, 1, n, FFTW_ESTIMATE);
  if (!plan) throw std::runtime_error("FFTW: plan creation failed");
  cache.emplace(key, plan);
  return plan;
}

}  // namespace

Eigen::MatrixXcd row_spectra(const Eigen::MatrixXd& x) {
  const int rows = static_cast<int>(x.rows());
  const int n = static_cast<int>(x.cols());
  if (n < 1) throw std::invalid_argument("row_spectra: no samples");
  const int half = n / 2 + 1;
  Eigen::MatrixXcd out(rows, half);
  if (rows == 0) return out;
  FftwBuffer<double> in(static_cast<std::size_t>(rows) * n);
  FftwBuffer<fftw_complex> spec(static_cast<std::size_t>(rows) * half);
  const fftw_plan plan = cached_plan(PlanKind::kForward, n, rows);
  for (int r = 0; r < rows; ++r)
    for (int t = 0; t < n; ++t) in.get()[static_cast<std::size_t>(r) * n + t] = x(r, t);
  fftw_execute_dft_r2c(plan, in.get(), spec.get());
  for (int r = 0; r < rows; ++r) {
    for (int k = 0; k < half; ++k) {
      const fftw_complex& c = spec.get()[static_cast<std::size_t>(r) * half + k];
      out(r, k) = std::complex<double>(c[0], c[1]);
    }
  }
  return out;
}

Eigen::MatrixXd rows_from_spectra(const Eigen::MatrixXcd& half_in, int samples) {
  if (samples < 1) throw std::invalid_argument("rows_from_spectra: samples < 1");
  const int half = samples / 2 + 1;
  if (half_in.cols() > half) {
    throw std::invalid_argument("rows_from_spectra: more harmonics than samples/2 + 1");
  }
  const int rows = static_cast<int>(half_in.rows());
  Eigen::MatrixXd out(rows, samples);
  if (rows == 0) return out;
  FftwBuffer<fftw_complex> spec(static_cast<std::size_t>(rows) * half);
  FftwBuffer<double> time(static_cast<std::size_t>(rows) * samples);
  const fftw_plan plan = cached_plan(PlanKind::kInverse, samples, rows);
  const int given = static_cast<int>(half_in.cols());
  for (int r = 0; r < rows; ++r) {
    for (int k = 0; k < half; ++k) {
      fftw_complex& c = spec.get()[static_cast<std::size_t>(r) * half + k];
      const std::complex<double> v = k < given ? half_in(r, k) : std::complex<double>(0.0, 0.0);
      c[0] = v.real();
      c[1] = v.imag();
    }
  }
  fftw_execute_dft_c2r(plan, spec.get(), time.get());
  const double scale = 1.0 / samples;
  for (int r = 0; r < rows; ++r)
    for (int t = 0; t < samples; ++t)
      out(r, t) = time.get()[static_cast<std::size_t>(r) * samples + t] * scale;
  return out;
}

Eigen::VectorXcd delay_factors(double d, int samples, int first, int count) {
  Eigen::VectorXcd f(count);
  const double w = -2.0 * std::numbers::pi * d / samples;
  for (int c = 0; c < count; ++c) f[c] = std::polar(1.0, w * (first + c));
  return f;
}

Eigen::MatrixXd delay_rows(const Eigen::MatrixXd& x, const Eigen::VectorXd& delays) {
  if (delays.size() != x.rows()) throw std::invalid_argument("delay_rows: one delay per row");
  const int n = static_cast<int>(x.cols());
  Eigen::MatrixXcd spec = row_spectra(x);
  const int half = static_cast<int>(spec.cols());
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    const Eigen::VectorXcd f = delay_factors(delays[r], n, 0, half);
    for (int k = 1; k < half; ++k) {
      if (2 * k == n) {
        spec(r, k) *= std::cos(std::numbers::pi * delays[r]);
      } else {
        spec(r, k) *= f[k];
      }
    }
  }
  return rows_from_spectra(spec, n);
}

}  // namespace crowdsynth::learn
