#pragma once
// The crowdsynth command line as an object: the CLI11 app with every subcommand registered
// (src/app/cmd_*.cpp), parsed and run in two separate steps so that the parse alone can be tested
// and fuzzed (tests/fuzz/fuzz_cli.cpp) without running a subcommand.
#include <optional>
#include <ostream>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/command.h"

namespace crowdsynth {

class Cli {
 public:
  Cli();
  Cli(const Cli&) = delete;
  Cli& operator=(const Cli&) = delete;

  // Parses argv (argv[0] is the program name). Returns the exit code when the parse ends the
  // program: 0 after --help/--version (printed to `out`), kExitBadInput after an unknown
  // subcommand or bad flags (one "crowdsynth: error: ..." line plus a usage hint on `err`);
  // std::nullopt when exactly one subcommand was parsed and run() should follow. Runs nothing.
  std::optional<int> parse(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

  // Runs the parsed subcommand; InputError -> kExitBadInput, any other exception ->
  // kExitFailure, each reported as one "crowdsynth: error: ..." line on `err`.
  int run(std::ostream& err);

  // --quiet (-q, before or after the subcommand): print errors only. run() then sends the
  // subcommand's standard output and error to /dev/null (progress, reports, notes, warnings) and
  // writes its one error line, if any, to the original standard error instead of `err`.
  bool quiet() const { return quiet_; }

 private:
  CLI::App app_;
  bool quiet_ = false;
  std::vector<Command> commands_;
};

}  // namespace crowdsynth
