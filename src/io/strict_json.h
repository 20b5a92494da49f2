#pragma once
// JSON parsing for the project's input files (scenes, character files, learner configs, joint
// maps): nlohmann::json's parser, plus a refusal of an object that repeats a key (the library
// keeps the last one: `"count": 4, "count": 1000000` passed silently).
#include <stdexcept>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace crowdsynth {

// Thrown by parse_json_strict for a repeated key: what() is "duplicate key 'K' in P" with P the
// object's path (e.g. "groups[0]", "the top level").
class DuplicateJsonKey : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// nlohmann::json::parse(text), throwing its parse errors as it does, and DuplicateJsonKey.
nlohmann::json parse_json_strict(std::string_view text);

}  // namespace crowdsynth
