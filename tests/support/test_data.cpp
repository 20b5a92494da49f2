#include "support/test_data.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace crowdsynth::test {

std::filesystem::path source_dir() { return CROWDSYNTH_SOURCE_DIR; }

std::filesystem::path scratch_dir(const std::string& name) {
  std::filesystem::path dir = std::filesystem::path(CROWDSYNTH_BINARY_DIR) / "test_scratch" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::optional<std::filesystem::path> mocap_dir() {
  if (const char* env = std::getenv("CROWDSYNTH_MOCAP_DIR"); env && *env) {
    if (std::filesystem::is_directory(env)) return std::filesystem::path(env);
    return std::nullopt;
  }
  std::filesystem::path dir = source_dir().parent_path() / "shared" / "mocap";
  if (std::filesystem::is_directory(dir)) return dir;
  return std::nullopt;
}

std::vector<std::filesystem::path> mocap_bvh_files() {
  std::vector<std::filesystem::path> files;
  auto dir = mocap_dir();
  if (!dir) return files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(*dir)) {
    if (e.is_regular_file() && e.path().extension() == ".bvh") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::filesystem::path> corpus_files(const std::filesystem::path& dir, const std::string& extension) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == extension) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

CorpusManifest read_corpus_manifest(const std::filesystem::path& dir, size_t columns) {
  CorpusManifest out;
  const std::filesystem::path manifest = dir / "EXPECTED.txt";
  std::ifstream in(manifest);
  EXPECT_TRUE(in) << "cannot read " << manifest;
  for (std::string row; std::getline(in, row);) {
    if (row.empty() || row[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream ss(row);
    for (std::string f; std::getline(ss, f, '\t');) fields.push_back(f);
    EXPECT_EQ(fields.size(), columns) << manifest << ": bad row: " << row;
    if (fields.size() != columns) continue;
    EXPECT_FALSE(out.count(fields[0])) << manifest << ": listed twice: " << fields[0];
    out[fields[0]] = std::move(fields);
  }
  return out;
}

std::vector<CorpusCase> corpus_cases(const std::filesystem::path& dir, const std::string& extension, size_t columns,
                                     size_t min_files) {
  const CorpusManifest manifest = read_corpus_manifest(dir, columns);
  std::vector<std::filesystem::path> files = corpus_files(dir, extension);
  std::erase(files, dir / "EXPECTED.txt");
  EXPECT_GE(files.size(), min_files) << dir;
  std::vector<CorpusCase> out;
  for (const std::filesystem::path& path : files) {
    const std::string name = path.filename().string();
    const auto it = manifest.find(name);
    if (it == manifest.end()) {
      ADD_FAILURE() << name << " is not in " << (dir / "EXPECTED.txt");
      continue;
    }
    out.push_back({path, name, it->second});
  }
  for (const auto& [name, fields] : manifest)
    EXPECT_TRUE(std::filesystem::exists(dir / name) && std::filesystem::path(name).extension() == extension)
        << (dir / "EXPECTED.txt") << " lists a file that is missing or not " << extension << ": " << name;
  return out;
}

}  // namespace crowdsynth::test
