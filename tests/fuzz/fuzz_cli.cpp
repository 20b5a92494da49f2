// libFuzzer target: the crowdsynth command line, parsed and never run. The input is split at
// newlines into arguments (argv[0] = "crowdsynth"). Every parse must end in an exit code or in
// "run the subcommand"; an exception escaping Cli::parse, a crash or a hang is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> args = {"crowdsynth"};
  std::string arg;
  for (size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\n') {
      args.push_back(arg);
      arg.clear();
    } else if (c != '\0') {  // argv strings cannot hold NUL
      arg.push_back(c);
    }
  }
  if (!arg.empty()) args.push_back(arg);
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  crowdsynth::Cli cli;
  (void)cli.parse(static_cast<int>(argv.size()), argv.data(), out, err);
  return 0;
}
