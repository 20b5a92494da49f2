#pragma once
// Writing BVH motion capture: a Skeleton's hierarchy and per-frame local rotations plus the root
// position, in the form parse_bvh (bvh.h) reads back.
//   HIERARCHY: ROOT / JOINT / End Site blocks in depth-first order (children in index order),
//     OFFSETs in centimetres (the skeleton's metres x 100), CHANNELS
//       root:   6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
//       joints: 3 Zrotation Xrotation Yrotation
//     so each local rotation is R = Rz(z) Rx(x) Ry(y) (degrees), the order of the CMU-16
//     retargeted files (and of the canonical skeleton's source file).
//   MOTION: Frames, Frame Time (seconds, 9 decimals), one line per frame: the root position
//     (centimetres, world) then the Euler angles of every joint in hierarchy order, 6 decimals
//     (angles to 1e-6 degrees; the re-imported rotation differs by < 1e-4 degrees).
// The root's OFFSET is its rest offset; its position channels replace it (as bvh.h reads them).
// A skeleton whose rest pose is under 80 cm tall would be read back with LengthUnit::Auto as CMU
// units (bvh.h); pass LengthUnit::Centimetres when re-importing such files.
#include <filesystem>
#include <span>
#include <string>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "anim/skeleton.h"

namespace crowdsynth {

// Frames to write: `local_rotations` holds frame_count x skeleton.joint_count() unit quaternions
// (frame-major, skeleton order; End Site entries are ignored), `root_positions` frame_count world
// positions of the root joint (metres).
struct BvhMotion {
  int frame_count = 0;
  double frame_time = 0.0;  // seconds per frame
  std::span<const glm::quat> local_rotations;
  std::span<const glm::vec3> root_positions;
};

// BVH text of `motion` on `skeleton`. Throws std::invalid_argument when the skeleton is invalid
// (Skeleton::validate), has no joint, more than one root, an End Site as root or with children,
// or a joint name that is empty, has a line break or surrounding blanks; when frame_count < 1,
// frame_time is not positive and finite, a span has the wrong size, or a value is not finite.
std::string format_bvh(const Skeleton& skeleton, const BvhMotion& motion);

// format_bvh written atomically (io/atomic_file.h): std::invalid_argument as format_bvh,
// std::runtime_error naming the path when it cannot be written (nothing is left behind).
void write_bvh(const std::filesystem::path& path, const Skeleton& skeleton,
               const BvhMotion& motion);

}  // namespace crowdsynth
