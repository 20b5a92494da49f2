// libFuzzer target: parse_bvh on arbitrary text, then the skeleton and every frame's pose of
// whatever it accepts. Bad input must end in InputError; anything else (another exception, a
// crash, a sanitizer report, a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "base/input_error.h"
#include "io/bvh.h"
#include "value_mutator.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace crowdsynth;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const BvhClip clip = parse_bvh(text, "fuzz.bvh");
    const Skeleton skeleton = skeleton_from_bvh(clip);
    std::vector<glm::quat> rotations(clip.joints.size());
    std::vector<glm::vec3> translations(clip.joints.size());
    for (int f = 0; f < clip.frame_count && f < 64; ++f) bvh_frame_pose(clip, f, rotations, translations);
    (void)skeleton;
  } catch (const InputError&) {
  }
  return 0;
}

// Value-level mutations (tests/fuzz/value_mutator.h): extreme numbers and reversed ranges in
// otherwise well-formed text, half of the time.
extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned seed) {
  return crowdsynth::fuzz::mutate_text_values(data, size, max_size, seed);
}
