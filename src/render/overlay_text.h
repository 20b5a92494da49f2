#pragma once
// The viewer's on-screen text line: ASCII text rasterized on the CPU into an 8-bit band of
// pixels (stb_easy_font's glyph quads, each scaled to scale x scale pixels) that the viewer
// copies over the top of the frame. Neutral greys only (white text on a dark grey band), so the
// bytes are the same in RGBA and BGRA images. Rasterizing allocates nothing.
#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace crowdsynth {

class TextBand {
 public:
  // Glyph pixels are scale x scale; the band is `width` pixels wide and height() tall.
  // Throws std::invalid_argument for a zero width or a scale outside 1..8.
  TextBand(uint32_t width, uint32_t scale);

  uint32_t width() const { return width_; }
  // One text line of stb_easy_font (12 font pixels) plus a margin of 2 font pixels: 14 x scale.
  uint32_t height() const { return 14 * scale_; }
  size_t byte_size() const { return size_t(width_) * height() * 4; }

  // Fills `out` (byte_size() bytes, rows of width() 4-byte pixels) with the band and `text`
  // drawn from its top-left margin. Text past the right edge or past kMaxChars is cut off.
  // Throws std::invalid_argument when `out` is too small.
  void draw(std::string_view text, std::span<uint8_t> out);

  // Width in pixels that `text` takes at this scale (without the margin).
  uint32_t text_width(std::string_view text);
  // Pixels left of (and above) the text: kMargin font pixels at this scale. Text fits the band
  // when margin() + text_width(text) <= width().
  uint32_t margin() const { return kMargin * scale_; }

  static constexpr uint32_t kMargin = 2;  // font pixels left of and above the text

  static constexpr size_t kMaxChars = 255;
  static constexpr uint8_t kBackground = 24;  // band grey level
  static constexpr uint8_t kInk = 255;        // text grey level

 private:
  size_t copy_text(std::string_view text);

  uint32_t width_, scale_;
  std::array<char, kMaxChars + 1> text_{};
  std::vector<uint8_t> quads_;  // stb_easy_font vertex scratch (16 bytes a vertex, 4 a quad)
};

}  // namespace crowdsynth
