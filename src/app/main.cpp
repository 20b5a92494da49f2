// crowdsynth command line. Subcommands are registered from src/app/cmd_*.cpp (see app/cli.h);
// errors are printed as "crowdsynth: error: ..." with exit code 2 for bad input (InputError, bad
// flags) and 1 for everything else.
#include <malloc.h>

#include <csignal>
#include <iostream>

#include "app/cli.h"

namespace {

// The CPU Vulkan driver (lavapipe) allocates and frees several large blocks per draw. With
// glibc's defaults each frame then maps fresh pages (or gets its trimmed heap top back) and
// faults on every one of them: 5,700 page faults per frame of `crowdsynth bench --counts 1000`,
// 310 with these settings (perf stat -e page-faults, 20 frames), and the frame's shadow and
// draw passes took about half as long. Blocks under 32 MiB (glibc's largest mmap threshold) now
// come from the heap, and the heap keeps up to 1 GiB of freed memory instead of returning it.
void keep_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

}  // namespace

int main(int argc, char** argv) {
  keep_freed_memory();
  // A closed stdout or stderr (`render ... 2>&1 | head -1`) makes writes fail with EPIPE instead
  // of killing the render with SIGPIPE: its frames still complete (ffmpeg, spawned by the video
  // writer, gets the default action back).
  std::signal(SIGPIPE, SIG_IGN);
  crowdsynth::Cli cli;
  if (const auto code = cli.parse(argc, argv, std::cout, std::cerr)) return *code;
  return cli.run(std::cerr);
}
