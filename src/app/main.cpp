// crowdsynth command line. Subcommands are registered from src/app/cmd_*.cpp (see app/cli.h);
// errors are printed as "crowdsynth: error: ..." with exit code 2 for bad input (InputError, bad
// flags) and 1 for everything else.
#include <iostream>

#include "app/cli.h"

int main(int argc, char** argv) {
  crowdsynth::Cli cli;
  if (const auto code = cli.parse(argc, argv, std::cout, std::cerr)) return *code;
  return cli.run(std::cerr);
}
