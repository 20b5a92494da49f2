#pragma once
// An 8-bit RGBA image in memory (row-major, tightly packed, first row = top of the image as
// stored in the file): the base-colour texture of a character, sRGB-encoded, with the colour
// its texels are multiplied by when drawn (glTF baseColorFactor).
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace crowdsynth {

struct TextureImage {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4 bytes; empty = no texture
  glm::vec4 factor{1.0f};     // linear RGBA multiplier of every (decoded, linear) texel; alpha unused

  bool empty() const { return rgba.empty(); }
};

}  // namespace crowdsynth
