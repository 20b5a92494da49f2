#pragma once
// Foot-contact root motion for a synthesized walk (exports): the root's horizontal path is
// rebuilt so that the planted foot stays where it landed, as the scenes' foot locomotion moves
// their walkers (crowd/foot_locomotion.h), instead of gliding at the style's constant speed
// (which slides a planted toe by the whole speed ripple of the foot, 0.2-0.7 m per stance).
//
// Anchoring the root to the planted ankle alone makes the pelvis surge: the synthesized stance
// foot does not move back under the hip at a steady speed (it nearly stops at mid-stance), so
// the root's speed swings through (max - min) / mean = 1.0-1.6 per second where the mocap swings
// 0.19-0.65 (docs/feet.md). So the root follows that anchored path's mean over one gait cycle,
// and each leg takes up the difference by two-bone IK (leg_ik.h): the planted ankle is held
// where the anchored path put it, and a swinging foot's correction passes smoothly from its
// lift-off value to its landing value.
#include "anim/synergy_model.h"
#include "anim/synthesized_walk.h"

namespace crowdsynth {

// 1. The planted foot starts as the one with the lower ankle ("lfoot"/"rfoot") and is kept until
//    the other ankle is lower by kPlantSwitchMargin and travels backwards relative to the root
//    (along the pelvis's forward direction) at least as fast, as the scenes' locomotion decides
//    (crowd/foot_locomotion.h). The anchored path moves the root from frame to frame by the
//    planted ankle's horizontal displacement relative to the root, reversed.
// 2. The root's horizontal path becomes the anchored path's centred mean over one gait cycle
//    (twice the mean frames between plant switches; the window shrinks to the frames that
//    exist at the walk's ends, so the first frame's root is kept); the hip and knee of each leg
//    ("l/rfemur", "l/rtibia") are turned so the planted ankle is at its anchored position (a
//    stretched leg lifts the ankle a little instead), the foot keeping its world orientation.
//    A walk with fewer than three plant switches keeps the anchored path and its pose.
// 3. A planted foot keeps the heading (yaw of ankle -> toe joint) of its first planted frame: a
//    turning pelvis no longer turns it about the held ankle; the correction fades out over 0.2 s
//    after the foot is let go.
// 4. Every foot, planted or not, whose lowest sole vertex is below the ground is lifted by its
//    leg onto it (a soft floor 5 mm wide, so the lift has no kink), the foot's orientation kept:
//    a planted foot pushing off toe down went 1.5 cm into the floor. Then a foot that is not
//    planted and whose sole moves faster than 0.75 m/s (fully from 1.5 m/s)
//    is turned toe up about its ankle, and lifted by its leg where that is not enough, so that
//    the procedural humanoid's lowest sole vertex stays 1.5 cm above the ground (the model's CMU
//    styles brought the landing foot down toe first while it still swung forwards).
// Root heights are kept. Throws std::invalid_argument when the skeleton has no legs of those
// names or the walk does not match it.
void plant_walk_feet(const SynergyModel& model, SynthesizedWalk& walk);

}  // namespace crowdsynth
