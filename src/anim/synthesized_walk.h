#pragma once
// One walker of the synergy model sampled at a fixed frame rate (for export): what SynergyCrowd
// evaluates for a character, as local rotations and a world root position per frame.
// The walker starts at the origin facing +Z at gait phase 0 (the left heel strike) and turns at
// its blend's curvature (SynergyWalker::follow_curvature), as the style's training walks did.
#include <span>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "anim/synergy_crowd.h"
#include "anim/synergy_model.h"

namespace crowdsynth {

struct SynthesizedWalk {
  int frame_count = 0;
  double frame_time = 0.0;                 // seconds
  std::vector<glm::quat> local_rotations;  // frame_count x model.skeleton.joint_count()
  std::vector<glm::vec3> root_positions;   // frame_count, metres, world (y = root height)
};

// Frames f = 0 .. frame_count - 1 at t = f frame_time of a walker with style weights `blend` (one
// per model style, >= 0, normalized by blend_styles) driven by `drive`. Throws
// std::invalid_argument when frame_count < 1, frame_time is not positive, the blend has the wrong
// size, or the oscillator drive is asked of a model without a LUT.
SynthesizedWalk synthesize_walk(const SynergyModel& model, std::span<const float> blend,
                                int frame_count, double frame_time, SynergyCrowd::Drive drive);

}  // namespace crowdsynth
