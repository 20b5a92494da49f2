#include "app/cli.h"

#include <fcntl.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <exception>
#include <string>

#include "app/progress.h"
#include "base/input_error.h"

namespace crowdsynth {

namespace {

// CLI11's messages in the project's style: "--fps: value nan ..." and "the following argument
// was not expected" rather than "--fps: Value nan" and "The following ...": a capital that starts
// the message or follows ": " is lowered when a lower-case letter or a space follows it (so
// "A subcommand" becomes "a subcommand" and "JSON" stays).
std::string project_case(std::string m) {
  for (size_t i = 0; i < m.size(); ++i) {
    const bool starts = i == 0 || (i >= 2 && m[i - 2] == ':' && m[i - 1] == ' ');
    const bool word = i + 1 < m.size() && (std::islower(static_cast<unsigned char>(m[i + 1])) || m[i + 1] == ' ');
    if (starts && word && std::isupper(static_cast<unsigned char>(m[i])))
      m[i] = static_cast<char>(std::tolower(static_cast<unsigned char>(m[i])));
  }
  return m;
}

}  // namespace

Cli::Cli() : app_{"crowdsynth: learned movement primitives for large animated crowds", "crowdsynth"} {
  app_.set_version_flag("--version", std::string("crowdsynth ") + CROWDSYNTH_VERSION);
  app_.add_flag("-q,--quiet", quiet_, "Print errors only: no reports, tables or progress (before or after the subcommand)");
  app_.fallthrough();  // --quiet after the subcommand too
  app_.require_subcommand(1, 1);
  commands_ = {add_render_command(app_), add_info_command(app_), add_bench_command(app_),
               add_learn_command(app_), add_simulate_command(app_), add_export_bvh_command(app_),
               add_export_gltf_command(app_), add_view_command(app_)};
}

std::optional<int> Cli::parse(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  // An unknown option before the subcommand: named (CLI11 would only say that a subcommand is
  // required).
  int first = 1;
  while (first < argc && (std::string(argv[first]) == "-q" || std::string(argv[first]) == "--quiet")) ++first;
  if (first < argc && argv[first][0] == '-') {
    const std::string flag = argv[first];
    const std::string name = flag.substr(0, flag.find('='));
    if (name != "-h" && name != "--help" && name != "--version") {
      err << "crowdsynth: error: unknown option " << name
          << " (the options before a subcommand are --help, --version and --quiet)\nRun with --help for usage.\n";
      return kExitBadInput;
    }
  }
  if (first < argc && argv[first][0] != '-') {
    bool known = false;
    std::string names;
    for (const Command& c : commands_) {
      known |= c.app->get_name() == argv[first];
      names += (names.empty() ? "" : ", ") + c.app->get_name();
    }
    if (!known) {
      err << "crowdsynth: error: unknown subcommand '" << argv[first] << "' (known: " << names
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
    err << "crowdsynth: error: " << project_case(e.what()) << "\nRun with --help for usage.\n";
    return kExitBadInput;
  }
  return std::nullopt;
}

int Cli::run(std::ostream& err) {
  // --quiet: standard output and error go to /dev/null for the subcommand (its reports, tables,
  // notes and warnings); this function's error line still reaches the original standard error.
  int error_fd = -1;
  if (quiet_) {
    Progress::set_quiet(true);
    std::fflush(stdout);
    std::fflush(stderr);
    error_fd = ::fcntl(STDERR_FILENO, F_DUPFD_CLOEXEC, 3);
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (error_fd < 0 || null < 0 || ::dup2(null, STDOUT_FILENO) < 0 || ::dup2(null, STDERR_FILENO) < 0) {
      err << "crowdsynth: error: --quiet: cannot send the output to /dev/null: " << std::strerror(errno) << "\n";
      return kExitFailure;
    }
    ::close(null);
  }
  const auto report = [&](const char* what) {
    const std::string line = std::string("crowdsynth: error: ") + what + "\n";
    if (error_fd < 0) {
      err << line;
      return;
    }
    for (size_t done = 0; done < line.size();) {
      const ssize_t n = ::write(error_fd, line.data() + done, line.size() - done);
      if (n <= 0) break;
      done += size_t(n);
    }
  };
  try {
    for (const Command& c : commands_)
      if (c.app->parsed()) return c.run();
  } catch (const InputError& e) {
    report(e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    report(e.what());
    return kExitFailure;
  }
  return kExitFailure;
}

}  // namespace crowdsynth
