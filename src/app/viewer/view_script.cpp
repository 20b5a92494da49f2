#include "app/viewer/view_script.h"

#include <algorithm>
#include <cmath>
#include <string_view>
#include <system_error>

#include "base/input_error.h"
#include "io/input_file.h"
#include "io/text_token.h"

namespace crowdsynth {
namespace {

struct KeyName {
  const char* name;
  ViewKey key;
  int digit;
};
constexpr KeyName kKeys[] = {{"space", ViewKey::Space, 0}, {".", ViewKey::Period, 0}, {"period", ViewKey::Period, 0},
                             {"n", ViewKey::N, 0},         {"+", ViewKey::Plus, 0},   {"plus", ViewKey::Plus, 0},
                             {"-", ViewKey::Minus, 0},     {"minus", ViewKey::Minus, 0}, {"tab", ViewKey::Tab, 0},
                             {"escape", ViewKey::Escape, 0}, {"q", ViewKey::Q, 0}};

// Limits of a script (docs/viewer.md): frames as --frames allows; coordinates twice the largest
// window side (8192, --width/--height), as a drag may leave the window; a wheel sends one notch
// an event, so 100 is far above anything real; a line fits any command with room for a comment.
constexpr double kMaxFrame = 1e9;
constexpr double kMaxCoordinate = 16384.0;
constexpr double kMaxNotches = 100.0;
constexpr size_t kMaxLineBytes = 4096;

class LineReader {
 public:
  LineReader(const std::vector<std::string_view>& words, const std::string& where) : words_(words), where_(where) {}
  std::string_view word(const char* what) {
    if (next_ >= words_.size()) throw InputError(where_ + ": missing " + what);
    return words_[next_++];
  }
  // A decimal number in [lo, hi] (whole when `whole`); `range` says the allowed values.
  double number(const char* what, double lo, double hi, bool whole, const char* range) {
    const std::string_view w = word(what);
    double v = 0.0;
    const NumberStatus status = parse_decimal(w, v);
    if (status == NumberStatus::Syntax || status == NumberStatus::NotFinite)
      throw InputError(where_ + ": " + what + " " + quote_token(w) + " is not a number");
    if (status == NumberStatus::OutOfRange || v < lo || v > hi || (whole && v != std::floor(v)))
      throw InputError(where_ + ": " + what + " " + quote_token(w) + " is out of range (" + range + ")");
    return v;
  }
  double coordinate(const char* what) {
    return number(what, -kMaxCoordinate, kMaxCoordinate, false, "pixels in -16384..16384");
  }
  void end() {
    if (next_ < words_.size())
      throw InputError(where_ + ": unexpected " + quote_token(words_[next_]) + " at the end of the line");
  }

