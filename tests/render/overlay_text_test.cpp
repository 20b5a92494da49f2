// The viewer's text band: background where there is no text, ink inside the text's extent only,
// and a scaled band that is the unscaled one with every pixel repeated (the same glyph quads).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "render/overlay_text.h"

namespace crowdsynth {
namespace {

int ink_pixels(const std::vector<uint8_t>& px) {
  int n = 0;
  for (size_t i = 0; i < px.size(); i += 4) n += px[i] == TextBand::kInk;
  return n;
}

TEST(TextBand, EmptyTextIsAllBackground) {
  TextBand band(200, 2);
  std::vector<uint8_t> px(band.byte_size(), 7);
  band.draw("", px);
  for (size_t i = 0; i < px.size(); i += 4) {
    ASSERT_EQ(px[i], TextBand::kBackground);
    ASSERT_EQ(px[i + 1], TextBand::kBackground);
    ASSERT_EQ(px[i + 2], TextBand::kBackground);
    ASSERT_EQ(px[i + 3], 255);
  }
}

TEST(TextBand, InkStaysInsideTheTextExtent) {
  TextBand band(400, 2);
  std::vector<uint8_t> px(band.byte_size());
  const std::string text = "fps 59.9 | 145 characters";
  band.draw(text, px);
  const uint32_t w = band.text_width(text);
  EXPECT_GT(ink_pixels(px), 200);
  for (uint32_t y = 0; y < band.height(); ++y)
    for (uint32_t x = 0; x < band.width(); ++x) {
      const bool ink = px[(size_t(y) * band.width() + x) * 4] == TextBand::kInk;
      if (ink) {
        ASSERT_GE(x, 4u);  // the margin: 2 font pixels at scale 2
        ASSERT_LT(x, 4u + w);
        ASSERT_GE(y, 4u);
      }
    }
  // More text, more ink; the same text, the same bytes.
  std::vector<uint8_t> longer(band.byte_size()), again(band.byte_size());
  band.draw(text + " | t 3.20 s", longer);
  band.draw(text, again);
  EXPECT_GT(ink_pixels(longer), ink_pixels(px));
  EXPECT_EQ(again, px);
}

TEST(TextBand, ScaleRepeatsPixels) {
  TextBand one(120, 1), three(360, 3);
  std::vector<uint8_t> a(one.byte_size()), b(three.byte_size());
  one.draw("Tab 1-9 +/-", a);
  three.draw("Tab 1-9 +/-", b);
  EXPECT_GT(ink_pixels(a), 20);
  for (uint32_t y = 0; y < three.height(); ++y)
    for (uint32_t x = 0; x < three.width(); ++x)
      ASSERT_EQ(b[(size_t(y) * three.width() + x) * 4], a[(size_t(y / 3) * one.width() + x / 3) * 4])
          << x << "," << y;
}

TEST(TextBand, LongTextIsClippedNotOverrun) {
  TextBand band(50, 2);
  std::vector<uint8_t> px(band.byte_size() + 64, 99);
  band.draw(std::string(1000, 'W'), px);
  for (size_t i = band.byte_size(); i < px.size(); ++i) ASSERT_EQ(px[i], 99) << "wrote past the band";
  std::vector<uint8_t> small(10);
  EXPECT_THROW(band.draw("x", small), std::invalid_argument);
  EXPECT_THROW(TextBand(0, 1), std::invalid_argument);
  EXPECT_THROW(TextBand(10, 9), std::invalid_argument);
}

}  // namespace
}  // namespace crowdsynth
