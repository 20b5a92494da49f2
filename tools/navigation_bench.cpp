// Navigation step time for 1,000 / 10,000 / 100,000 characters: the full heading-rate step
// (grid build + sorted copy + goal, avoidance and predictive terms), the neighbour-search
// share (grid build + distance tests within the query radius, no terms) and the body separation
// after every step (crowd/body_separation.h, radius 0.295 m, its candidate list kept while valid),
// and per simulated second with 60 Hz steps: steering every step, and steering at --steer-hz
// (NavigationParams::steer_hz; the separation still runs every 60 Hz step).
// Characters stand on a jittered square lattice at --spacing metres (default 2.0: 0.25 per square
// metre, a busy pedestrian street; 1.0: the dense lattice of the crossing benchmarks) with random
// headings, all walking at 1.2 m/s. Prints a markdown table: mean and best step of `steps` (on a
// shared machine the best is the one least disturbed by other load).
// --predict-every K evaluates the predictive term every K steps per character (NavigationParams::
// predict_every; 1, the default, every step). --lanes 4|8 picks the pair kernel's back end
// (crowd/pair_kernel.h; default: the best this CPU runs, 8 lanes where it has AVX2).
// --margin M sets the separation's candidate margin (SeparationParams::margin).
//   navigation_bench [--threads N] [--steps S] [--predict-every K] [--lanes 4|8] [--spacing M]
//                    [--steer-hz H] [--margin M]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "crowd/body_separation.h"
#include "crowd/navigation.h"
#include "soak_common.h"

