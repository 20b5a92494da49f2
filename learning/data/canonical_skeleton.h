#pragma once
// The canonical skeleton every mocap family is retargeted onto, and the joint-name maps that say
// which source joint drives which canonical joint.
//
// The canonical skeleton is the 19-joint set of the SNU-retargeted CMU subject 16 clips
// (shared/mocap/lasagnaphil-gengine_cmu16-retargeted-30fps): Y up, facing +Z, left = +X. Its rest
// offsets are stored in code (canonical_skeleton.cpp), copied from the HIERARCHY of
// 16_15_walk.bvh (all 26 files share it; a real-data test checks the copy against the file).
#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "anim/skeleton.h"

namespace crowdsynth::learn {

// The 19 canonical joints (End Sites excluded), in the order of the canonical BVH file.
enum CanonicalJoint : int {
  kPelvis = 0,
  kLFemur,
  kLTibia,
  kLFoot,
  kLToes,
  kRFemur,
  kRTibia,
  kRFoot,
  kRToes,
  kThorax,
  kHead,
  kLClavicle,
  kLHumerus,
  kLRadius,
  kLHand,
  kRClavicle,
  kRHumerus,
  kRRadius,
  kRHand,
};
inline constexpr int kCanonicalJointCount = 19;

// Canonical joint names ("pelvis", "lfemur", ...), indexed by CanonicalJoint.
const std::array<std::string_view, kCanonicalJointCount>& canonical_joint_names();

// The canonical skeleton in metres: the 19 joints plus their 5 End Sites (named "<joint>_end",
// as skeleton_from_bvh names them), 24 entries in the canonical file's depth-first order.
// Built once; never fails.
const Skeleton& canonical_skeleton();

// Index of canonical joint j (0..18) in canonical_skeleton() (which also holds End Sites).
int canonical_skeleton_index(int joint);

// Canonical joint (0..18) of a canonical_skeleton() index, or -1 for an End Site.
int canonical_joint_of_skeleton_index(int skeleton_index);

// Which joint of a source skeleton drives each canonical joint. Source joints not named here are
// skipped: their rotation still reaches the canonical joints below them, because retargeting
// works on world rotations (retarget.h).
struct JointMap {
  std::string name;    // e.g. "style100"
  std::string source;  // file the map was read from, or "<builtin identity>" (for messages)
  std::array<std::string, kCanonicalJointCount> source_joint;  // indexed by CanonicalJoint
  // The family's other joints, which the map skips (the optional "skipped" list): they tell two
  // families apart whose mapped joints are named alike (data/joint_map_detect.h).
  std::vector<std::string> skipped;
};

// The identity map (canonical names onto themselves), for CMU-16 retargeted clips.
JointMap identity_joint_map();

// Parses a joint map from JSON text:
//   { "format": "crowdsynth-joint-map", "version": 1, "name": "...",
//     "joints": { "<canonical joint>": "<source joint>", ... }, ... }
// "skipped" (optional) is an array of the source joints the map leaves out (non-empty strings).
// Other top-level fields ("skeleton", "notes") are documentation and are ignored.
// Throws InputError naming `source` and the field for: invalid JSON, a wrong format or version,
// a missing or non-string name, a canonical joint missing from "joints", an unknown canonical
// name, an empty or non-string source joint, one source joint used twice, or a "skipped" that is
// not an array of non-empty strings.
JointMap parse_joint_map(std::string_view json_text, std::string_view source);

// Reads and parses a joint map file; InputError also when it cannot be read.
JointMap load_joint_map(const std::filesystem::path& path);

}  // namespace crowdsynth::learn
