// parse_json_input (io/strict_json.h), the JSON reader of scenes, character files, learner
// configs and joint maps: a syntax error names the file, its line and column (from the library's
// byte offset), a repeated key names the key and its object, a number beyond double is an
// InputError too.
#include "io/strict_json.h"

#include <string>

#include <gtest/gtest.h>

#include "base/input_error.h"

namespace crowdsynth {
namespace {

std::string error_of(const std::string& text) {
  try {
    (void)parse_json_input(text, "in.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(StrictJson, ParsesWhatTheLibraryParses) {
  const nlohmann::json j = parse_json_input(R"({"a": [1, 2.5, {"b": "c"}], "d": null})", "in.json");
  EXPECT_EQ(j["a"][2]["b"], "c");
  EXPECT_EQ(j["a"][1], 2.5);
  EXPECT_TRUE(j["d"].is_null());
}

TEST(StrictJson, SyntaxErrorsNameLineAndColumn) {
  // A missing comma: the library stops at the end of the next key, line 3, column 5.
  EXPECT_EQ(error_of("{\n  \"a\": 1\n  \"b\": 2\n}\n"),
            "in.json:3:5: invalid JSON (syntax error while parsing object - unexpected string "
            "literal; expected '}')");
  // "\r\n" ends a line once; the '\r' is not a column of the next line.
  EXPECT_EQ(error_of("{\r\n  \"a\": 1\r\n  \"b\": 2\r\n}").substr(0, 13), "in.json:3:5: ");
  // Columns count characters: "é" is two bytes and one column.
  EXPECT_EQ(error_of("{\"\xc3\xa9\": 1 \"b\": 2}").substr(0, 14), "in.json:1:11: ");
  // A trailing comma, a cut-off document (one past its end) and an empty file.
  EXPECT_EQ(error_of("{\"a\": 1,}").substr(0, 13), "in.json:1:9: ");
  EXPECT_EQ(error_of("{\"a\": [1").substr(0, 13), "in.json:1:9: ");
  EXPECT_EQ(error_of("{\"a\": 1\n").substr(0, 13), "in.json:2:1: ");
  EXPECT_EQ(error_of(""),
            "in.json:1:1: invalid JSON (syntax error while parsing value - unexpected end of "
            "input; expected '[', '{', or a literal)");
  EXPECT_EQ(error_of("{\"a\": NaN}").substr(0, 28), "in.json:1:7: invalid JSON (s");
}

TEST(StrictJson, RepeatedKeysAndOverflowingNumbersAreInputErrors) {
  EXPECT_EQ(error_of(R"({"g": [{"n": 1}, {"n": 4, "n": 5}]})"),
            "in.json: duplicate key 'n' in g[1]");
  EXPECT_EQ(error_of(R"({"n": 1, "n": 1})"), "in.json: duplicate key 'n' in the top level");
  EXPECT_EQ(error_of(R"({"n": 1e999})"), "in.json: invalid JSON (number overflow parsing '1e999')");
}

}  // namespace
}  // namespace crowdsynth
