#pragma once
// A subcommand of the crowdsynth CLI: its CLI11 sub-app and the function that runs it once the
// arguments are parsed. Exit codes: 0 success, 1 runtime failure (Vulkan, I/O), 2 bad input.
#include <charconv>
#include <cmath>
#include <cstdint>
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

// An integer flag's range check on the text as given: "320.5" or "abc" is "not an integer" (CLI11's
// Range said "not in range" for both), and a value outside [lo, hi] is "not in range lo to hi".
// from_chars takes the whole text or nothing, so an overflowing value is out of range too.
inline CLI::Validator integer_range(int64_t lo, int64_t hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        int64_t v = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, v);
        if (ptr != end || (ec != std::errc() && ec != std::errc::result_out_of_range) || text.empty())
          return "Value " + text + " is not an integer";
        if (ec == std::errc::result_out_of_range || v < lo || v > hi)
          return "Value " + text + " not in range " + std::to_string(lo) + " to " + std::to_string(hi);
        return std::string();
      },
      "INT in [" + std::to_string(lo) + " - " + std::to_string(hi) + "]");
}

// A 64-bit seed's check: decimal digits only, at most 2^64-1. CLI11 took "-1" and
// "18446744073709551616" (2^64) silently as 2^64-1.
inline CLI::Validator seed_value() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        uint64_t v = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, v);
        if (text.empty() || !(text[0] >= '0' && text[0] <= '9') || ptr != end ||
            (ec != std::errc() && ec != std::errc::result_out_of_range))
          return "Value " + text + " is not an unsigned integer (0 to 18446744073709551615)";
        if (ec == std::errc::result_out_of_range)
          return "Value " + text + " not in range 0 to 18446744073709551615";
        return std::string();
      },
      "UINT64");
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
