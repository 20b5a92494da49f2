#pragma once
// JSON parsing for the project's input files (scenes, character files, learner configs, joint
// maps): nlohmann::json's parser, plus a refusal of an object that repeats a key (the library
// keeps the last one: `"count": 4, "count": 1000000` passed silently), with every failure turned
// into an InputError that names the file and, for a syntax error, its line and column.
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace crowdsynth {

// Parses `text`, the contents of the file `source` (used in messages only). Throws InputError:
//   "SOURCE:LINE:COLUMN: invalid JSON (REASON)" for a syntax error, LINE and COLUMN 1-based at the
//     character where the library stopped reading: the last character of the offending token (a
//     key after a missing comma: its closing quote), one past the end of a cut-off document; the
//     column counted in characters (UTF-8 code points) as editors count it, lines ended by '\n';
//   "SOURCE: invalid JSON (number overflow parsing '1e999')" for a number literal beyond double
//     (the library reports no position for it);
//   "SOURCE: duplicate key 'K' in P" for an object that repeats key K, P the object's path
//     ("groups[0]", "the top level").
nlohmann::json parse_json_input(std::string_view text, const std::string& source);

}  // namespace crowdsynth
