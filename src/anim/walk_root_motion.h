#pragma once
// Foot-contact root motion for a synthesized walk (exports): the root's horizontal path is
// rebuilt so that the planted foot stays where it landed, as the scenes' foot locomotion moves
// their walkers (crowd/foot_locomotion.h), instead of gliding at the style's constant speed
// (which slides a planted toe by the whole speed ripple of the foot, 0.2-0.7 m per stance).
#include "anim/synergy_model.h"
#include "anim/synthesized_walk.h"

namespace crowdsynth {

// The planted foot is the one with the lower ankle ("lfoot"/"rfoot"), kept until the other ankle
// is lower by kPlantSwitchMargin; from frame to frame the root moves by the planted ankle's
// horizontal displacement relative to the root, reversed. The first frame's root and every
// root height are kept. Throws std::invalid_argument when the skeleton has no lfoot/rfoot or the
// walk does not match it.
void plant_walk_feet(const SynergyModel& model, SynthesizedWalk& walk);

}  // namespace crowdsynth
