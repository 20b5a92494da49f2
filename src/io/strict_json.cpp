#include "io/strict_json.h"

#include <algorithm>
#include <cstddef>
#include <set>
#include <stdexcept>
#include <vector>

#include "base/input_error.h"

namespace crowdsynth {
namespace {

// An object that repeats a key: what() is "duplicate key 'K' in P".
class DuplicateJsonKey : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One open object or array of the document being parsed.
struct Open {
  bool array = false;
  std::set<std::string> keys;  // objects: the keys seen so far
  std::string key;             // objects: the key of the member being parsed
  size_t elements = 0;         // arrays: the elements begun so far
};

std::string path_of(const std::vector<Open>& open) {
  std::string p;
  for (size_t i = 0; i + 1 < open.size(); ++i) {  // the innermost one is the object itself
    if (open[i].array)
      p += "[" + std::to_string(open[i].elements - 1) + "]";
    else
      p += (p.empty() ? "" : ".") + open[i].key;
  }
  return p.empty() ? "the top level" : p;
}

// nlohmann::json::parse(text) with a callback that throws DuplicateJsonKey for a repeated key.
nlohmann::json parse_refusing_duplicate_keys(std::string_view text) {
  using Event = nlohmann::json::parse_event_t;
  std::vector<Open> open;
  auto begin_element = [&]() {
    if (!open.empty() && open.back().array) ++open.back().elements;
  };
  const nlohmann::json::parser_callback_t check = [&](int, Event event, nlohmann::json& parsed) {
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        begin_element();
        open.push_back(Open{event == Event::array_start, {}, {}, 0});
        break;
      case Event::key: {
        Open& o = open.back();
        o.key = parsed.get<std::string>();
        if (!o.keys.insert(o.key).second)
          throw DuplicateJsonKey("duplicate key '" + o.key + "' in " + path_of(open));
        break;
      }
      case Event::value:
        begin_element();
        break;
      case Event::object_end:
      case Event::array_end:
        if (!open.empty()) open.pop_back();
        break;
    }
    return true;
  };
  return nlohmann::json::parse(text.begin(), text.end(), check);
}

// "LINE:COLUMN" of the character at 1-based byte `byte` of `text` (nlohmann's parse_error::byte:
// the byte it stopped at, one past the end for a cut-off document): lines end at '\n' (so "\r\n"
// counts once), columns count UTF-8 code points (continuation bytes 10xxxxxx are not counted).
std::string line_and_column(std::string_view text, size_t byte) {
  const size_t before = std::min(byte > 0 ? byte - 1 : 0, text.size());
  size_t line = 1, column = 1;
  for (size_t i = 0; i < before; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      column = 1;
    } else if ((c & 0xC0) != 0x80) {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

// The library's reason without its id and position: "[json.exception.parse_error.101] parse
// error at line 3, column 5: syntax error while parsing ..." -> "syntax error while parsing ...".
std::string reason_of(const nlohmann::json::exception& e) {
  std::string what = e.what();
  const size_t id_end = what.find("] ");
  if (what.rfind("[json.exception.", 0) == 0 && id_end != std::string::npos)
    what = what.substr(id_end + 2);
  if (what.rfind("parse error", 0) == 0) {
    const size_t colon = what.find(": ");
    if (colon != std::string::npos) what = what.substr(colon + 2);
  }
  return what;
}

}  // namespace

nlohmann::json parse_json_input(std::string_view text, const std::string& source) {
  try {
    return parse_refusing_duplicate_keys(text);
  } catch (const DuplicateJsonKey& e) {
    throw InputError(source + ": " + e.what());
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(source + ":" + line_and_column(text, e.byte) + ": invalid JSON (" +
                     reason_of(e) + ")");
  } catch (const nlohmann::json::exception& e) {
    // Not a syntax error but a value the library cannot hold (out_of_range.406, a number literal
    // beyond double: "1e999"); the reason quotes the literal.
    throw InputError(source + ": invalid JSON (" + reason_of(e) + ")");
  }
}

}  // namespace crowdsynth
