#pragma once
// What the two soak tools (tools/soak.cpp: the CPU oscillator network; tools/gpu_soak.cpp: the
// GPU crowd animation) share, navigation_bench too for its flags: their flag reading, the crowd's coupling graph, the amplitude and
// memory bounds, and the running tally of the checks with its verdict line.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "anim/oscillator_network.h"

namespace crowdsynth::soak {

// Resident set size in KiB (VmRSS of /proc/self/status), -1 when unavailable.
inline long resident_kib() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
  return -1;
}

// Checks the command line before anything runs: `--help` prints `usage` and exits 0; a flag
// not in `flags`, a flag without its value, or a value that is not a number where `numeric`
// names the flag prints one error line and exits 2.
inline void check_args(int argc, char** argv, const char* tool, const char* usage,
                       std::initializer_list<const char*> flags, std::initializer_list<const char*> numeric) {
  auto listed = [](std::initializer_list<const char*> l, const char* a) {
    return std::any_of(l.begin(), l.end(), [a](const char* f) { return std::strcmp(f, a) == 0; });
  };
  for (int i = 1; i < argc; i += 2) {  // flag, value
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::printf("%s\n", usage);
      std::exit(0);
    }
    if (!listed(flags, argv[i])) {
      std::fprintf(stderr, "%s: error: unknown argument '%s' (--help lists the flags)\n", tool, argv[i]);
      std::exit(2);
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s: error: %s needs a value\n", tool, argv[i]);
      std::exit(2);
    }
    if (listed(numeric, argv[i])) {
      char* end = nullptr;
      const double v = std::strtod(argv[i + 1], &end);
      if (end == argv[i + 1] || *end != '\0' || !std::isfinite(v) || v < 0) {
        std::fprintf(stderr, "%s: error: %s: '%s' is not a non-negative number\n", tool, argv[i], argv[i + 1]);
        std::exit(2);
      }
    }
  }
}

// The word after `name` on the command line ("--steps 100"), or `fallback`.
inline const char* arg_text(int argc, char** argv, const char* name, const char* fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], name) == 0) return argv[i + 1];
  return fallback;
}

// arg_text read as a whole number (strtol; hand-run tools, so no validation beyond the callers').
inline long arg(int argc, char** argv, const char* name, long fallback) {
  const char* v = arg_text(argc, argv, name, nullptr);
  return v ? std::strtol(v, nullptr, 10) : fallback;
}

// arg_text read as a real number (strtod).
inline double arg_double(int argc, char** argv, const char* name, double fallback) {
  const char* v = arg_text(argc, argv, name, nullptr);
  return v ? std::strtod(v, nullptr) : fallback;
}

// The crowd's coupling: a ring (c, c + 1) plus 3 random edges from each character to another
// (mean degree 8), drawn from `rng` in character order.
inline std::vector<std::pair<int, int>> ring_and_random_edges(int characters, std::mt19937_64& rng) {
  std::vector<std::pair<int, int>> edges;
  for (int c = 0; c < characters; ++c) edges.push_back({c, (c + 1) % characters});
  std::uniform_int_distribution<int> pick(0, characters - 1);
  for (int c = 0; c < characters; ++c)
    for (int e = 0; e < 3; ++e) {
      int n = pick(rng);
      while (n == c) n = pick(rng);
      edges.push_back({c, n});
    }
  return edges;
}

// Amplitude bound: the limit cycle's amplitude estimate is 2 sqrt(k) with a ripple of order
// eps = lambda k / w0 = 0.33 (oscillator_network.h); stable_substep_bound assumes |y| <= 2.2
// sqrt(k). 1.5 x the cycle amplitude is far outside both and far below a divergence.
inline double amplitude_bound(const OscillatorParams& p) { return 3.0 * std::sqrt(p.k); }

// Memory: after the first block nothing may grow; 1 MiB allows for stdio buffers and page-cache
// noise in VmRSS, far below one allocation of a state stream (characters x sources x 4 bytes).
constexpr long kRssSlackKib = 1024;

// The checks over all blocks: non-finite values, the largest amplitude, VmRSS growth after the
// first block.
struct Tally {
  long rss_first = -1, rss_max = 0, bad_total = 0;
  double amp_max_all = 0.0;

  // Adds one block's count of non-finite values, its largest amplitude and its VmRSS.
  void add_block(long bad, double amp_max, long rss) {
    if (rss_first < 0) rss_first = rss;
    rss_max = std::max(rss_max, rss);
    amp_max_all = std::max(amp_max_all, amp_max);
    bad_total += bad;
  }
  bool finite_ok() const { return bad_total == 0; }
  bool amplitude_ok(double bound) const { return amp_max_all <= bound; }
  bool rss_ok() const { return rss_first >= 0 && rss_max - rss_first <= kRssSlackKib; }
  bool ok(double bound) const { return finite_ok() && amplitude_ok(bound) && rss_ok(); }
  // Prints the verdict of the three checks, without a newline (a tool may add its own checks):
  // "\nnon-finite values: N (ok); max amplitude A, bound B (ok); VmRSS first block ... (ok)".
  void print_verdict(double bound) const {
    std::printf("\nnon-finite values: %ld (%s); max amplitude %.4f, bound %.2f (%s); VmRSS first block %ld KiB, "
                "max %ld KiB, growth %ld KiB, slack %ld (%s)",
                bad_total, finite_ok() ? "ok" : "FAIL", amp_max_all, bound, amplitude_ok(bound) ? "ok" : "FAIL",
                rss_first, rss_max, rss_max - rss_first, kRssSlackKib, rss_ok() ? "ok" : "FAIL");
  }
};

}  // namespace crowdsynth::soak
