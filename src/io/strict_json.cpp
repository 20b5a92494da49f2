#include "io/strict_json.h"

#include <cstddef>
#include <set>
#include <vector>

namespace crowdsynth {
namespace {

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

}  // namespace

nlohmann::json parse_json_strict(std::string_view text) {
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

}  // namespace crowdsynth