 private:
  const std::vector<std::string_view>& words_;
  const std::string& where_;
  size_t next_ = 0;
};

ViewEvent key_event(std::string_view word, const std::string& where) {
  std::string name(word);
  ViewEvent e;
  e.type = ViewEvent::Type::Key;
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (name.rfind("shift+", 0) == 0) {
    e.shift = true;
    name = name.substr(6);
  }
  if (name.size() == 1 && name[0] >= '1' && name[0] <= '9') {
    e.key = ViewKey::Digit;
    e.digit = name[0] - '0';
    return e;
  }
  for (const KeyName& k : kKeys)
    if (name == k.name) {
      e.key = k.key;
      return e;
    }
  throw InputError(where + ": unknown key " + quote_token(word) + " (keys: space . n + - tab 1..9 escape q, optionally shift+)");
}

MouseButton button_named(std::string_view name, const std::string& where) {
  if (name == "left") return MouseButton::Left;
  if (name == "right") return MouseButton::Right;
  if (name == "middle") return MouseButton::Middle;
  throw InputError(where + ": unknown mouse button " + quote_token(name) + " (left, right or middle)");
}

ViewEvent pointer(ViewEvent::Type type, MouseButton b, bool pressed, double x, double y) {
  ViewEvent e;
  e.type = type;
  e.button = b;
  e.pressed = pressed;
  e.x = float(x);
  e.y = float(y);
  return e;
}

// The words of one line: separated by spaces and tabs, up to a '#' comment.
std::vector<std::string_view> split_words(std::string_view line) {
  if (const size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

}  // namespace

std::vector<ScriptedEvent> parse_view_script(const std::string& text, const std::string& source, int64_t frames) {
  std::vector<ScriptedEvent> out;
  std::string_view rest(text);
  if (rest.substr(0, 3) == "\xEF\xBB\xBF") rest.remove_prefix(3);  // UTF-8 byte order mark
  for (int64_t n = 1; !rest.empty(); ++n) {
    const size_t newline = rest.find('\n');
    std::string_view line = rest.substr(0, newline);
    rest.remove_prefix(newline == std::string_view::npos ? rest.size() : newline + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);  // CRLF
    const std::string where = source + ":" + std::to_string(n);
    if (line.size() > kMaxLineBytes)
      throw InputError(where + ": line is " + std::to_string(line.size()) + " bytes long (at most 4096)");
    const std::vector<std::string_view> words = split_words(line);
    if (words.empty()) continue;
    LineReader r(words, where);
    if (r.word("'at'") != "at")
      throw InputError(where + ": a line starts with 'at frame N', not " + quote_token(words[0]));
    if (r.word("'frame'") != "frame")
      throw InputError(where + ": expected 'frame' after 'at', not " + quote_token(words[1]));
    const auto f = int64_t(r.number("frame number", 0.0, kMaxFrame, true, "whole numbers 0..1000000000"));
    if (frames > 0 && f >= frames)
      throw InputError(where + ": frame " + std::to_string(f) + " is never shown (--frames " + std::to_string(frames) +
                       " shows frames 0.." + std::to_string(frames - 1) + ")");
    const std::string_view command = r.word("command (click, key, drag, scroll or resize)");
    const auto add = [&](const ViewEvent& e) { out.push_back({f, e, n}); };
    if (command == "click") {
      const double x = r.coordinate("x"), y = r.coordinate("y");
      add(pointer(ViewEvent::Type::Button, MouseButton::Left, true, x, y));
      add(pointer(ViewEvent::Type::Button, MouseButton::Left, false, x, y));
    } else if (command == "key") {
      add(key_event(r.word("key name"), where));
    } else if (command == "drag") {
      const MouseButton b = button_named(r.word("mouse button"), where);
      const double x0 = r.coordinate("x0"), y0 = r.coordinate("y0"), x1 = r.coordinate("x1"), y1 = r.coordinate("y1");
      add(pointer(ViewEvent::Type::Button, b, true, x0, y0));
      add(pointer(ViewEvent::Type::Move, b, false, x1, y1));
      add(pointer(ViewEvent::Type::Button, b, false, x1, y1));
    } else if (command == "scroll") {
      ViewEvent e;
      e.type = ViewEvent::Type::Scroll;
      e.scroll = float(r.number("wheel notches", -kMaxNotches, kMaxNotches, false, "-100..100"));
      add(e);
    } else if (command == "resize") {
      ViewEvent e;
      e.type = ViewEvent::Type::Resize;
      e.x = float(r.number("width", 16.0, 8192.0, true, "whole pixels 16..8192"));
      e.y = float(r.number("height", 16.0, 8192.0, true, "whole pixels 16..8192"));
      add(e);
    } else {
      throw InputError(where + ": unknown command " + quote_token(command) + " (click, key, drag, scroll or resize)");
    }
    r.end();
  }
  if (out.empty()) throw InputError(source + ": no commands (an empty script; see docs/viewer.md for the format)");
  std::stable_sort(out.begin(), out.end(), [](const ScriptedEvent& a, const ScriptedEvent& b) { return a.frame < b.frame; });
  return out;
}

std::vector<ScriptedEvent> load_view_script(const std::filesystem::path& path, int64_t frames) {
  // 4 MiB: a script line is under 100 bytes; 40,000 commands are far beyond a test's needs.
  return parse_view_script(read_input_text(path, "script", uintmax_t{4} << 20), path.string(), frames);
}

}  // namespace crowdsynth
