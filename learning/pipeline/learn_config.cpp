#include "pipeline/learn_config.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "base/input_error.h"
#include "io/input_file.h"
#include "io/strict_json.h"

namespace crowdsynth::learn {
namespace {

using nlohmann::json;

// Longest style name: long enough for any descriptive name, short enough for table columns.
constexpr size_t kMaxStyleNameLength = 64;

[[noreturn]] void fail(const std::filesystem::path& src, const std::string& field,
                       const std::string& what) {
  throw InputError(src.string() + ": " + field + ": " + what);
}

// Rejects members of `j` not in `known` (field prefix `at`, e.g. "styles[0].").
void check_fields(const json& j, const std::set<std::string>& known,
                  const std::filesystem::path& src, const std::string& at) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (known.count(it.key())) continue;
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    fail(src, at + it.key(), "unknown field (known: " + list + ")");
  }
}

const json& member(const json& j, const char* key, const std::filesystem::path& src,
                   const std::string& at) {
  if (!j.contains(key)) fail(src, at + key, "missing");
  return j.at(key);
}

std::string non_empty_string(const json& j, const char* key, const std::filesystem::path& src,
                             const std::string& at) {
  const json& v = member(j, key, src, at);
  if (!v.is_string() || v.get<std::string>().empty())
    fail(src, at + key, "must be a non-empty string");
  return v.get<std::string>();
}

int get_int(const json& j, const char* key, int fallback, int lo, int hi,
            const std::filesystem::path& src, const std::string& at = "") {
  if (!j.contains(key)) return fallback;
  const json& v = j.at(key);
  const std::string range = std::to_string(lo) + ".." + std::to_string(hi);
  if (!v.is_number_integer())
    fail(src, at + key, "must be an integer in " + range + ", got " + v.dump());
  // Beyond int64 (an unsigned 2^64 - 1 read as long long was -1): named as written.
  if (v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi))
    fail(src, at + key, v.dump() + " is outside " + range);
  const auto x = v.get<long long>();
  if (x < lo || x > hi) fail(src, at + key, std::to_string(x) + " is outside " + range);
  return static_cast<int>(x);
}

double get_number(const json& j, const char* key, double fallback, double lo, double hi,
                  const std::filesystem::path& src, const std::string& at) {
  if (!j.contains(key)) return fallback;
  const json& v = j.at(key);
  const std::string range = "[" + json(lo).dump() + ", " + json(hi).dump() + "]";
  if (!v.is_number() || !(v.get<double>() >= lo && v.get<double>() <= hi))
    fail(src, at + key, "must be a number in " + range + ", got " + v.dump());
  return v.get<double>();
}

// "search": the anechoic global search's settings (demixing/anechoic.h: AnechoicOptions), each
// optional, defaulting to AnechoicOptions'. Ranges: wide enough for any study, narrow enough
// that a typo (a delay multistart count of 16000) cannot make a run take hours.
AnechoicSearch parse_search(const json& j, const std::filesystem::path& src) {
  const std::string at = "search.";
  if (!j.is_object()) fail(src, "search", "must be an object");
  check_fields(j,
               {"comment", "coarse_harmonics", "grow", "restarts", "max_runs", "confirmations",
                "delay_multistarts", "multistart_rounds", "seed", "whiten", "band_floor",
                "max_coarse_harmonics", "subspace_starts"},
               src, at);
  AnechoicSearch s;
  AnechoicOptions& o = s.options;
  o.coarse_harmonics = get_int(j, "coarse_harmonics", o.coarse_harmonics, 1, 64, src, at);
  o.restarts = get_int(j, "restarts", o.restarts, 0, 32, src, at);
  o.max_runs = get_int(j, "max_runs", o.max_runs, 1, 64, src, at);
  o.confirmations = get_int(j, "confirmations", o.confirmations, 1, 64, src, at);
  o.delay_multistarts = get_int(j, "delay_multistarts", o.delay_multistarts, 0, 256, src, at);
  o.multistart_rounds = get_int(j, "multistart_rounds", o.multistart_rounds, 0, 32, src, at);
  o.whiten = get_number(j, "whiten", o.whiten, 0.0, 2.0, src, at);
  o.band_floor = get_number(j, "band_floor", o.band_floor, 0.0, 1.0, src, at);
  o.max_coarse_harmonics =
      get_int(j, "max_coarse_harmonics", o.max_coarse_harmonics, 1, 64, src, at);
  o.subspace_starts = get_int(j, "subspace_starts", o.subspace_starts, 0, 256, src, at);
  if (j.contains("grow")) {
    if (!j["grow"].is_boolean()) fail(src, at + "grow", "must be true or false");
    o.grow_start = j["grow"].get<bool>();
  }
  if (!o.grow_start && !o.stagewise_start && !o.pca_start && o.restarts == 0)
    fail(src, at + "restarts", "0 with grow false leaves no start (stagewise and PCA are on)");
  if (j.contains("seed")) {
    const json& v = j["seed"];
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0))
      fail(src, at + "seed", "must be a non-negative integer, got " + v.dump());
    o.seed = v.get<std::uint64_t>();
    s.seed_given = true;
  }
  return s;
}


}  // namespace

