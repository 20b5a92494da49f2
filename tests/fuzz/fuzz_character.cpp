// libFuzzer target: parse_character_file on arbitrary text (character JSON, docs/characters.md).
// Bad input must end in InputError; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "base/input_error.h"
#include "io/character_file.h"
#include "value_mutator.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace crowdsynth;
  try {
    const CharacterFile f = parse_character_file(
        std::string(reinterpret_cast<const char*>(data), size), "fuzz.json", "/nonexistent");
    (void)f.joint_map.pairs.size();
  } catch (const InputError&) {
  }
  return 0;
}

// Value-level mutations (tests/fuzz/value_mutator.h): extreme numbers and reversed ranges in
// otherwise well-formed text, half of the time.
extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned seed) {
  return crowdsynth::fuzz::mutate_text_values(data, size, max_size, seed);
}
