#pragma once
// The walk a synthesized-walk export plays (export-bvh, export-gltf): a style or a blend of
// styles from the model, and the drive (oscillators or phase), from the command-line values.
#include <string>
#include <vector>

#include "anim/synergy_crowd.h"
#include "anim/synergy_model.h"
#include "anim/synthesized_walk.h"

namespace crowdsynth {

struct WalkChoice {
  std::vector<float> blend;  // one weight per model style (not normalized)
  std::string description;   // "style angry" or "blend straight=0.7,angry=0.3"
  SynergyCrowd::Drive drive = SynergyCrowd::Drive::Phase;
};

// `style`: a model style name (empty: the model's first style); `blend`: "name=w,name=w" with
// finite weights >= 0, each style at most once, not all zero (empty: use `style`); `drive`:
// "oscillators", "phase" or empty (oscillators when the model has a LUT, else phase).
// Throws InputError naming the flag: unknown style (listing the model's), a malformed term, a
// bad or repeated weight, all-zero weights, the oscillator drive without a LUT.
WalkChoice choose_walk(const SynergyModel& model, const std::string& style,
                       const std::string& blend, const std::string& drive);

// Prints the skinned-feet metrics of `walk` on the procedural humanoid (anim/walk_ground.h) as
// one line on stdout, or why they could not be taken (a skeleton the humanoid cannot dress).
void print_walk_ground(const SynergyModel& model, const SynthesizedWalk& walk, const std::string& label);

}  // namespace crowdsynth
