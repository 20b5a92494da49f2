#pragma once
// BVH motion-capture files: hierarchy (ROOT/JOINT/End Site, OFFSET, CHANNELS in any order) and
// MOTION (Frames, Frame Time, then one line per frame holding exactly the channel count's values,
// each of magnitude <= 1e6). Whitespace-agnostic otherwise (CRLF, LF, lone CR, mixed, tabs);
// joint names may contain spaces.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "anim/skeleton.h"

namespace crowdsynth {

enum class BvhChannel : uint8_t { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

// Length unit of a BVH file's OFFSET and position values.
// Auto decides from the rest-pose height H of the skeleton (max - min Y of all joint positions,
// End Sites included, in file units): H < 4 metres, 4 <= H < 80 CMU units, H >= 80 centimetres
// (measured on /work/shared/mocap: metres 1.19, CMU 23.9-24.3, cm 142-179; see bvh.cpp).
enum class LengthUnit : uint8_t { Auto, Metres, Centimetres, CmuUnits };
// Metres per unit: 1, 0.01, 0.056444 (CMU: 1 unit = 0.056444 m), 0 for Auto.
double metres_per_unit(LengthUnit unit);

struct BvhJoint {
  std::string name;              // "<parent>_end" for an End Site
  int32_t parent = -1;           // index into BvhClip::joints; parents precede children
  glm::dvec3 offset{0.0};        // file units
  std::vector<BvhChannel> channels;  // in file order; empty for End Sites
  int32_t first_channel = 0;     // index of channels[0] in a MOTION row
  bool end_site = false;
};

struct BvhClip {
  std::string source;            // file name used in messages
  std::vector<BvhJoint> joints;  // depth-first file order, End Sites included
  int32_t channel_count = 0;     // values per MOTION row
  int32_t frame_count = 0;
  double frame_time = 0.0;       // seconds
  double metres_per_unit = 1.0;  // resolved unit scale (never 0)
  std::vector<float> motion;     // frame_count x channel_count, raw file values, frame-major

  float value(int frame, int channel) const {
    return motion[static_cast<size_t>(frame) * channel_count + channel];
  }
};

// Parses BVH text. `source` names the file in error messages. Keywords and channel names are
// matched case-insensitively; a joint name is the rest of its ROOT/JOINT line, trimmed; End
// Sites become joints "<parent>_end" ("_end2", ... for a second one under the same parent).
// Each joint needs one OFFSET (3 numbers) and, unless an End Site, one CHANNELS line (0 to 6
// distinct names, any order) before its children. Throws InputError "<source>:<line>: <problem>"
// (1-based line) for: missing/unbalanced braces, unknown keywords or channel names, channel
// counts that do not match their names, non-numeric, NaN, infinite or out-of-range numbers,
// MOTION with fewer or more values than Frames x channels or a row (line) with another count
// than the channels, a value of magnitude over 1e6, Frames <= 0, Frames x channels over
// 10,000,000, Frame Time <= 0 or missing, no ROOT or a second ROOT, duplicate joint names,
// nesting deeper than 256 levels. Time and memory are linear in the input.
BvhClip parse_bvh(std::string_view text, std::string_view source, LengthUnit unit = LengthUnit::Auto);
// Reads and parses a file; messages start with path.string(). InputError also when it cannot be
// read, is not a regular file or is over 1 GiB.
BvhClip load_bvh(const std::filesystem::path& path, LengthUnit unit = LengthUnit::Auto);

// The clip's hierarchy as a Skeleton: offsets converted to metres with clip.metres_per_unit,
// End Sites included as flagged leaves, joints in clip.joints order.
Skeleton skeleton_from_bvh(const BvhClip& clip);

// Pose of one frame: local joint rotations (one per joint in clip.joints order; identity for End
// Sites) and local translations in metres. Rotation channels compose in file order: "Zrotation
// Xrotation Yrotation" gives R = Rz * Rx * Ry (degrees in the file). A joint's translation is
// its OFFSET, with each axis that has a position channel replaced by that channel's value (as
// Blender and MotionBuilder read BVH: some exporters, e.g. shared/mocap/martinling-imusim/16_15.bvh,
// repeat frame 0's root position in the ROOT OFFSET, and OFFSET + channels would float that
// root 1 m up), converted to metres. `frame` must be in [0, frame_count) and both spans must
// have clip.joints.size() entries (asserted; release builds clamp instead of overrunning).
// Nothing is allocated, nothing is thrown.
void bvh_frame_pose(const BvhClip& clip, int frame, std::span<glm::quat> local_rotations,
                    std::span<glm::vec3> local_translations);

}  // namespace crowdsynth
