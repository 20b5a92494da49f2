// Malformed model files: every file in tests/bad_inputs/model/ (written by make_bad_models.py from
// the committed fixture tests/data/model_v1.csm) must be rejected with one InputError line that
// starts with the file's path and says what is wrong (tests/bad_inputs/model/EXPECTED.txt).
#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/input_error.h"
#include "io/model_file.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

std::filesystem::path corpus_dir() { return test::source_dir() / "tests" / "bad_inputs" / "model"; }

// file -> text the message must contain
std::map<std::string, std::string> read_manifest() {
  std::map<std::string, std::string> out;
  for (const auto& [name, fields] : test::read_corpus_manifest(corpus_dir(), 3)) out[name] = fields[1];
  return out;
}

TEST(ModelBadInput, EveryCorpusFileIsRejectedWithFileAndReason) {
  const std::map<std::string, std::string> manifest = read_manifest();
  const std::vector<std::filesystem::path> files = test::corpus_files(corpus_dir(), ".csm");
  EXPECT_GE(files.size(), 30u);
  EXPECT_EQ(files.size(), manifest.size()) << "every corpus file needs one EXPECTED.txt row";
  for (const std::filesystem::path& path : files) {
    const std::string name = path.filename().string();
    SCOPED_TRACE(name);
    const auto it = manifest.find(name);
    if (it == manifest.end()) {
      ADD_FAILURE() << name << " is not in EXPECTED.txt";
      continue;
    }
    try {
      (void)load_model(path);
      ADD_FAILURE() << name << " was accepted";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(path.string() + ": ", 0), 0u) << "message does not start with the path: " << msg;
      EXPECT_NE(msg.find(it->second), std::string::npos) << "expected '" << it->second << "' in: " << msg;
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
