#pragma once
// The skinned-feet metrics (foot_ground_stats.h) of one synthesized walk (an export): every frame
// posed on the model's skeleton, skinned with `mesh` at the sole points, a foot in stance while
// its ankle is below the model's contact rule (contact_rule), as the crowd animation decides it.
// The jerk is left unmeasured here (a walk keeps rotations, not the DOFs the jerk is taken of).
#include <string>

#include "anim/crowd_animation.h"
#include "anim/foot_ground_stats.h"
#include "anim/skinned_mesh.h"
#include "anim/synergy_model.h"
#include "anim/synthesized_walk.h"

namespace crowdsynth {

// `label`: the style (or blend) named in the report. Throws std::invalid_argument when the mesh
// is not bound to the model's skeleton or has no soles.
StyleGroundReport measure_walk_ground(const SynergyModel& model, const SkinnedMesh& mesh,
                                      const SynthesizedWalk& walk, const std::string& label);
// The same on any skeleton (a motion-capture clip's, tools/mocap_feet.cpp) with its own contact
// rule (only rule.stance_height is used).
StyleGroundReport measure_walk_ground(const Skeleton& skeleton, const ContactRule& rule, const SkinnedMesh& mesh,
                                      const SynthesizedWalk& walk, const std::string& label);

// One line: "feet (skinned mesh): stance sole p5 ... cm, ...".
std::string walk_ground_summary(const StyleGroundReport& r);

}  // namespace crowdsynth
