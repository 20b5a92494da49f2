// Soak test of the runtime oscillator network (src/anim/oscillator_network.h): a long run of a
// large coupled crowd, checking that the state stays finite, the amplitudes stay bounded and the
// resident memory stays flat (per-step code allocates nothing). Prints a markdown table, one row
// per block of steps, and exits 1 when a check fails. Not a test (minutes of CPU): run by hand.
// Usage: soak [--steps N] [--characters N] [--report-every N] [--beta G]
//   defaults: 100000 RK4 substeps (dt = 1/120 s: 833 s of simulated time), 10000 characters,
//   3 sources, a ring plus 3 random edges per character (mean degree 8), beta = 1 (the runtime
//   default), eigenfrequencies +-5 % around the default w0, random initial phases on the cycle.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "anim/oscillator_network.h"

using namespace crowdsynth;

namespace {

// Resident set size in KiB (VmRSS of /proc/self/status), -1 when unavailable.
long resident_kib() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
  return -1;
}

long arg(int argc, char** argv, const char* name, long fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], name) == 0) return std::strtol(argv[i + 1], nullptr, 10);
  return fallback;
}

double arg_double(int argc, char** argv, const char* name, double fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], name) == 0) return std::strtod(argv[i + 1], nullptr);
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  const long steps = arg(argc, argv, "--steps", 100000);
  const int characters = static_cast<int>(arg(argc, argv, "--characters", 10000));
  const long every = std::max(1L, arg(argc, argv, "--report-every", std::max(1L, steps / 10)));
  const int sources = 3;
  OscillatorParams p;
  p.beta = arg_double(argc, argv, "--beta", p.beta);
  if (steps < 1 || characters < 2) {
    std::fprintf(stderr, "soak: --steps must be >= 1 and --characters >= 2\n");
    return 2;
  }
  // Amplitude bound: the limit cycle's amplitude estimate is 2 sqrt(k) with a ripple of order
  // eps = lambda k / w0 = 0.33 (oscillator_network.h); stable_substep_bound assumes |y| <= 2.2
  // sqrt(k). 1.5 x the cycle amplitude is far outside both and far below a divergence.
  const double amplitude_bound = 3.0 * std::sqrt(p.k);
  // Memory: after the first block nothing may grow; 1 MiB allows for stdio buffers and page-cache
  // noise in VmRSS, far below one allocation of a state stream (characters x sources x 4 bytes).
  const long rss_slack_kib = 1024;

  std::mt19937_64 rng(20240611);
  std::vector<std::pair<int, int>> edges;
  for (int c = 0; c < characters; ++c) edges.push_back({c, (c + 1) % characters});
  std::uniform_int_distribution<int> pick(0, characters - 1);
  for (int c = 0; c < characters; ++c)
    for (int e = 0; e < 3; ++e) {
      int n = pick(rng);
      while (n == c) n = pick(rng);
      edges.push_back({c, n});
    }
  const CouplingGraph graph = coupling_graph_from_edges(characters, edges);

  OscillatorState<float> s(characters, sources, p.w0);
  OscillatorWorkspace<float> ws(characters, sources);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * std::acos(-1.0)), detune(0.95, 1.05);
  for (int c = 0; c < characters; ++c) {
    s.w0[c] = static_cast<float>(p.w0 * detune(rng));
    for (int j = 0; j < sources; ++j) {
      const double th = phase(rng), a = 2.0 * std::sqrt(p.k);
      s.y[c * sources + j] = static_cast<float>(a * std::cos(th));
      s.ydot[c * sources + j] = static_cast<float>(-a * s.w0[c] * std::sin(th));
    }
  }
  validate_oscillator_network(s, p, &graph, ws);

  std::printf("# soak: %d characters x %d sources, %ld RK4 substeps of 1/%g s (%.0f s simulated), "
              "%zu coupling edges, beta = %g, float\n\n",
              characters, sources, steps, 1.0 / p.dt, steps * p.dt, edges.size(), p.beta);
  std::printf("| steps | simulated s | wall s | non-finite | max amplitude | mean amplitude | "
              "order r (source 0) | VmRSS KiB |\n|---|---|---|---|---|---|---|---|\n");
  const auto t0 = std::chrono::steady_clock::now();
  long rss_first = -1, rss_max = 0;
  double amp_max_all = 0.0;
  long bad_total = 0;
  for (long done = 0; done < steps;) {
    const long block = std::min(every, steps - done);
    for (long i = 0; i < block; ++i) oscillator_step(s, p, &graph, ws);
    done += block;
    long bad = 0;
    double amp_max = 0.0, amp_sum = 0.0;
    for (int c = 0; c < characters; ++c)
      for (int j = 0; j < sources; ++j) {
        const float y = s.y[c * sources + j], v = s.ydot[c * sources + j];
        if (!std::isfinite(y) || !std::isfinite(v)) {
          ++bad;
          continue;
        }
        const double a = oscillator_amplitude(y, v, s.w0[c]);
        amp_max = std::max(amp_max, a);
        amp_sum += a;
      }
    const long rss = resident_kib();
    if (rss_first < 0) rss_first = rss;
    rss_max = std::max(rss_max, rss);
    amp_max_all = std::max(amp_max_all, amp_max);
    bad_total += bad;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("| %ld | %.0f | %.1f | %ld | %.4f | %.4f | %.4f | %ld |\n", done, done * p.dt, wall, bad, amp_max,
                amp_sum / std::max(1L, long(characters) * sources - bad), order_parameter(s, 0), rss);
    std::fflush(stdout);
  }
  const bool finite_ok = bad_total == 0;
  const bool amp_ok = amp_max_all <= amplitude_bound;
  const bool rss_ok = rss_first >= 0 && rss_max - rss_first <= rss_slack_kib;
  std::printf("\nnon-finite values: %ld (%s); max amplitude %.4f, bound %.2f (%s); VmRSS first block %ld KiB, "
              "max %ld KiB, growth %ld KiB, slack %ld (%s)\n",
              bad_total, finite_ok ? "ok" : "FAIL", amp_max_all, amplitude_bound, amp_ok ? "ok" : "FAIL",
              rss_first, rss_max, rss_max - rss_first, rss_slack_kib, rss_ok ? "ok" : "FAIL");
  return finite_ok && amp_ok && rss_ok ? 0 : 1;
}
