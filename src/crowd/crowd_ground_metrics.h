#pragma once
// The skinned-feet metrics of a scene on the CPU animation (anim/foot_ground_stats.h), per
// style: each character counts for the style with the largest weight in its blend row, and
// its joint jerk counts as "turning" while its heading turns faster than kTurningRate.
// Built once per scene run; observing allocates nothing.
#include <cstdint>
#include <vector>

#include "anim/crowd_animation.h"
#include "anim/foot_ground_stats.h"
#include "anim/skinned_mesh.h"
#include "anim/sole_points.h"

namespace crowdsynth {

class CrowdGroundMetrics {
 public:
  // meshes: one per body type of `anim` (SceneBodies::meshes); dt: the scene step (> 0).
  // Throws std::invalid_argument when the counts differ or a mesh has no soles (sole_points.h).
  CrowdGroundMetrics(const CpuCrowdAnimation& anim, const std::vector<SkinnedMesh>& meshes, double dt);
  // After every step of `anim`.
  void observe(const CpuCrowdAnimation& anim);
  std::vector<StyleGroundReport> report() const { return stats_.report(); }

 private:
  std::vector<SolePoints> soles_;  // per body type
  FootGroundStats stats_;
  double dt_;
  std::vector<uint8_t> angle_;     // per DOF: enters the jerk
  std::vector<float> dof_hist_[3];
  int dof_frames_ = 0;
  std::vector<float> prev_heading_;
  bool have_heading_ = false;
};

}  // namespace crowdsynth
