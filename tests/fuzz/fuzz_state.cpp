// libFuzzer target: the crowd state reader (io/crowd_state.h) on arbitrary bytes. Bad input must
// end in InputError; whatever the reader accepts (version 1 or 2) must hold only finite values,
// in-range sizes and body types, and write back (CrowdStateWriter, same version) to the same bytes.
// Anything else is a finding.
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include "io/crowd_state.h"
#include "io/input_error.h"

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