std::vector<double> style_balance_weights(const std::vector<int>& cycles, double balance) {
  if (!(balance >= 0.0 && balance <= 1.0))
    throw std::invalid_argument("style_balance_weights: balance must be in [0, 1]");
  int most = 0;
  for (int c : cycles) {
    if (c <= 0) throw std::invalid_argument("style_balance_weights: a style without cycles");
    most = std::max(most, c);
  }
  if (balance == 0.0) return {};
  std::vector<double> out;
  for (int c : cycles) out.push_back(std::pow(static_cast<double>(most) / c, balance));
  return out;
}

bool valid_style_name(const std::string& name) {
  if (name.empty() || name.size() > kMaxStyleNameLength) return false;
  for (char ch : name) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                    (ch >= '0' && ch <= '9') || ch == '_' || ch == '-' || ch == '.';
    if (!ok) return false;
  }
  return true;
}

std::vector<MocapClipEntry> LearnConfig::entries(bool held_out) const {
  std::vector<MocapClipEntry> out;
  for (const LearnStyle& s : styles)
    for (const LearnClip& c : s.clips)
      if (c.held_out == held_out) out.push_back({c.file, c.map, s.name});
  return out;
}

LearnConfig load_learn_config(const std::filesystem::path& path,
                              const std::filesystem::path& mocap_dir) {
  // 16 MiB: the shipped config is 2 KB.
  return parse_learn_config(read_input_text(path, "learner config", uintmax_t{16} << 20), path, mocap_dir);
}

