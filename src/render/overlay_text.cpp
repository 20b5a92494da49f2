#include "render/overlay_text.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#endif
#include <stb_easy_font.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace crowdsynth {
namespace {
// stb_easy_font's documented average is ~270 bytes of vertices per character; 512 leaves room
// for the densest glyphs.
constexpr size_t kQuadBytesPerChar = 512;
}  // namespace

TextBand::TextBand(uint32_t width, uint32_t scale) : width_(width), scale_(scale) {
  if (width == 0) throw std::invalid_argument("TextBand: width must be > 0");
  if (scale < 1 || scale > 8) throw std::invalid_argument("TextBand: scale must be 1..8");
  quads_.resize(kMaxChars * kQuadBytesPerChar);
}

size_t TextBand::copy_text(std::string_view text) {
  const size_t n = std::min(text.size(), kMaxChars);
  std::memcpy(text_.data(), text.data(), n);
  text_[n] = '\0';
  return n;
}

uint32_t TextBand::text_width(std::string_view text) {
  copy_text(text);
  return uint32_t(stb_easy_font_width(text_.data())) * scale_;
}

void TextBand::draw(std::string_view text, std::span<uint8_t> out) {
  if (out.size() < byte_size()) throw std::invalid_argument("TextBand::draw: output too small");
  const uint32_t h = height();
  for (size_t i = 0; i < byte_size(); i += 4) {
    out[i] = out[i + 1] = out[i + 2] = kBackground;
    out[i + 3] = 255;
  }
  copy_text(text);
  const int quads = stb_easy_font_print(float(kMargin), float(kMargin), text_.data(), nullptr, quads_.data(),
                                        int(quads_.size()));
  for (int q = 0; q < quads; ++q) {
    // Four vertices of 16 bytes (x, y, z floats, colour); the quads are axis-aligned rectangles.
    float lo[2] = {1e30f, 1e30f}, hi[2] = {-1e30f, -1e30f};
    for (int v = 0; v < 4; ++v) {
      float xy[2];
      std::memcpy(xy, quads_.data() + (size_t(q) * 4 + size_t(v)) * 16, sizeof(xy));
      for (int k = 0; k < 2; ++k) {
        lo[k] = std::min(lo[k], xy[k]);
        hi[k] = std::max(hi[k], xy[k]);
      }
    }
    const uint32_t x0 = uint32_t(std::lround(lo[0] * float(scale_))), x1 = uint32_t(std::lround(hi[0] * float(scale_)));
    const uint32_t y0 = uint32_t(std::lround(lo[1] * float(scale_))), y1 = uint32_t(std::lround(hi[1] * float(scale_)));
    for (uint32_t y = y0; y < std::min(y1, h); ++y)
      for (uint32_t x = x0; x < std::min(x1, width_); ++x) {
        uint8_t* p = out.data() + (size_t(y) * width_ + x) * 4;
        p[0] = p[1] = p[2] = kInk;
      }
  }
}

}  // namespace crowdsynth
