#include "data/joint_map_detect.h"

#include <algorithm>
#include <set>
#include <string>
#include <system_error>

#include "base/input_error.h"

namespace crowdsynth::learn {
namespace {

std::vector<std::filesystem::path> map_files(const std::filesystem::path& folder) {
  std::error_code ec;
  std::vector<std::filesystem::path> files;
  for (std::filesystem::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".json" && it->is_regular_file()) files.push_back(it->path());
  if (ec) throw InputError(folder.string() + ": cannot list the joint maps: " + ec.message());
  std::sort(files.begin(), files.end());
  return files;
}

// The first source joint of `map` that `clip` lacks as a joint, or "" when it has them all.
std::string missing_joint(const JointMap& map, const std::set<std::string>& joints) {
  for (const std::string& j : map.source_joint)
    if (!joints.count(j)) return j;
  return "";
}

std::set<std::string> clip_joints(const BvhClip& clip) {
  std::set<std::string> out;
  for (const BvhJoint& j : clip.joints)
    if (!j.end_site) out.insert(j.name);
  return out;
}

}  // namespace

std::vector<JointMap> matching_joint_maps(const BvhClip& clip,
                                          const std::filesystem::path& folder) {
  const std::set<std::string> joints = clip_joints(clip);
  std::vector<JointMap> out;
  for (const std::filesystem::path& f : map_files(folder)) {
    JointMap m = load_joint_map(f);
    if (missing_joint(m, joints).empty()) out.push_back(std::move(m));
  }
  return out;
}

JointMap detect_joint_map(const BvhClip& clip, const std::filesystem::path& folder) {
  std::vector<JointMap> found = matching_joint_maps(clip, folder);
  const std::set<std::string> names = clip_joints(clip);
  std::vector<JointMap> whole;  // the family's skipped joints are there too
  for (const JointMap& m : found)
    if (std::all_of(m.skipped.begin(), m.skipped.end(),
                    [&](const std::string& j) { return names.count(j) > 0; }))
      whole.push_back(m);
  if (!whole.empty()) found = std::move(whole);
  if (found.size() == 1) return found.front();
  if (found.empty()) {
    const std::set<std::string> joints = clip_joints(clip);
    std::string tried;
    for (const std::filesystem::path& f : map_files(folder)) {
      const JointMap m = load_joint_map(f);
      tried +=
          (tried.empty() ? "" : ", ") + m.name + " (no joint '" + missing_joint(m, joints) + "')";
    }
    throw InputError(clip.source +
                     ": unknown skeleton: its joint names match none of the joint maps in " +
                     folder.string() + (tried.empty() ? " (there are none)" : ": " + tried) +
                     "; name one with --joint-map");
  }
  std::string list;
  for (const JointMap& m : found) list += (list.empty() ? "" : ", ") + m.name;
  throw InputError(clip.source + ": the joint names match several joint maps in " +
                   folder.string() + " (" + list + "); name one with --joint-map");
}

}  // namespace crowdsynth::learn
