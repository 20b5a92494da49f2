#include "app/cli.h"

#include <exception>
#include <string>

#include "io/input_error.h"

namespace crowdsynth {

Cli::Cli() : app_{"crowdsynth: learned movement primitives for large animated crowds"} {
  app_.set_version_flag("--version", std::string("crowdsynth ") + CROWDSYNTH_VERSION);
  app_.require_subcommand(1, 1);
  commands_ = {add_render_command(app_), add_info_command(app_), add_bench_command(app_),
               add_learn_command(app_), add_simulate_command(app_), add_export_bvh_command(app_),
               add_export_gltf_command(app_), add_view_command(app_)};
}

std::optional<int> Cli::parse(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const Command& c : commands_) {
      known |= c.app->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + c.app->get_name();
    }
    if (!known) {
      err << "crowdsynth: error: unknown subcommand '" << argv[1] << "' (known: " << names
          << ")\nRun with --help for usage.\n";
      return kExitBadInput;
    }
  }
  try {
    app_.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app_.exit(e, out, err);
  } catch (const CLI::CallForAllHelp& e) {
    return app_.exit(e, out, err);
  } catch (const CLI::CallForVersion& e) {
    return app_.exit(e, out, err);
  } catch (const CLI::ParseError& e) {
    err << "crowdsynth: error: " << e.what() << "\nRun with --help for usage.\n";
    return kExitBadInput;
  }
  return std::nullopt;
}

int Cli::run(std::ostream& err) {
  try {
    for (const Command& c : commands_)
      if (c.app->parsed()) return c.run();
  } catch (const InputError& e) {
    err << "crowdsynth: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    err << "crowdsynth: error: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitFailure;
}

}  // namespace crowdsynth
