#pragma once
// A subcommand of the crowdsynth CLI: its CLI11 sub-app and the function that runs it once the
// arguments are parsed. Exit codes: 0 success, 1 runtime failure (Vulkan, I/O), 2 bad input.
#include <cmath>
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace crowdsynth {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

// A floating-point flag's range check: the value must be a finite number in [lo, hi]. CLI11's
// Range lets NaN through (every comparison with NaN is false): `--fps nan` rendered blank frames.
inline CLI::Validator finite_range(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(text, v)) return "not a number: " + text;
        if (!std::isfinite(v) || v < lo || v > hi)
          return "Value " + text + " not a finite number in [" + CLI::detail::to_string(lo) + ", " +
                 CLI::detail::to_string(hi) + "]";
        return std::string();
      },
      "FLOAT in [" + CLI::detail::to_string(lo) + " - " + CLI::detail::to_string(hi) + "]");
}

// A path flag's check: an empty path is refused (`--out ''` ended in a raw filesystem error, and
// `--video ''` was ignored).
inline CLI::Validator non_empty_path() {
  return CLI::Validator([](std::string& text) { return text.empty() ? std::string("must not be empty") : std::string(); },
                        "PATH");
}

// A comma-separated list's check: no empty entries (`--styles ''` and `--styles ',,,'` silently
// meant every style).
inline CLI::Validator name_list() {
  return CLI::Validator(
      [](std::string& text) {
        if (text.empty()) return std::string("must name at least one entry");
        size_t start = 0;
        for (;;) {
          const size_t comma = text.find(',', start);
          if (comma == start || (comma == std::string::npos && start == text.size()))
            return std::string("has an empty entry: '" + text + "'");
          if (comma == std::string::npos) return std::string();
          start = comma + 1;
        }
      },
      "NAMES");
}

Command add_render_command(CLI::App& parent);
Command add_info_command(CLI::App& parent);
Command add_bench_command(CLI::App& parent);
Command add_learn_command(CLI::App& parent);
Command add_simulate_command(CLI::App& parent);
Command add_export_bvh_command(CLI::App& parent);
Command add_export_gltf_command(CLI::App& parent);
Command add_view_command(CLI::App& parent);

}  // namespace crowdsynth
