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
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "anim/oscillator_network.h"
#include "soak_common.h"

using namespace crowdsynth;
using namespace crowdsynth::soak;

int main(int argc, char** argv) {
  check_args(argc, argv, "soak",
             "soak [--steps N] [--characters N] [--report-every N] [--beta G]: the CPU oscillator network of N\n"
             "characters x 3 sources, ring + 3 random edges each, coupled with gain G (docs/hardening.md)",
             {"--steps", "--characters", "--report-every", "--beta"},
             {"--steps", "--characters", "--report-every", "--beta"});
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
  const double bound = amplitude_bound(p);

  std::mt19937_64 rng(20240611);
  const std::vector<std::pair<int, int>> edges = ring_and_random_edges(characters, rng);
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
  Tally tally;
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
    tally.add_block(bad, amp_max, rss);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("| %ld | %.0f | %.1f | %ld | %.4f | %.4f | %.4f | %ld |\n", done, done * p.dt, wall, bad, amp_max,
                amp_sum / std::max(1L, long(characters) * sources - bad), order_parameter(s, 0), rss);
    std::fflush(stdout);
  }
  tally.print_verdict(bound);
  std::printf("\n");
  return tally.ok(bound) ? 0 : 1;
}