LearnConfig parse_learn_config(const std::string& text, const std::filesystem::path& path,
                               const std::filesystem::path& mocap_dir) {
  const json j = parse_json_input(text, path.string());
  if (!j.is_object()) fail(path, "(top level)", "must be an object");
  check_fields(j, {"samples_per_cycle", "sources", "style_balance", "styles", "search", "comment"},
               path, "");

  LearnConfig c;
  c.source = path;
  c.samples_per_cycle = get_int(j, "samples_per_cycle", 64, 16, 1024, path);
  c.sources = get_int(j, "sources", 3, 1, 16, path);
  c.style_balance = get_number(j, "style_balance", 0.0, 0.0, 1.0, path, "");
  if (j.contains("search")) c.search = parse_search(j["search"], path);
  const json& styles = member(j, "styles", path, "");
  if (!styles.is_array() || styles.empty()) fail(path, "styles", "must be a non-empty array");
  std::set<std::string> names;
  std::map<std::filesystem::path, std::string> used;  // clip file -> the field that lists it
  const std::filesystem::path folder = path.parent_path();
  const std::filesystem::path maps = folder / "joint_maps";
  for (size_t s = 0; s < styles.size(); ++s) {
    LearnStyle style;
    style.field = "styles[" + std::to_string(s) + "]";
    const std::string at = style.field + ".";
    if (!styles[s].is_object())
      fail(path, style.field, "must be an object with \"name\" and \"clips\"");
    check_fields(styles[s], {"name", "clips", "comment"}, path, at);
    style.name = non_empty_string(styles[s], "name", path, at);
    if (!valid_style_name(style.name))
      fail(path, at + "name",
           "'" + style.name + "' may only contain letters, digits, '_', '-' and '.' (at most " +
               std::to_string(kMaxStyleNameLength) + " characters)");
    if (!names.insert(style.name).second)
      fail(path, at + "name", "duplicate style '" + style.name + "'");
    const json& clips = member(styles[s], "clips", path, at);
    if (!clips.is_array() || clips.empty())
      fail(path, at + "clips", "style '" + style.name + "' needs a non-empty array of clips");
    for (size_t k = 0; k < clips.size(); ++k) {
      LearnClip clip;
      clip.field = at + "clips[" + std::to_string(k) + "]";
      const std::string cat = clip.field + ".";
      if (!clips[k].is_object())
        fail(path, clip.field, "must be an object with \"file\" and \"map\"");
      check_fields(clips[k], {"file", "map", "held_out", "comment"}, path, cat);
      const std::string file = non_empty_string(clips[k], "file", path, cat);
      clip.map_name = non_empty_string(clips[k], "map", path, cat);
      clip.file = mocap_dir / file;
      // The error_code overloads: a name the file system refuses (too long, a loop of links, no
      // permission) is a bad config, not a std::filesystem_error.
      std::error_code ec;
      const auto status = std::filesystem::status(clip.file, ec);
      if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory)
        fail(path, cat + "file", clip.file.string() + " cannot be read (" + ec.message() + ")");
      if (!std::filesystem::exists(status))
        fail(path, cat + "file", clip.file.string() + " does not exist");
      if (!std::filesystem::is_regular_file(status))
        fail(path, cat + "file", clip.file.string() + " is not a file");
      const std::filesystem::path canonical = std::filesystem::weakly_canonical(clip.file, ec);
      if (ec) fail(path, cat + "file", clip.file.string() + " cannot be read (" + ec.message() + ")");
      const auto [it, fresh] = used.try_emplace(canonical, clip.field);
      if (!fresh) fail(path, cat + "file", file + " is already listed in " + it->second);
      const bool is_path =
          clip.map_name.find('/') != std::string::npos || clip.map_name.ends_with(".json");
      clip.map_file = is_path ? folder / clip.map_name : maps / (clip.map_name + ".json");
      // A map that is there but not a regular file (a folder was reported as "does not exist")
      // is named as what it is by load_joint_map.
      if (!std::filesystem::exists(clip.map_file, ec))
        fail(path, cat + "map", "joint map " + clip.map_file.string() + " does not exist");
      try {
        clip.map = load_joint_map(clip.map_file);
      } catch (const InputError& e) {
        fail(path, cat + "map", e.what());
      }
      if (clips[k].contains("held_out")) {
        if (!clips[k]["held_out"].is_boolean())
          fail(path, cat + "held_out", "must be true or false");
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

MocapDataset build_training_dataset(const LearnConfig& config, const MocapDatasetOptions& options) {
  try {
    MocapDataset data = build_mocap_dataset(config.entries(false), options);
    const size_t rows = data.report.kept_dofs.size() * data.report.styles.size();
    if (static_cast<size_t>(config.sources) > rows)
      fail(config.source, "sources",
           std::to_string(config.sources) +
               " sources need as many stacked rows (learned DOFs x styles); the data set has " +
               std::to_string(data.report.kept_dofs.size()) + " learned DOFs x " +
               std::to_string(data.report.styles.size()) + " styles = " + std::to_string(rows));
    return data;
  } catch (const StyleWithoutCycles& e) {
    std::string field = "styles[?]";
    for (const LearnStyle& s : config.styles)
      if (s.name == e.style()) field = s.field;
    throw InputError(config.source.string() + ": " + field + " '" + e.style() +
                     "': no accepted gait cycle: " + e.detail());
  }
}

}  // namespace crowdsynth::learn
