#pragma once
// Where tests find their data: the project's own files (tests/, assets/) and the shared motion
// capture folder, which may be absent (tests that need it GTEST_SKIP with a clear message).
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace crowdsynth::test {

// The source tree (CROWDSYNTH_SOURCE_DIR).
std::filesystem::path source_dir();
// A scratch folder under the build tree for this test (created, emptied first).
std::filesystem::path scratch_dir(const std::string& name);
// $CROWDSYNTH_MOCAP_DIR if set, else <source>/../shared/mocap, if it exists.
std::optional<std::filesystem::path> mocap_dir();
// Every *.bvh under the mocap folder, sorted; empty when the folder is absent.
std::vector<std::filesystem::path> mocap_bvh_files();
// The files of a bad-input corpus folder with `extension` (".bvh"), sorted by path.
std::vector<std::filesystem::path> corpus_files(const std::filesystem::path& dir, const std::string& extension);
// The manifest of a bad-input corpus folder, <dir>/EXPECTED.txt: blank lines and '#' lines are
// skipped, every other row holds `columns` tab-separated fields, the first a file name of the
// folder. Returns file name -> the row's fields (fields[0] is the file name). A missing manifest,
// a row with another number of fields (left out) and a file listed twice are test failures.
using CorpusManifest = std::map<std::string, std::vector<std::string>>;
CorpusManifest read_corpus_manifest(const std::filesystem::path& dir, size_t columns);
// One malformed file of a corpus folder and its manifest row (fields[0] is the file name).
struct CorpusCase {
  std::filesystem::path path;
  std::string name;
  std::vector<std::string> fields;
};
// The files of `dir` with `extension` (EXPECTED.txt itself left out), sorted, each with its row
// of read_corpus_manifest(dir, columns). Test failures: fewer than `min_files` files, a file
// without a row (left out of the result), a row naming no file of `extension`.
std::vector<CorpusCase> corpus_cases(const std::filesystem::path& dir, const std::string& extension, size_t columns,
                                     size_t min_files);

}  // namespace crowdsynth::test

// Skips the current test when the shared mocap folder is absent.
#define CROWDSYNTH_REQUIRE_MOCAP(var)                                                          \
  auto var##_opt = ::crowdsynth::test::mocap_dir();                                            \
  if (!var##_opt) GTEST_SKIP() << "../shared/mocap not found (set CROWDSYNTH_MOCAP_DIR): "      \
                                  "skipping a test that needs the real motion capture";        \
  const std::filesystem::path var = *var##_opt
