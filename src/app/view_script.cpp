#include "app/view_script.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "io/input_error.h"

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

class LineReader {
 public:
  LineReader(const std::vector<std::string>& words, const std::string& where) : words_(words), where_(where) {}
  const std::string& word(const char* what) {
    if (next_ >= words_.size()) throw InputError(where_ + ": missing " + what);
    return words_[next_++];
  }
  double number(const char* what) {
    const std::string& w = word(what);
    size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(w, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != w.size() || !std::isfinite(v)) throw InputError(where_ + ": " + what + " '" + w + "' is not a number");
    return v;
  }
  void end() {
    if (next_ < words_.size()) throw InputError(where_ + ": unexpected '" + words_[next_] + "' at the end of the line");
  }

 private:
  const std::vector<std::string>& words_;
  const std::string& where_;
  size_t next_ = 0;
};

ViewEvent key_event(std::string name, const std::string& where) {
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
  throw InputError(where + ": unknown key '" + name + "' (keys: space . n + - tab 1..9 escape q, optionally shift+)");
}

MouseButton button_named(const std::string& name, const std::string& where) {
  if (name == "left") return MouseButton::Left;
  if (name == "right") return MouseButton::Right;
  if (name == "middle") return MouseButton::Middle;
  throw InputError(where + ": unknown mouse button '" + name + "' (left, right or middle)");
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

}  // namespace

std::vector<ScriptedEvent> parse_view_script(const std::string& text, const std::string& source) {
  std::vector<ScriptedEvent> out;
  std::istringstream lines(text);
  std::string line;
  for (int n = 1; std::getline(lines, line); ++n) {
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream split(line);
    std::vector<std::string> words;
    for (std::string w; split >> w;) words.push_back(w);
    if (words.empty()) continue;
    const std::string where = source + ":" + std::to_string(n);
    LineReader r(words, where);
    if (r.word("'at'") != "at") throw InputError(where + ": a line starts with 'at frame N', not '" + words[0] + "'");
    if (r.word("'frame'") != "frame") throw InputError(where + ": expected 'frame' after 'at'");
    const double frame = r.number("frame number");
    if (frame < 0 || frame != std::floor(frame) || frame > 1e12)
      throw InputError(where + ": frame number must be a whole number >= 0");
    const int64_t f = int64_t(frame);
    const std::string command = r.word("command (click, key, drag, scroll or resize)");
    if (command == "click") {
      const double x = r.number("x"), y = r.number("y");
      out.push_back({f, pointer(ViewEvent::Type::Button, MouseButton::Left, true, x, y)});
      out.push_back({f, pointer(ViewEvent::Type::Button, MouseButton::Left, false, x, y)});
    } else if (command == "key") {
      out.push_back({f, key_event(r.word("key name"), where)});
    } else if (command == "drag") {
      const MouseButton b = button_named(r.word("mouse button"), where);
      const double x0 = r.number("x0"), y0 = r.number("y0"), x1 = r.number("x1"), y1 = r.number("y1");
      out.push_back({f, pointer(ViewEvent::Type::Button, b, true, x0, y0)});
      out.push_back({f, pointer(ViewEvent::Type::Move, b, false, x1, y1)});
      out.push_back({f, pointer(ViewEvent::Type::Button, b, false, x1, y1)});
    } else if (command == "scroll") {
      ViewEvent e;
      e.type = ViewEvent::Type::Scroll;
      e.scroll = float(r.number("wheel notches"));
      out.push_back({f, e});
    } else if (command == "resize") {
      const double w = r.number("width"), h = r.number("height");
      if (w < 16 || w > 8192 || h < 16 || h > 8192 || w != std::floor(w) || h != std::floor(h))
        throw InputError(where + ": resize needs whole numbers of pixels in 16..8192");
      ViewEvent e;
      e.type = ViewEvent::Type::Resize;
      e.x = float(w);
      e.y = float(h);
      out.push_back({f, e});
    } else {
      throw InputError(where + ": unknown command '" + command + "' (click, key, drag, scroll or resize)");
    }
    r.end();
  }
  std::stable_sort(out.begin(), out.end(), [](const ScriptedEvent& a, const ScriptedEvent& b) { return a.frame < b.frame; });
  return out;
}

std::vector<ScriptedEvent> load_view_script(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("--script: cannot read " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return parse_view_script(text.str(), path.filename().string());
}

}  // namespace crowdsynth
