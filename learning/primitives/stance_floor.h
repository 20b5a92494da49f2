#pragma once
// Levelling each style's synthesized stance onto the canonical floor. The retargeted clips put a
// stance ankle at kCanonicalStanceAnkleHeight (retarget.h); the model's reconstruction of a
// style's cycle from a few shared sources does not keep that exactly (the leg angles' residuals
// add up along the chain: the 100STYLE rushed walk synthesized with 3 sources stands 3-4 cm lower
// than its data). The root height is a DOF with a per-style mean, so adding the difference to
// that mean lifts the whole synthesized body back, in every blend (means blend linearly), with
// no runtime change.
#include <vector>

#include "anim/synergy_model.h"

namespace crowdsynth::learn {

// Per style of `model` (built, LUT or not): the stance ankle height of its phase-driven cycle
// (the kStanceAnklePercentile-th percentile over the cycle's samples of the lower ankle, as the
// retargeting measures a clip), then its root-height mean moved by target - that height. Returns
// the shifts (metres, one per style). Throws std::invalid_argument when the model has no learned
// root height or no "lfoot"/"rfoot".
std::vector<double> level_stance_floor(SynergyModel& model, double target);

}  // namespace crowdsynth::learn
