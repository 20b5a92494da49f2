// crowdsynth command line. Subcommands are registered from src/app/cmd_*.cpp; errors are
// printed as "crowdsynth: error: ..." with exit code 2 for bad input (InputError, bad flags)
// and 1 for everything else.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/command.h"
#include "io/input_error.h"

int main(int argc, char** argv) {
  using namespace crowdsynth;
  CLI::App app{"crowdsynth: learned movement primitives for large animated crowds"};
  app.set_version_flag("--version", std::string("crowdsynth ") + CROWDSYNTH_VERSION);
  app.require_subcommand(1, 1);
  std::vector<Command> commands = {add_render_command(app), add_info_command(app), add_bench_command(app),
                                   add_learn_command(app), add_simulate_command(app),
                                   add_export_bvh_command(app)};
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const Command& c : commands) {
      known |= c.app->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + c.app->get_name();
    }
    if (!known) {
      std::fprintf(stderr, "crowdsynth: error: unknown subcommand '%s' (known: %s)\nRun with --help for usage.\n",
                   argv[1], names.c_str());
      return kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "crowdsynth: error: %s\nRun with --help for usage.\n", e.what());
    return kExitBadInput;
  }
  try {
    for (const Command& c : commands)
      if (c.app->parsed()) return c.run();
  } catch (const InputError& e) {
    std::fprintf(stderr, "crowdsynth: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "crowdsynth: error: %s\n", e.what());
    return kExitFailure;
  }
  return kExitFailure;
}
