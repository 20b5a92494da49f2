// libFuzzer target: decode_model on arbitrary bytes. Whatever it accepts must encode and decode
// again to the same bytes (the model file has one encoding per model). Bad input must end in
// InputError; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "io/input_error.h"
#include "io/model_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace crowdsynth;
  SynergyModel model;
  try {
    model = decode_model(std::span<const uint8_t>(data, size), "fuzz.csm");
  } catch (const InputError&) {
    return 0;
  }
  const std::vector<uint8_t> once = encode_model(model);
  const std::vector<uint8_t> twice = encode_model(decode_model(once, "fuzz.csm (re-encoded)"));
  if (once != twice) std::abort();  // encode(decode(encode(m))) differs from encode(m)
  return 0;
}
