// Malformed BVH input: every file in tests/bad_inputs/bvh/ must be rejected with an InputError
// that names the file and line and says what is wrong (tests/bad_inputs/bvh/EXPECTED.txt), and
// no input at all (truncations, random mutations, pathological nesting) may crash the parser or
// throw anything but InputError.
#include <algorithm>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/input_error.h"
#include "io/bvh.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

std::filesystem::path corpus_dir() {
  return test::source_dir() / "tests" / "bad_inputs" / "bvh";
}

// EXPECTED.txt: file, line, text the message must contain, defect.
TEST(BvhBadInput, EveryCorpusFileIsRejectedWithFileLineAndReason) {
  for (const test::CorpusCase& c : test::corpus_cases(corpus_dir(), ".bvh", 4, 30)) {
    SCOPED_TRACE(c.name);
    const int line = std::stoi(c.fields[1]);
    const std::string& substring = c.fields[2];
    try {
      load_bvh(c.path);
      ADD_FAILURE() << "parsed without error; defect: " << c.fields[3];
    } catch (const InputError& e) {
      const std::string message = e.what();
      const std::string prefix = c.path.string() + ":" + std::to_string(line) + ": ";
      EXPECT_EQ(message.rfind(prefix, 0), 0u)
          << "message: " << message << "\nwanted prefix: " << prefix;
      EXPECT_NE(message.find(substring), std::string::npos)
          << "message: " << message << "\nwanted: " << substring;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
    }
  }
}

// Parses `text`; returns false when it threw InputError. Anything else fails the test.
bool parses(const std::string& text) {
  try {
    parse_bvh(text, "fuzz.bvh");
    return true;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("fuzz.bvh:", 0), 0u) << e.what();
    return false;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
    return false;
  }
}

const char* const kValid =
    "HIERARCHY\r\nROOT Hips\r\n{\r\n\tOFFSET 0 0 0\r\n"
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\r\n"
    "\tJOINT Left Up Leg\r\n\t{\r\n\t\tOFFSET 5 -10 0\r\n\t\tCHANNELS 3 Yrotation Xrotation "
    "Zrotation\r\n"
    "\t\tEnd Site\r\n\t\t{\r\n\t\t\tOFFSET 0 -40 0\r\n\t\t}\r\n\t}\r\n}\r\n"
    "MOTION\r\nFrames: 2\r\nFrame Time: 0.0333333\r\n"
    "1 90 2 0 0 0 10 20 30\r\n1.5 90.5 2.5 1e1 -1 .5 11 21 31\r\n";

TEST(BvhBadInput, EveryTruncationIsHandled) {
  const std::string valid = kValid;
  ASSERT_TRUE(parses(valid));
  for (size_t n = 0; n < valid.size(); ++n) parses(valid.substr(0, n));
}

TEST(BvhBadInput, RandomMutationsNeverCrash) {
  const std::string valid = kValid;
  const char interesting[] = {'{', '}', '\n', '\r', ' ',  '\t',   '0',    '9', '-', '+',
                              '.', 'e', 'E',  ':',  '\0', '\x7f', '\xff', 'a', 'X'};
  std::mt19937 rng(20240611);  // fixed seed: the same mutations every run
  int parsed = 0;
  for (int round = 0; round < 5000; ++round) {
    std::string text = valid;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < edits && !text.empty(); ++k) {
      const size_t at = rng() % text.size();
      const char c = interesting[rng() % sizeof interesting];
      switch (rng() % 4) {
        case 0:
          text[at] = c;
          break;
        case 1:
          text.insert(text.begin() + static_cast<std::ptrdiff_t>(at), c);
          break;
        case 2:
          text.erase(at, 1 + rng() % 8);
          break;
        default:
          text.insert(at, text.substr(rng() % text.size(), 1 + rng() % 40));
          break;  // splice
      }
    }
    parsed += parses(text) ? 1 : 0;
  }
  EXPECT_GT(parsed, 0);  // some mutations (a digit for a digit) stay valid
  EXPECT_LT(parsed, 5000);
}

TEST(BvhBadInput, PathologicalInputsAreRejectedQuickly) {
  // 100,000 nested joints: rejected at depth 257 without recursion.
  std::string deep = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  for (int i = 0; i < 100000; ++i)
    deep += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  EXPECT_FALSE(parses(deep));
  // 100,000 open braces.
  EXPECT_FALSE(parses("HIERARCHY\nROOT r\n" + std::string(100000, '{')));
  // A huge name, a huge token, a long run of End Sites with the same parent.
  EXPECT_FALSE(parses("HIERARCHY\nROOT " + std::string(1 << 20, 'x')));
  EXPECT_FALSE(parses("HIERARCHY\n" + std::string(1 << 20, '7')));
  std::string ends = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  for (int i = 0; i < 3000; ++i) ends += "End Site\n{\nOFFSET 0 0 0\n}\n";
  EXPECT_TRUE(parses(ends + "}\nMOTION\nFrames: 1\nFrame Time: 1\n"));
  // Frames claims 10M values but the file holds none: the parser must not reserve 40 MB up front
  // or read past the end.
  const std::string big = std::string(kValid).substr(0, std::string(kValid).find("Frames:")) +
                          "Frames: 1111111\r\nFrame Time: 0.01\r\n1 2 3\r\n";
  EXPECT_FALSE(parses(big));
  // NUL bytes inside the text.
  std::string nul = kValid;
  nul[nul.find("90.5")] = '\0';
  EXPECT_FALSE(parses(nul));
}

}  // namespace
}  // namespace crowdsynth
