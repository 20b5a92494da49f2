#pragma once
// Looping playback of a motion clip as a sequence of local joint rotations: the foundation's
// way of animating characters before the learned model drives them. The clip is re-expressed
// so that its first frame stands at the origin facing +Z; looping continues the root motion
// (each repetition starts where and facing how the previous one ended), so a walk keeps walking.
#include <span>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "anim/skeleton.h"

namespace crowdsynth {

struct ClipPoses {
  Skeleton skeleton;
  int frame_count = 0;
  double frame_time = 0.0;                 // seconds
  std::vector<glm::quat> rotations;        // frame_count x joints, normalized clip frame
  std::vector<glm::vec3> root_positions;   // frame_count, metres, normalized clip frame
  glm::mat4 loop_transform{1.0f};          // horizontal pose of the last frame (yaw + xz)

  double duration() const { return frame_count * frame_time; }
};

// Re-expresses a clip whose skeleton, frame_count (>= 2, asserted), frame_time, rotations and
// root_positions hold the file's frames in the normalized clip frame, and sets loop_transform.
// The walking direction is the root's horizontal displacement over the clip (or its facing if
// it stands still). A file format's loader fills the frames (io/bvh_playback.h for BVH).
void normalize_clip(ClipPoses& clip);

// Pose at time `t` seconds (any t >= 0; wraps with root-motion continuation): local rotations
// (slerp between frames) into `rotations`, root translation (metres) and the loop transform
// accumulated over completed repetitions into `loop`. `rotations` has skeleton.joint_count()
// entries; nothing is allocated.
void sample_clip(const ClipPoses& clip, double t, std::span<glm::quat> rotations,
                 glm::vec3& root_translation, glm::mat4& loop);

}  // namespace crowdsynth
