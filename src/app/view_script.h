#pragma once
// Timed input for `crowdsynth view --script FILE`: the events a user would make, at given frame
// numbers, so tests (and demos) drive the viewer without a human. One command a line; blank
// lines and '#' comments are ignored; frames count from 0 and events of a frame are applied,
// in file order, before it is drawn:
//   at frame 5 click 640 360            left click (press + release) at pixel (x, y)
//   at frame 6 key 2                     a key: space . n + - tab 1..9 escape q, with an optional
//   at frame 7 key shift+tab             shift+ prefix (shift+1..9 selects a group)
//   at frame 8 drag left 100 100 300 120 press at (x0, y0), move to (x1, y1), release (left,
//                                        right or middle button)
//   at frame 9 scroll 2                  wheel notches (positive zooms in)
//   at frame 10 resize 480 270           resize the window to width x height pixels (16..8192)
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "app/view_input.h"

namespace crowdsynth {

struct ScriptedEvent {
  int64_t frame = 0;
  ViewEvent event;
};

// Parses script text; `source` names the file in messages. Throws InputError
// "<source>:<line>: <problem>" for an unknown command or key, a missing or extra word, a
// negative frame or a non-numeric value. The result is sorted by frame (stable: file order
// within a frame).
std::vector<ScriptedEvent> parse_view_script(const std::string& text, const std::string& source);
// Reads and parses a script file (InputError when it cannot be read).
std::vector<ScriptedEvent> load_view_script(const std::filesystem::path& path);

}  // namespace crowdsynth
