#pragma once
// The whole offline learning run behind `crowdsynth learn` (docs/learner.md): the config's mocap
// clips -> retargeted gait cycles (data/) -> anechoic demixing (demixing/) -> stance floor, source
// maps and LUT (primitives/) -> the model file, and optionally the learning report (report/).
// Progress goes to stderr, the one-line summaries ("wrote ...") to stdout.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace crowdsynth::learn {

struct LearnRun {
  std::filesystem::path config;  // the learner config (pipeline/learn_config.h)
  std::filesystem::path mocap;   // the mocap folder the config's paths are relative to
  std::filesystem::path out;     // the model file to write (temporary name, then renamed)
  int sources = 0;               // 0: the config's
  // Seed of the demixing starts; empty: the config's "search.seed" (default 1).
  std::optional<std::uint64_t> seed;
  std::filesystem::path report;  // empty: no learning report; else its folder
};

// Runs it. Throws InputError (io/input_error.h) for a bad config, clip or data set, naming the
// file and field; std::runtime_error for I/O failures. The caller checks beforehand that the
// mocap folder exists and that `out` and `report` can be written (their flags are the CLI's).
void run_learn_pipeline(const LearnRun& run);

}  // namespace crowdsynth::learn
