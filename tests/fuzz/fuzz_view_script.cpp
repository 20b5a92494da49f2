// libFuzzer target: parse_view_script (`crowdsynth view --script`, docs/viewer.md) on arbitrary
// text. Bad input must end in one InputError line "fuzz.txt[:line]: ..." of printable ASCII;
// whatever parses must be sorted by frame and within the documented limits, and parse again
// with --frames one past its last frame (and fail with --frames equal to it). Anything else is a
// finding.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/viewer/view_script.h"
#include "base/input_error.h"
#include "value_mutator.h"

namespace {

using crowdsynth::ScriptedEvent;
using crowdsynth::ViewEvent;

void check_message(const crowdsynth::InputError& e) {
  const std::string m = e.what();
  if (m.rfind("fuzz.txt:", 0) != 0 || m.size() > 300) std::abort();
  for (const char c : m)
    if (c < 0x20 || c >= 0x7f) std::abort();
}

bool within(float v, float limit) { return std::isfinite(v) && std::abs(v) <= limit; }

void check_events(const std::vector<ScriptedEvent>& events) {
  if (events.empty()) std::abort();
  for (size_t i = 0; i < events.size(); ++i) {
    const ScriptedEvent& s = events[i];
    if (s.frame < 0 || s.frame > 1000000000 || s.line < 1) std::abort();
    if (i > 0 && events[i - 1].frame > s.frame) std::abort();
    const ViewEvent& e = s.event;
    switch (e.type) {
      case ViewEvent::Type::Key:
        if (e.key == crowdsynth::ViewKey::Other) std::abort();
        if (e.key == crowdsynth::ViewKey::Digit && (e.digit < 1 || e.digit > 9)) std::abort();
        break;
      case ViewEvent::Type::Button:
      case ViewEvent::Type::Move:
        if (!within(e.x, 16384.0f) || !within(e.y, 16384.0f)) std::abort();
        break;
      case ViewEvent::Type::Scroll:
        if (!within(e.scroll, 100.0f)) std::abort();
        break;
      case ViewEvent::Type::Resize:
        if (e.x < 16.0f || e.x > 8192.0f || e.y < 16.0f || e.y > 8192.0f || e.x != std::floor(e.x) ||
            e.y != std::floor(e.y))
          std::abort();
        break;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace crowdsynth;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<ScriptedEvent> events;
  try {
    events = parse_view_script(text, "fuzz.txt");
  } catch (const InputError& e) {
    check_message(e);
    return 0;
  }
  check_events(events);
  // --frames: one past the last frame accepts the same events; the last frame itself does not.
  const int64_t last = events.back().frame;
  if (parse_view_script(text, "fuzz.txt", last + 1).size() != events.size()) std::abort();
  if (last > 0) {
    try {
      (void)parse_view_script(text, "fuzz.txt", last);
      std::abort();
    } catch (const InputError& e) {
      check_message(e);
    }
  }
  return 0;
}

// Value-level mutations (tests/fuzz/value_mutator.h): extreme numbers and reversed ranges in
// otherwise well-formed text, half of the time.
extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned seed) {
  return crowdsynth::fuzz::mutate_text_values(data, size, max_size, seed);
}
