// libFuzzer target: parse_gltf_character on arbitrary bytes (.gltf JSON or .glb, detected from
// the content). External buffer URIs resolve against an empty scratch folder. Bad input must end
// in InputError; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "base/input_error.h"
#include "io/gltf_character.h"
#include "value_mutator.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() / ("crowdsynth_fuzz_gltf_" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  try {
    const crowdsynth::GltfCharacter c =
        crowdsynth::parse_gltf_character(std::vector<unsigned char>(data, data + size), "fuzz.gltf", dir);
    (void)c;
  } catch (const crowdsynth::InputError&) {
  }
  return 0;
}

// Value-level mutations (tests/fuzz/value_mutator.h): extreme numbers and reversed ranges in
// otherwise well-formed text, half of the time.
extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned seed) {
  return crowdsynth::fuzz::mutate_text_values(data, size, max_size, seed);
}