using namespace crowdsynth;
using crowdsynth::soak::arg;
using crowdsynth::soak::check_args;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  check_args(argc, argv, "navigation_bench",
             "usage: navigation_bench [--threads N] [--steps S] [--predict-every K] [--lanes 4|8] [--spacing M] "
             "[--steer-hz H] [--margin M]",
             {"--threads", "--steps", "--predict-every", "--lanes", "--cell", "--spacing", "--steer-hz", "--margin"},
             {"--threads", "--steps", "--predict-every", "--lanes", "--cell", "--spacing", "--steer-hz", "--margin"});
  const int threads = int(std::max(1L, arg(argc, argv, "--threads", 2)));
  const int steps = int(std::max(1L, arg(argc, argv, "--steps", 20)));
  const int predict_every = int(std::max(1L, arg(argc, argv, "--predict-every", 1)));
  const double spacing = soak::arg_double(argc, argv, "--spacing", 2.0);
  if (!(spacing >= 0.5 && spacing <= 10.0)) {
    std::fprintf(stderr, "navigation_bench: error: --spacing: %g is not in [0.5, 10] m\n", spacing);
    return 2;
  }
  const double steer_hz = soak::arg_double(argc, argv, "--steer-hz", double(NavigationParams{}.steer_hz));
  if (!(steer_hz >= 1.0 && steer_hz <= 60.0)) {
    std::fprintf(stderr, "navigation_bench: error: --steer-hz: %g is not in [1, 60] Hz\n", steer_hz);
    return 2;
  }
  SeparationParams separation_params;
  separation_params.margin = float(soak::arg_double(argc, argv, "--margin", separation_params.margin));
  if (!(separation_params.margin >= 0.001f && separation_params.margin <= 2.0f)) {
    std::fprintf(stderr, "navigation_bench: error: --margin: %g is not in [0.001, 2] m\n", double(separation_params.margin));
    return 2;
  }
  nav::PairBackEnd back_end = nav::best_pair_back_end();
  if (const long lanes = arg(argc, argv, "--lanes", 0); lanes != 0) {
    if (lanes != 4 && lanes != 8) {
      std::fprintf(stderr, "navigation_bench: error: --lanes: %ld is not 4 or 8\n", lanes);
      return 2;
    }
    back_end = lanes == 8 ? nav::PairBackEnd::Lanes8 : nav::PairBackEnd::Lanes4;
    if (!nav::pair_back_end_supported(back_end)) {
      std::fprintf(stderr, "navigation_bench: error: --lanes 8: this CPU has no AVX2\n");
      return 2;
    }
  }
  std::printf("predictive term every %d step%s per character; pair kernel: %s; lattice %.2f m; separation margin %.3f m\n\n",
              predict_every, predict_every == 1 ? "" : "s", nav::pair_back_end_name(back_end), spacing,
              double(separation_params.margin));
  std::printf(
      "| characters | threads | step ms (mean) | step ms (best) | grid ms | terms ms | neighbour "
      "search ms (share) | neighbours/char | separation ms (one thread) | candidate lists per step | per simulated s, "
      "steering at 60 Hz, ms | per simulated s, steering at %g Hz, ms |\n", steer_hz);
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int n : {1000, 10000, 100000}) {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const int side = int(std::ceil(std::sqrt(double(n))));
    const size_t count = static_cast<size_t>(n);
    std::vector<glm::vec2> p(count), v(count);
    std::vector<float> phi(count), goal(count), rate(count);
    for (int i = 0; i < n; ++i) {
      const float jx = u(rng), jz = u(rng), h = u(rng);
      p[size_t(i)] = glm::vec2(float(i % side) * float(spacing) + jx * 0.5f * float(spacing),
                               float(i / side) * float(spacing) + jz * 0.5f * float(spacing));
      phi[size_t(i)] = h * 6.2831853f;
      goal[size_t(i)] = 0.0f;
    }
    NavigationParams params;
    params.predict_every = predict_every;
    params.cell_size = float(soak::arg_double(argc, argv, "--cell", params.cell_size));
    NavigationSystem nav(params, threads);
    nav.set_pair_back_end(back_end);
    BodySeparation separation(separation_params);
    const std::vector<float> radius(count, 0.295f);
    separation.separate(p, radius);  // the start: bodies apart, as a scene's set-up places them
    double total = 0.0, best = 1e30, grid = 0.0, terms = 0.0, search = 0.0, separate = 0.0;
    int64_t neighbours = 0, rebuilds = 0;
    for (int s = 0; s < steps + 2; ++s) {
      for (int i = 0; i < n; ++i)
        v[size_t(i)] = 1.2f * glm::vec2(std::sin(phi[size_t(i)]), std::cos(phi[size_t(i)]));
      const auto t0 = Clock::now();
      nav.heading_rates({p, phi, v, goal, {}}, rate);
      const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      const auto t1 = Clock::now();
      neighbours = nav.count_neighbours(p, NavigationParams{}.predict_radius);
      const double sms = std::chrono::duration<double, std::milli>(Clock::now() - t1).count();
      for (int i = 0; i < n; ++i) {
        phi[size_t(i)] += rate[size_t(i)] / 60.0f;
        p[size_t(i)] += v[size_t(i)] / 60.0f;
      }
      const auto t2 = Clock::now();
      const SeparationStats sst = separation.separate(p, radius);
      const double pms = std::chrono::duration<double, std::milli>(Clock::now() - t2).count();
      if (s >= 2) {  // warm-up: buffers grow in the first steps
        total += ms;
        best = std::min(best, ms);
        grid += nav.last_grid_seconds() * 1e3;
        terms += nav.last_terms_seconds() * 1e3;
        search += sms;
        separate += pms;
        rebuilds += sst.rebuilds;
      }
    }
    total /= steps;
    grid /= steps;
    terms /= steps;
    search /= steps;
    separate /= steps;
    // count_neighbours runs on one thread; its share is of the single-thread equivalent.
    std::printf("| %d | %d | %.2f | %.2f | %.2f | %.2f | %.2f (%.0f %%) | %.1f | %.2f | %.2f | %.0f | %.0f |\n", n,
                threads, total, best, grid, terms, search, 100.0 * search / (total * threads),
                double(neighbours) / n, separate, double(rebuilds) / steps, 60.0 * (total + separate),
                steer_hz * total + 60.0 * separate);
  }
  return 0;
}
