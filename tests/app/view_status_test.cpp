// The viewer's status lines (app/viewer/view_status.h): the exact text, fps and ms from one measurement,
// and the second line fitted to the window with the band's own glyph metrics.
#include "app/viewer/view_status.h"

#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "app/viewer/view_present.h"

namespace crowdsynth {
namespace {

ViewStatus typical() {
  ViewStatus s;
  s.frame_ms = 39.0625;  // 25.6 fps
  s.characters = 150;
  s.time = 0.266667;
  s.time_scale = 1.0;
  s.paused = true;
  s.group = 1;
  s.groups = 6;
  s.group_name = "east-bound";
  s.style = "angry";
  return s;
}

bool fits(TextBand& band, std::string_view line, uint32_t width) {
  return band.margin() + band.text_width(line) <= width;
}

TEST(ViewStatus, TypicalLinesReadAsDocumented) {
  TextBand band(640, ViewPresenter::kTextScale);
  ViewStatusLines out;
  format_view_status(typical(), band, 640, out);
  EXPECT_EQ(out.first_view(), "25.6 fps 39.1 ms | 150 characters");
  EXPECT_EQ(out.second_view(), "t 0.27 s x1 paused | group 2/6 east-bound: angry");
  EXPECT_TRUE(fits(band, out.first_view(), 640));
  EXPECT_TRUE(fits(band, out.second_view(), 640));
}

TEST(ViewStatus, FpsAndMillisecondsAreTheSameMeasurement) {
  TextBand band(640, ViewPresenter::kTextScale);
  ViewStatusLines out;
  for (double ms : {4.0, 16.6667, 33.3, 39.1, 104.2, 666.0}) {
    ViewStatus s = typical();
    s.frame_ms = ms;
    format_view_status(s, band, 640, out);
    double fps = 0.0, shown_ms = 0.0;
    ASSERT_EQ(std::sscanf(out.first.data(), "%lf fps %lf ms", &fps, &shown_ms), 2)
        << out.first_view();
    // Both are printed to 0.1: fps x ms = 1000 up to that rounding.
    EXPECT_NEAR(fps * shown_ms, 1000.0, 0.05 * (fps + shown_ms) + 1e-9) << out.first_view();
  }
  ViewStatus unmeasured = typical();
  unmeasured.frame_ms = 0.0;
  format_view_status(unmeasured, band, 640, out);
  EXPECT_EQ(out.first_view(), "- fps - ms | 150 characters");
}

TEST(ViewStatus, WorstCaseLinesFitA640PixelWindow) {
  TextBand band(640, ViewPresenter::kTextScale);
  ViewStatusLines out;
  ViewStatus s;
  s.frame_ms = 0.0123;     // 81300.8 fps
  s.characters = 1000000;  // the scene limit (crowd/scene.h)
  s.time = 3599.99;        // the longest scene (1 h)
  s.time_scale = 0.0625;   // the slowest time scale (app/viewer/view_input.h)
  s.paused = true;
  s.group = 19;
  s.groups = 20;
  const std::string name = "a group with a long descriptive name from the scene file, walking west";
  const std::string style = "straight";  // the longest style name of the embedded model
  s.group_name = name;
  s.style = style;
  format_view_status(s, band, 640, out);
  EXPECT_TRUE(fits(band, out.first_view(), 640)) << out.first_view();
  EXPECT_TRUE(fits(band, out.second_view(), 640)) << out.second_view();
  // The whole text would not fit: the group name was shortened with "...", its start kept (4
  // characters of it in this worst case; typical lines keep whole names, above).
  const std::string second(out.second_view());
  EXPECT_EQ(second.rfind("t 3599.99 s x0.0625 paused | group 20/20 a gr", 0), 0u) << second;
  EXPECT_NE(second.find("...: straight"), std::string::npos) << second;
  // Shortened no more than needed: one more character of the name would not fit.
  const size_t kept = second.find("...: ") - second.find("a group");
  const std::string longer =
      "t 3599.99 s x0.0625 paused | group 20/20 " + name.substr(0, kept + 1) + "...: " + style;
  if (kept + 1 < name.size()) {
    EXPECT_FALSE(fits(band, longer, 640)) << longer;
  }
}

TEST(ViewStatus, NamesAreKeptWhenTheWindowIsWideEnough) {
  TextBand band(1280, ViewPresenter::kTextScale);
  ViewStatusLines out;
  ViewStatus s = typical();
  const std::string name = "a group with a long descriptive name";
  s.group_name = name;
  format_view_status(s, band, 1280, out);
  EXPECT_EQ(out.second_view(),
            "t 0.27 s x1 paused | group 2/6 a group with a long descriptive name: angry");
  // The same status at 640 pixels shortens it, and the old one-line layout would not have fit.
  format_view_status(s, band, 640, out);
  EXPECT_TRUE(fits(band, out.second_view(), 640)) << out.second_view();
  EXPECT_NE(out.second_view().find("...: angry"), std::string_view::npos) << out.second_view();
  EXPECT_FALSE(fits(
      band, "25.6 fps 39.1 ms | 150 characters | t 0.27 s x1 paused | group 2/6 east-bound: angry",
      640));
}

TEST(ViewStatus, StyleIsShortenedWhenTheGroupNameIsNotEnough) {
  TextBand band(560, ViewPresenter::kTextScale);
  ViewStatusLines out;
  ViewStatus s = typical();
  const std::string style = "a_style_name_that_is_far_too_long_for_a_narrow_window";
  s.style = style;
  format_view_status(s, band, 560, out);
  const std::string second(out.second_view());
  EXPECT_TRUE(fits(band, second, 560)) << second;
  EXPECT_NE(second.find("group 2/6 ...: a_style"), std::string::npos) << second;
  EXPECT_EQ(second.substr(second.size() - 3), "...") << second;
}

}  // namespace
}  // namespace crowdsynth
