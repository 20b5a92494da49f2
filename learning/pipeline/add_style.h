#pragma once
// `crowdsynth learn --add-style NAME=FILE.bvh`: one new style added to a learned model without
// re-learning it. The clip's skeleton family is detected from its joint names (or named), the clip
// is retargeted and cut into gait cycles as in the full run (data/), and the style's weights, means
// and phase shift are fitted against the model's frozen sources and delays
// (primitives/style_fit.h). The source maps and their baked LUT depend only on the sources, the
// delays and the oscillator, which all styles share, so they stay as they are; the new style's
// root height is levelled onto the canonical floor (primitives/stance_floor.h) like the others.
#include <filesystem>
#include <string>

#include "anim/synergy_model.h"
#include "primitives/style_fit.h"

namespace crowdsynth::learn {

struct AddStyleRun {
  std::string name;           // the new style's name (learn_config.h: valid_style_name)
  std::filesystem::path bvh;  // its clip
  // Empty: detect the family from the joint names among the maps of `joint_maps`. Else a map name
  // (<joint_maps>/<name>.json) or a path to a map file (it contains '/' or ends in ".json").
  std::string joint_map;
  std::filesystem::path joint_maps;  // the joint-map folder (learning/configs/joint_maps)
  std::string model_name;            // the base model in messages ("the embedded default model")
};

struct AddedStyle {
  std::string map;  // the joint map's name
  bool map_detected = false;
  int cycles = 0;              // accepted gait cycles of the clip
  int rejected = 0;            // cycles found but rejected
  StyleFit fit;                // VAF over the mean cycle, phase shift
  double floor_shift_m = 0.0;  // the root height's stance-floor levelling
};

// Appends the style to `model` (a model the learner wrote: its DOF layout is the learner's). Throws
// InputError, with `model` unchanged, for: a bad or taken name, a DOF layout that is not the
// learner's, a missing or malformed BVH (its file and line), an unknown or ambiguous skeleton or
// a bad --joint-map, and a clip without an accepted gait cycle (the clip and the reason).
AddedStyle add_style(SynergyModel& model, const AddStyleRun& run);

// The CLI's run: add_style on a copy of `base`, then the model written to `out` (a temporary name,
// then renamed: nothing is written when anything fails). Progress goes to stderr, the summary line
// ("wrote ...") to stdout. Throws as add_style; std::runtime_error for I/O failures.
void run_add_style(const SynergyModel& base, const AddStyleRun& run,
                   const std::filesystem::path& out);

}  // namespace crowdsynth::learn
