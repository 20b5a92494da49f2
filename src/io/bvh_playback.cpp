#include "io/bvh_playback.h"

#include <span>
#include <vector>

#include "base/input_error.h"

namespace crowdsynth {

ClipPoses clip_poses_from_bvh(const BvhClip& clip) {
  if (clip.frame_count < 2) throw InputError(clip.source + ": playback needs at least 2 frames");
  ClipPoses out;
  out.skeleton = skeleton_from_bvh(clip);
  out.frame_count = clip.frame_count;
  out.frame_time = clip.frame_time;
  const int joints = out.skeleton.joint_count();
  out.rotations.resize(size_t(clip.frame_count) * joints);
  out.root_positions.resize(clip.frame_count);
  std::vector<glm::vec3> translations(joints);
  for (int f = 0; f < clip.frame_count; ++f) {
    bvh_frame_pose(clip, f, std::span(out.rotations).subspan(size_t(f) * joints, joints), translations);
    out.root_positions[f] = translations[0];
  }
  normalize_clip(out);
  return out;
}

}  // namespace crowdsynth
