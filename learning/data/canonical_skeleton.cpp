#include "data/canonical_skeleton.h"

#include <nlohmann/json.hpp>
#include <set>

#include "base/input_error.h"
#include "io/input_file.h"
#include "io/strict_json.h"

namespace crowdsynth::learn {
namespace {

constexpr std::array<std::string_view, kCanonicalJointCount> kNames = {
    "pelvis", "lfemur",    "ltibia",   "lfoot",   "ltoes",     "rfemur",   "rtibia",
    "rfoot",  "rtoes",     "thorax",   "head",    "lclavicle", "lhumerus", "lradius",
    "lhand",  "rclavicle", "rhumerus", "rradius", "rhand"};

struct RestJoint {
  const char* name;
  int parent;      // index into kRest
  double x, y, z;  // centimetres, copied from 16_15_walk.bvh
  bool end_site;
};

// HIERARCHY of lasagnaphil-gengine_cmu16-retargeted-30fps/16_15_walk.bvh (identical in all 26
// files of that folder), centimetres, depth-first file order.
constexpr RestJoint kRest[] = {
    {"pelvis", -1, 0.0, 0.0, 0.0, false},           {"lfemur", 0, 11.446, 0.0, 0.0, false},
    {"ltibia", 1, 0.0, -42.0304, 0.0, false},       {"lfoot", 2, 0.0, -39.9302, 0.0, false},
    {"ltoes", 3, 0.0, 0.0, 11.7758, false},         {"ltoes_end", 4, 0.0, 0.0, 5.0, true},
    {"rfemur", 0, -11.446, 0.0, 0.0, false},        {"rtibia", 6, 0.0, -42.0304, 0.0, false},
    {"rfoot", 7, 0.0, -39.9302, 0.0, false},        {"rtoes", 8, 0.0, 0.0, 11.7758, false},
    {"rtoes_end", 9, 0.0, 0.0, 5.0, true},          {"thorax", 0, 0.0, 11.2556, -5.0, false},
    {"head", 11, 0.0, 43.7993, 0.0, false},         {"head_end", 12, 0.0, 5.0, 0.0, true},
    {"lclavicle", 11, 0.0, 39.863, 0.0, false},     {"lhumerus", 14, 17.3806, 4.9583, 0.0, false},
    {"lradius", 15, 0.0, -27.5613, 0.0, false},     {"lhand", 16, 0.0, -26.933, 0.0, false},
    {"lhand_end", 17, 0.0, -5.0, 0.0, true},        {"rclavicle", 11, 0.0, 39.863, 0.0, false},
    {"rhumerus", 19, -17.3806, 4.9583, 0.0, false}, {"rradius", 20, 0.0, -27.5613, 0.0, false},
    {"rhand", 21, 0.0, -26.933, 0.0, false},        {"rhand_end", 22, 0.0, -5.0, 0.0, true},
};

Skeleton build_skeleton() {
  Skeleton s;
  for (const RestJoint& j : kRest) {
    s.names.emplace_back(j.name);
    s.parents.push_back(j.parent);
    s.offsets.emplace_back(static_cast<float>(j.x * 0.01), static_cast<float>(j.y * 0.01),
                           static_cast<float>(j.z * 0.01));
    s.is_end_site.push_back(j.end_site ? 1 : 0);
  }
  s.validate();
  return s;
}

std::array<int, kCanonicalJointCount> build_index() {
  std::array<int, kCanonicalJointCount> index{};
  int k = 0;
  for (int i = 0; i < static_cast<int>(std::size(kRest)); ++i)
    if (!kRest[i].end_site) index[k++] = i;
  return index;
}

[[noreturn]] void fail(std::string_view source, const std::string& what) {
  throw InputError(std::string(source) + ": " + what);
}

}  // namespace

const std::array<std::string_view, kCanonicalJointCount>& canonical_joint_names() {
  return kNames;
}

const Skeleton& canonical_skeleton() {
  static const Skeleton skeleton = build_skeleton();
  return skeleton;
}

int canonical_skeleton_index(int joint) {
  static const std::array<int, kCanonicalJointCount> index = build_index();
  return index.at(static_cast<size_t>(joint));
}

int canonical_joint_of_skeleton_index(int skeleton_index) {
  for (int j = 0; j < kCanonicalJointCount; ++j)
    if (canonical_skeleton_index(j) == skeleton_index) return j;
  return -1;
}

JointMap identity_joint_map() {
  JointMap map;
  map.name = "cmu16_retargeted";
  map.source = "<builtin identity>";
  for (int j = 0; j < kCanonicalJointCount; ++j) map.source_joint[j] = std::string(kNames[j]);
  return map;
}

JointMap parse_joint_map(std::string_view json_text, std::string_view source) {
  nlohmann::json doc = parse_json_input(json_text, std::string(source));
  if (!doc.is_object()) fail(source, "top level must be a JSON object");
  if (!doc.contains("format") || doc["format"] != "crowdsynth-joint-map")
    fail(source, "field 'format' must be \"crowdsynth-joint-map\"");
  if (!doc.contains("version") || doc["version"] != 1)
    fail(source, "field 'version' must be 1 (the only version this build reads)");
  if (!doc.contains("name") || !doc["name"].is_string() || doc["name"].get<std::string>().empty())
    fail(source, "field 'name' must be a non-empty string");
  if (!doc.contains("joints") || !doc["joints"].is_object())
    fail(source, "field 'joints' must be an object {canonical joint: source joint}");
  JointMap map;
  map.name = doc["name"].get<std::string>();
  map.source = std::string(source);
  const nlohmann::json& joints = doc["joints"];
  for (const auto& [key, value] : joints.items()) {
    bool known = false;
    for (std::string_view n : kNames) known = known || n == key;
    if (!known) fail(source, "joints." + key + ": not a canonical joint name");
  }
  std::set<std::string> used;
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    const std::string key(kNames[j]);
    if (!joints.contains(key))
      fail(source, "joints." + key + ": missing (every canonical joint needs a source joint)");
    const nlohmann::json& v = joints[key];
    if (!v.is_string() || v.get<std::string>().empty())
      fail(source, "joints." + key + ": must be a non-empty string (a source joint name)");
    map.source_joint[j] = v.get<std::string>();
    if (!used.insert(map.source_joint[j]).second)
      fail(source, "joints." + key + ": source joint '" + map.source_joint[j] +
                       "' is already used by another canonical joint");
  }
  if (doc.contains("skipped")) {
    const nlohmann::json& sk = doc["skipped"];
    if (!sk.is_array()) fail(source, "field 'skipped' must be an array of source joint names");
    for (size_t k = 0; k < sk.size(); ++k) {
      if (!sk[k].is_string() || sk[k].get<std::string>().empty())
        fail(source, "skipped[" + std::to_string(k) + "]: must be a non-empty string (a source joint name)");
      map.skipped.push_back(sk[k].get<std::string>());
    }
  }
  return map;
}

JointMap load_joint_map(const std::filesystem::path& path) {
  // 1 MiB: a joint map lists a few dozen joints.
  return parse_joint_map(read_input_text(path, "joint map", uintmax_t{1} << 20), path.string());
}

}  // namespace crowdsynth::learn
