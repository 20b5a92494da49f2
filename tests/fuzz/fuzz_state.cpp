// libFuzzer target: the crowd state reader (io/crowd_state.h) on arbitrary bytes. Bad input must
// end in InputError; whatever the reader accepts (version 1, 2 or 3) must hold only finite values,
// in-range sizes and body types, and write back (CrowdStateWriter, same version) to the same bytes.
// Anything else is a finding.
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "io/checksum.h"
#include "io/crowd_state.h"
#include "value_mutator.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace crowdsynth;
  const std::span<const uint8_t> bytes(data, size);
  std::vector<CrowdStateFrame> frames;
  CrowdStateHeader header;
  std::vector<CrowdStateTint> tints;
  CrowdStateBodies bodies;
  try {
    CrowdStateReader reader(bytes, "fuzz.csst");
    header = reader.header();
    tints = reader.tints();
    bodies = reader.bodies();
    frames.resize(reader.header().frames);
    for (uint64_t f = 0; f < reader.header().frames; ++f) reader.read_frame(f, frames[f]);
  } catch (const InputError&) {
    return 0;
  }
  for (const CrowdStateFrame& fr : frames) {
    for (float v : fr.y)
      if (!std::isfinite(v)) std::abort();
    for (const glm::vec4& c : fr.controls)
      if (!(c.w > 0.0f)) std::abort();
  }
  if (bodies.characters.size() != header.characters) std::abort();
  for (const CrowdStateBody& b : bodies.characters)
    if (b.type > bodies.files.size() || !(b.height_scale > 0.0f) || !(b.width_scale > 0.0f))
      std::abort();
  // Write it back and compare the bytes.
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("fuzz_state_" + std::to_string(::getpid()) + ".csst");
  {
    CrowdStateWriter writer(path, header, tints, bodies);
    for (const CrowdStateFrame& fr : frames) writer.add(fr);
    writer.finish();
  }
  std::ifstream in(path, std::ios::binary);
  const std::vector<uint8_t> again((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  std::filesystem::remove(path);
  if (again.size() != size || !std::equal(again.begin(), again.end(), data)) std::abort();
  return 0;
}

namespace {

// Recomputes a version-3 file's checksums (src/io/crowd_state.h) so that a mutated value reaches
// the value checks; versions 1 and 2 have none.
void reseal_state(uint8_t* d, size_t n) {
  if (n < 80) return;
  uint32_t version = 0, header_bytes = 0, characters = 0, styles = 0, sources = 0, table = 0;
  std::memcpy(&version, d + 8, 4);
  std::memcpy(&header_bytes, d + 12, 4);
  if (version != 3 || header_bytes != 80) return;
  std::memcpy(&characters, d + 16, 4);
  std::memcpy(&styles, d + 20, 4);
  std::memcpy(&sources, d + 24, 4);
  std::memcpy(&table, d + 68, 4);
  const uint64_t preamble = uint64_t(characters) * 44 + table;
  if (preamble <= n - 80) {
    const uint32_t crc = crowdsynth::crc32_of({d + 80, size_t(preamble)});
    std::memcpy(d + 72, &crc, 4);
  }
  const uint32_t head = crowdsynth::crc32_of({d, 76});
  std::memcpy(d + 76, &head, 4);
  const uint64_t floats = 7 + uint64_t(characters) * (4 + uint64_t(styles) + 2 * uint64_t(sources));
  for (uint64_t at = 80 + preamble; floats * 4 + 4 <= n && at <= n - (floats * 4 + 4); at += floats * 4 + 4) {
    const uint32_t crc = crowdsynth::crc32_of({d + at, size_t(floats * 4)});
    std::memcpy(d + at + floats * 4, &crc, 4);
  }
}

}  // namespace

// Value-level mutations (tests/fuzz/value_mutator.h): extreme floats, doubles and counts in
// aligned fields, with the checksums recomputed (most of the time).
extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned seed) {
  return crowdsynth::fuzz::mutate_binary_values(data, size, max_size, seed, reseal_state);
}
