#include "app/viewer/view_status.h"

#include <algorithm>
#include <cstdio>

namespace crowdsynth {
namespace {

// Longest name kept before fitting: a name this long never fits a line anyway.
constexpr size_t kMaxName = 64;

// "name" or its first `keep` bytes followed by "...".
void shorten(std::string_view name, size_t keep, std::array<char, kMaxName + 4>& out) {
  const size_t n = std::min({name.size(), keep, kMaxName});
  std::copy_n(name.data(), n, out.data());
  size_t end = n;
  if (n < name.size()) {
    for (int d = 0; d < 3; ++d) out[end++] = '.';
  }
  out[end] = '\0';
}

// Longer text than the capacity is cut (it would not fit any window's line anyway).
void second_line(const ViewStatus& s, const char* group, const char* style, ViewStatusLines& out) {
  const int n = std::snprintf(out.second.data(), out.second.size(),
                              "t %.2f s x%g%s | group %d/%d %s: %s", s.time, s.time_scale,
                              s.paused ? " paused" : "", s.group + 1, s.groups, group, style);
  if (n < 0) out.second[0] = '\0';
}

}  // namespace

void format_view_status(const ViewStatus& s, TextBand& band, uint32_t width, ViewStatusLines& out) {
  const double ms = s.frame_ms;
  const int n = ms > 0.0
                    ? std::snprintf(out.first.data(), out.first.size(),
                                    "%.1f fps %.1f ms | %d characters", 1e3 / ms, ms, s.characters)
                    : std::snprintf(out.first.data(), out.first.size(),
                                    "- fps - ms | %d characters", s.characters);
  if (n < 0) out.first[0] = '\0';
  const auto fits = [&] { return band.margin() + band.text_width(out.second_view()) <= width; };
  std::array<char, kMaxName + 4> group{}, style{};
  shorten(s.group_name, kMaxName, group);
  shorten(s.style, kMaxName, style);
  second_line(s, group.data(), style.data(), out);
  // The group name first (it is the scene's, of any length), then the style's, down to "...".
  for (size_t keep = std::min(s.group_name.size(), kMaxName); !fits() && keep > 0;) {
    shorten(s.group_name, --keep, group);
    second_line(s, group.data(), style.data(), out);
  }
  for (size_t keep = std::min(s.style.size(), kMaxName); !fits() && keep > 0;) {
    shorten(s.style, --keep, style);
    second_line(s, group.data(), style.data(), out);
  }
}

}  // namespace crowdsynth
