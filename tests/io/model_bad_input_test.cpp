// Malformed model files: every file in tests/bad_inputs/model/ (written by make_bad_models.py from
// the committed fixture tests/data/model_v1.csm) must be rejected with one InputError line that
// starts with the file's path and says what is wrong (tests/bad_inputs/model/EXPECTED.txt).
#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/input_error.h"
#include "io/model_file.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

std::filesystem::path corpus_dir() { return test::source_dir() / "tests" / "bad_inputs" / "model"; }

// EXPECTED.txt: file, text the message must contain, defect.
TEST(ModelBadInput, EveryCorpusFileIsRejectedWithFileAndReason) {
  for (const test::CorpusCase& c : test::corpus_cases(corpus_dir(), ".csm", 3, 30)) {
    SCOPED_TRACE(c.name);
    const std::filesystem::path& path = c.path;
    const std::string& text = c.fields[1];
    try {
      (void)load_model(path);
      ADD_FAILURE() << c.name << " was accepted";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(path.string() + ": ", 0), 0u) << "message does not start with the path: " << msg;
      EXPECT_NE(msg.find(text), std::string::npos) << "expected '" << text << "' in: " << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << "not one line: " << msg;
    }
  }
}

// The fixture the corpus is made from must itself load, or every case above would pass trivially.
TEST(ModelBadInput, TheFixtureTheCorpusIsMadeFromLoads) {
  const SynergyModel m = load_model(test::source_dir() / "tests" / "data" / "model_v1.csm");
  EXPECT_EQ(m.skeleton.joint_count(), 3);
  EXPECT_EQ(m.styles.size(), 2u);
}

}  // namespace
}  // namespace crowdsynth
