#pragma once
// The viewer's on-screen status: two text lines above the frame,
//   "25.6 fps 39.1 ms | 150 characters"
//   "t 0.27 s x1 paused | group 2/6 east-bound: angry"
// Both numbers of the first line are one measurement, the smoothed frame time (fps = 1000 / ms),
// shown as "- fps - ms" until there is one.
// The second line is fitted to the window: the group name, then the style name, is shortened
// with "..." until the line fits (measured with the text band's own glyph metrics). Formatting
// allocates nothing (the viewer builds the lines every frame).
#include <array>
#include <cstdint>
#include <string_view>

#include "render/overlay_text.h"

namespace crowdsynth {

// What the status shows, for one frame.
struct ViewStatus {
  double frame_ms = 0.0;  // smoothed frame time in milliseconds; <= 0: not measured yet
  int characters = 0;
  double time = 0.0;  // simulated seconds
  double time_scale = 1.0;
  bool paused = false;
  int group = 0;  // selected group, 0-based
  int groups = 1;
  std::string_view group_name;
  std::string_view style;  // the selected group's dominant style
};

// The two lines, NUL-terminated.
struct ViewStatusLines {
  static constexpr size_t kCapacity = 160;
  std::array<char, kCapacity> first{}, second{};
  std::string_view first_view() const { return first.data(); }
  std::string_view second_view() const { return second.data(); }
};

// Writes the two lines of `s` into `out` so that the second fits `width` pixels of `band`
// (its margin() plus text_width()), shortening the group name and then the style name
// with "..." as needed. Names longer than 64 bytes are cut to 64 first. The first line is short
// enough for 640-pixel windows at the viewer's text scale for any count up to 1,000,000; in
// windows too narrow even for the shortened second line, the band cuts it at the right edge.
void format_view_status(const ViewStatus& s, TextBand& band, uint32_t width, ViewStatusLines& out);

}  // namespace crowdsynth
