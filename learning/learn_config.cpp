#include "learn_config.h"

#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/input_error.h"

namespace crowdsynth::learn {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::filesystem::path& src, const std::string& field, const std::string& what) {
  throw InputError(src.string() + ": " + field + ": " + what);
}

const json& member(const json& j, const char* key, const std::filesystem::path& src, const std::string& at) {
  if (!j.is_object() || !j.contains(key)) fail(src, at + key, "missing");
  return j.at(key);
}

int get_int(const json& j, const char* key, int fallback, int lo, int hi, const std::filesystem::path& src) {
  if (!j.contains(key)) return fallback;
  const json& v = j.at(key);
  if (!v.is_number_integer()) fail(src, key, "must be an integer");
  const auto x = v.get<long long>();
  if (x < lo || x > hi) fail(src, key, std::to_string(x) + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
  return static_cast<int>(x);
}

}  // namespace

std::vector<MocapClipEntry> LearnConfig::entries(bool held_out) const {
  std::vector<MocapClipEntry> out;
  for (const LearnStyle& s : styles)
    for (const LearnClip& c : s.clips)
      if (c.held_out == held_out) out.push_back({c.file, load_joint_map(c.map_file), s.name});
  return out;
}

LearnConfig load_learn_config(const std::filesystem::path& path, const std::filesystem::path& mocap_dir) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot read the learner config");
  std::stringstream text;
  text << in.rdbuf();
  return parse_learn_config(text.str(), path, mocap_dir);
}

LearnConfig parse_learn_config(const std::string& text, const std::filesystem::path& path,
                               const std::filesystem::path& mocap_dir) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, or out_of_range.406 for "1e999"
    throw InputError(path.string() + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) fail(path, "(top level)", "must be an object");
  static const std::set<std::string> known = {"samples_per_cycle", "sources", "styles", "comment"};
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!known.count(it.key())) fail(path, it.key(), "unknown field");

  LearnConfig c;
  c.source = path;
  c.samples_per_cycle = get_int(j, "samples_per_cycle", 64, 16, 1024, path);
  c.sources = get_int(j, "sources", 3, 1, 16, path);
  const json& styles = member(j, "styles", path, "");
  if (!styles.is_array() || styles.empty()) fail(path, "styles", "must be a non-empty array");
  std::set<std::string> names;
  const std::filesystem::path maps = path.parent_path() / "joint_maps";
  for (size_t s = 0; s < styles.size(); ++s) {
    const std::string at = "styles[" + std::to_string(s) + "].";
    LearnStyle style;
    const json& name = member(styles[s], "name", path, at);
    if (!name.is_string() || name.get<std::string>().empty()) fail(path, at + "name", "must be a non-empty string");
    style.name = name.get<std::string>();
    if (!names.insert(style.name).second) fail(path, at + "name", "duplicate style '" + style.name + "'");
    const json& clips = member(styles[s], "clips", path, at);
    if (!clips.is_array() || clips.empty()) fail(path, at + "clips", "must be a non-empty array");
    for (size_t k = 0; k < clips.size(); ++k) {
      const std::string cat = at + "clips[" + std::to_string(k) + "].";
      const json& file = member(clips[k], "file", path, cat);
      const json& map = member(clips[k], "map", path, cat);
      if (!file.is_string()) fail(path, cat + "file", "must be a string");
      if (!map.is_string()) fail(path, cat + "map", "must be a string");
      LearnClip clip;
      clip.file = mocap_dir / file.get<std::string>();
      if (!std::filesystem::is_regular_file(clip.file)) fail(path, cat + "file", clip.file.string() + " does not exist");
      clip.map_name = map.get<std::string>();
      clip.map_file = clip.map_name.find('/') != std::string::npos || clip.map_name.ends_with(".json")
                          ? std::filesystem::path(clip.map_name)
                          : maps / (clip.map_name + ".json");
      if (!std::filesystem::is_regular_file(clip.map_file))
        fail(path, cat + "map", "joint map " + clip.map_file.string() + " does not exist");
      if (clips[k].contains("held_out")) {
        if (!clips[k]["held_out"].is_boolean()) fail(path, cat + "held_out", "must be true or false");
        clip.held_out = clips[k]["held_out"].get<bool>();
      }
      style.clips.push_back(std::move(clip));
    }
    bool trained = false;
    for (const LearnClip& cl : style.clips) trained |= !cl.held_out;
    if (!trained) fail(path, at + "clips", "every clip of style '" + style.name + "' is held out");
    c.styles.push_back(std::move(style));
  }
  return c;
}

}  // namespace crowdsynth::learn
