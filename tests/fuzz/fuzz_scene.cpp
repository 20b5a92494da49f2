// libFuzzer target: parse_scene on arbitrary text against the default model's style names.
// Bad input must end in InputError; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "crowd/scene.h"
#include "value_mutator.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace crowdsynth;
  // The styles of assets/default_model.csm, in model order (what `crowdsynth render --scene` uses).
  static const std::vector<std::string> styles = {"straight", "brisk", "veer_left", "veer_right",
                                                  "angry",    "elated", "rushed"};
  try {
    const Scene scene = parse_scene(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json", styles);
    (void)scene.count();
  } catch (const InputError&) {
  }
  return 0;
}

// Value-level mutations (tests/fuzz/value_mutator.h): extreme numbers and reversed ranges in
// otherwise well-formed text, half of the time.
extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned seed) {
  return crowdsynth::fuzz::mutate_text_values(data, size, max_size, seed);
}
