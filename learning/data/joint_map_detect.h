#pragma once
// Which skeleton family a BVH clip belongs to, from its joint names: the joint maps of a folder
// (learning/configs/joint_maps/) whose every source joint the clip has, preferring those whose
// skipped joints it has too (100STYLE's mapped joints are named as cgspeed's; their skipped
// joints differ).
#include <filesystem>
#include <vector>

#include "data/canonical_skeleton.h"
#include "io/bvh.h"

namespace crowdsynth::learn {

// The maps of `folder` (its *.json files, in file-name order) whose 19 source joints are all
// joints of `clip` (not End Sites). Throws InputError when the folder cannot be listed or one of
// its maps is invalid (load_joint_map's message, naming the map file).
std::vector<JointMap> matching_joint_maps(const BvhClip& clip, const std::filesystem::path& folder);

// The one matching map: among the matching maps, those that also have every skipped joint in the
// clip if there are any. Throws InputError naming the clip when no map matches ("unknown
// skeleton", listing the maps tried and the first joint each misses) or several remain (listing
// them); both messages point to --joint-map.
JointMap detect_joint_map(const BvhClip& clip, const std::filesystem::path& folder);

}  // namespace crowdsynth::learn
