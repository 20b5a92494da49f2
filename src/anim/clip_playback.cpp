#include "anim/clip_playback.h"

#include <cassert>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace crowdsynth {
namespace {

glm::mat4 yaw_translation(float yaw, const glm::vec3& p) {
  return glm::translate(glm::mat4(1.0f), glm::vec3(p.x, 0.0f, p.z)) *
         glm::rotate(glm::mat4(1.0f), yaw, glm::vec3(0, 1, 0));
}

// Heading (yaw about +Y, 0 = +Z) of a horizontal direction.
float heading_of(const glm::vec3& d) { return std::atan2(d.x, d.z); }

}  // namespace

void normalize_clip(ClipPoses& out) {
  assert(out.frame_count >= 2);
  const int joints = out.skeleton.joint_count();
  // Walking direction: horizontal root displacement; the root's local axis that points there at
  // frame 0 is its "forward", which gives a heading for every frame.
  glm::vec3 d = out.root_positions.back() - out.root_positions.front();
  d.y = 0.0f;
  glm::vec3 forward_local(0.0f, 0.0f, 1.0f);
  if (glm::length(d) > 0.05f) forward_local = glm::inverse(out.rotations[0]) * glm::normalize(d);
  auto heading_at = [&](int f) {
    glm::vec3 fwd = out.rotations[size_t(f) * joints] * forward_local;
    fwd.y = 0.0f;
    return glm::length(fwd) > 1e-6f ? heading_of(fwd) : 0.0f;
  };
  const float yaw0 = heading_at(0);
  const glm::vec3 p0 = out.root_positions[0];
  const glm::quat to_normalized = glm::angleAxis(-yaw0, glm::vec3(0, 1, 0));
  for (int f = 0; f < out.frame_count; ++f) {
    glm::vec3 p = out.root_positions[f] - glm::vec3(p0.x, 0.0f, p0.z);
    out.root_positions[f] = to_normalized * p;
    out.rotations[size_t(f) * joints] = glm::normalize(to_normalized * out.rotations[size_t(f) * joints]);
  }
  const int last = out.frame_count - 1;
  out.loop_transform = yaw_translation(heading_at(last) - heading_at(0), out.root_positions[last]);
}

void sample_clip(const ClipPoses& clip, double t, std::span<glm::quat> rotations,
                 glm::vec3& root_translation, glm::mat4& loop) {
  const int joints = clip.skeleton.joint_count();
  // One repetition spans frame 0 .. frame_count-1 (the last frame coincides with the next
  // repetition's first, continued by loop_transform).
  const double span = (clip.frame_count - 1) * clip.frame_time;
  double reps = std::floor(std::max(0.0, t) / span);
  double local = std::max(0.0, t) - reps * span;
  loop = glm::mat4(1.0f);
  for (int k = 0; k < static_cast<int>(reps); ++k) loop = loop * clip.loop_transform;
  double fpos = local / clip.frame_time;
  int f0 = std::min(static_cast<int>(fpos), clip.frame_count - 2);
  float a = static_cast<float>(fpos - f0);
  const glm::quat* r0 = &clip.rotations[size_t(f0) * joints];
  const glm::quat* r1 = &clip.rotations[size_t(f0 + 1) * joints];
  for (int j = 0; j < joints; ++j) rotations[j] = glm::slerp(r0[j], r1[j], a);
  root_translation = glm::mix(clip.root_positions[f0], clip.root_positions[f0 + 1], a);
}

}  // namespace crowdsynth
