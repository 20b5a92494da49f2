#pragma once
// A subcommand of the crowdsynth CLI: its CLI11 sub-app and the function that runs it once the
// arguments are parsed. Exit codes: 0 success, 1 runtime failure (Vulkan, I/O), 2 bad input.
#include <functional>

#include <CLI/CLI.hpp>

namespace crowdsynth {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

Command add_render_command(CLI::App& parent);
Command add_info_command(CLI::App& parent);
Command add_bench_command(CLI::App& parent);
Command add_learn_command(CLI::App& parent);
Command add_simulate_command(CLI::App& parent);
Command add_export_bvh_command(CLI::App& parent);
Command add_export_gltf_command(CLI::App& parent);
Command add_view_command(CLI::App& parent);

}  // namespace crowdsynth
