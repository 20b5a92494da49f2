// libFuzzer target: decode_model on arbitrary bytes. Whatever it accepts must encode and decode
// again to the same bytes (the model file has one encoding per model). Bad input must end in
// InputError; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>
#include <vector>

#include "base/input_error.h"
#include "io/checksum.h"
#include "io/model_file.h"
#include "value_mutator.h"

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

namespace {

// Recomputes a version-2 file's checksums (src/io/model_file.h) so that a mutated value reaches
// the value checks; a version-1 file has none.
void reseal_model(uint8_t* d, size_t n) {
  uint32_t version = 0, count = 0;
  if (n < 20) return;
  std::memcpy(&version, d + 8, 4);
  std::memcpy(&count, d + 12, 4);
  if (version != 2) return;
  const uint32_t head = crowdsynth::crc32_of({d, 16});
  std::memcpy(d + 16, &head, 4);
  size_t pos = 20;
  for (uint32_t s = 0; s < count && s < 64 && pos + 16 <= n; ++s) {
    uint64_t size = 0;
    std::memcpy(&size, d + pos + 8, 8);
    if (size > n - pos - 16) return;
    const size_t end = (pos + 16 + size + 3) / 4 * 4;
    if (end > n) return;
    const uint32_t crc = crowdsynth::crc32_of({d + pos + 8, end - pos - 8}, crowdsynth::crc32_of({d + pos, 4}));
    std::memcpy(d + pos + 4, &crc, 4);
    pos = end;
  }
}

}  // namespace

// Value-level mutations (tests/fuzz/value_mutator.h): extreme floats, doubles and counts in
// aligned fields, with the checksums recomputed (most of the time).
extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned seed) {
  return crowdsynth::fuzz::mutate_binary_values(data, size, max_size, seed, reseal_model);
}
