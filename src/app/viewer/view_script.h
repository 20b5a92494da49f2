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
// Words are separated by spaces or tabs; CRLF line endings and a UTF-8 byte order mark are
// accepted (files saved on Windows). Lines may come in any frame order (they are sorted).
// Frames are whole numbers in 0..1,000,000,000 (the largest --frames), pixel coordinates lie
// in -16384..16384 (twice the largest window side: a drag may leave the window), wheel notches
// in -100..100. A file without any command is an error, so that an empty or truncated file is
// not silently run as no script at all.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "app/viewer/view_input.h"

namespace crowdsynth {

struct ScriptedEvent {
  int64_t frame = 0;
  ViewEvent event;
  int64_t line = 0;  // 1-based line of the file the event comes from
};

// Parses script text; `source` names the file in messages. `frames` > 0 is the run's --frames:
// a command at a frame >= `frames` would never be applied and is an error. Throws InputError
// "<source>:<line>: <problem>" for an unknown command or key, a missing or extra word, a
// frame, coordinate, size or wheel value that is not a number or out of range, a line over
// 4096 bytes, and "<source>: <problem>" for a script without commands. Words are quoted in
// messages with non-printable bytes escaped. The result is sorted by frame (stable: file order
// within a frame).
std::vector<ScriptedEvent> parse_view_script(const std::string& text, const std::string& source, int64_t frames = 0);
// Reads and parses a script file (as parse_view_script, the path naming it); InputError
// "<path>: ..." when it is a folder or cannot be read.
std::vector<ScriptedEvent> load_view_script(const std::filesystem::path& path, int64_t frames = 0);

}  // namespace crowdsynth
