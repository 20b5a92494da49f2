#pragma once
// The skinned-feet metrics of a scene on the CPU animation (anim/foot_ground_stats.h), per
// style and, where the scene has several, per body type (a Knight's boots and the humanoid's
// shoes land differently): each character counts for the style with the largest weight in its
// blend row, and its joint jerk counts as "turning" while its heading turns faster than
// kTurningRate.
// Built once per scene run; observing allocates nothing.
#include <cstdint>
#include <string>
#include <vector>

#include "anim/crowd_animation.h"
#include "anim/foot_ground_stats.h"
#include "anim/skinned_mesh.h"
#include "anim/sole_points.h"

namespace crowdsynth {

class CrowdGroundMetrics {
 public:
  // meshes and names: one per body type of `anim` (SceneBodies::meshes, names); dt: the scene
  // step (> 0). Throws std::invalid_argument when the counts differ or a mesh has no soles
  // (sole_points.h).
  CrowdGroundMetrics(const CpuCrowdAnimation& anim, const std::vector<SkinnedMesh>& meshes,
                     const std::vector<std::string>& names, double dt);
  // After every step of `anim`.
  void observe(const CpuCrowdAnimation& anim);
  // Per style, per body type where there are several (StyleGroundReport::body set).
  std::vector<StyleGroundReport> report() const { return stats_.report(); }

 private:
  std::vector<SolePoints> soles_;  // per body type
  FootGroundStats stats_;                // index: type x styles + style
  double dt_;
  std::vector<uint8_t> angle_;     // per DOF: enters the jerk
  std::vector<float> dof_hist_[3];
  int dof_frames_ = 0;
  std::vector<float> prev_heading_;
  bool have_heading_ = false;
};

}  // namespace crowdsynth
