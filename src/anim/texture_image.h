#pragma once
// An 8-bit RGBA image in memory (row-major, tightly packed, first row = top of the image as
// stored in the file): the base-colour texture of a character, sRGB-encoded.
#include <cstdint>
#include <vector>

namespace crowdsynth {

struct TextureImage {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4 bytes; empty = no texture

  bool empty() const { return rgba.empty(); }
};

}  // namespace crowdsynth
