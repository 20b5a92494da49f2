// libFuzzer target: parse_learn_config on arbitrary text. A scratch folder holds one mocap clip
// (mocap/walk.bvh) and one joint map (joint_maps/map.json), so configs naming them get past the
// existence checks. Bad input must end in InputError; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "base/input_error.h"
#include "pipeline/learn_config.h"
#include "value_mutator.h"

namespace {

std::filesystem::path scratch_folder() {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("crowdsynth_fuzz_learn_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir / "mocap");
  std::filesystem::create_directories(dir / "joint_maps");
  std::ofstream(dir / "mocap" / "walk.bvh") << "HIERARCHY\n";
  std::ofstream(dir / "joint_maps" / "map.json") << "{}\n";
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path dir = scratch_folder();
  try {
    const auto config = crowdsynth::learn::parse_learn_config(
        std::string(reinterpret_cast<const char*>(data), size), dir / "fuzz.json", dir / "mocap");
    (void)config;
  } catch (const crowdsynth::InputError&) {
  }
  return 0;
}

// Value-level mutations (tests/fuzz/value_mutator.h): extreme numbers and reversed ranges in
// otherwise well-formed text, half of the time.
extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned seed) {
  return crowdsynth::fuzz::mutate_text_values(data, size, max_size, seed);
}
