// Malformed state files: every file in tests/bad_inputs/state/ (written by make_bad_states.py from
// the committed fixture tests/data/state_v1.csst) must be rejected, when opened or when its frames
// are read, with one InputError line that starts with the file's path and says what is wrong
// (tests/bad_inputs/state/EXPECTED.txt).
#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/input_error.h"
#include "io/crowd_state.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

std::filesystem::path corpus_dir() { return test::source_dir() / "tests" / "bad_inputs" / "state"; }

// EXPECTED.txt: file, text the message must contain, defect.
TEST(StateBadInput, EveryCorpusFileIsRejectedWithFileAndReason) {
  for (const test::CorpusCase& c : test::corpus_cases(corpus_dir(), ".csst", 3, 30)) {
    SCOPED_TRACE(c.name);
    const std::filesystem::path& path = c.path;
    const std::string& text = c.fields[1];
    try {
      CrowdStateReader reader(path);
      CrowdStateFrame frame;
      for (uint64_t f = 0; f < reader.header().frames; ++f) reader.read_frame(f, frame);
      ADD_FAILURE() << c.name << " was accepted";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(path.string() + ": ", 0), 0u) << "message does not start with the path: " << msg;
      EXPECT_NE(msg.find(text), std::string::npos) << "expected '" << text << "' in: " << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << "not one line: " << msg;
    }
  }
}

// The fixtures the corpus is made from must themselves load, or every case above would pass
// trivially.
TEST(StateBadInput, TheFixturesTheCorpusIsMadeFromLoad) {
  for (const char* name : {"state_v1.csst", "state_v2.csst"}) {
    SCOPED_TRACE(name);
    CrowdStateReader reader(test::source_dir() / "tests" / "data" / name);
    EXPECT_EQ(reader.header().characters, 2u);
    EXPECT_EQ(reader.header().frames, 3u);
    CrowdStateFrame frame;
    for (uint64_t f = 0; f < 3; ++f) reader.read_frame(f, frame);
  }
}

}  // namespace
}  // namespace crowdsynth
