#pragma once
// Two-bone inverse kinematics of a leg: the hip (femur) and knee (tibia) joints of a posed leg
// are turned so that the ankle reaches a target, the knee staying in the plane it bends in and
// the foot keeping its world orientation. Used to hold a planted foot where it landed while the
// root moves on a smoother path than the pose's own foot motion would give
// (walk_root_motion.h).
#include <span>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "anim/skeleton.h"

namespace crowdsynth {

// Joint indices of one leg: knee's parent is hip, ankle's parent is knee.
struct LegJoints {
  int hip = -1, knee = -1, ankle = -1;
};

// The leg "lfemur"/"ltibia"/"lfoot" (side 0) or "rfemur"/"rtibia"/"rfoot" (side 1) of
// `skeleton`. Throws std::invalid_argument when a joint is missing or the three are not a chain.
LegJoints find_leg(const Skeleton& skeleton, int side);

// Turns local_rotations[leg.hip], [leg.knee] and [leg.ankle] so that the ankle of the pose whose
// world matrices are `world` (forward_kinematics of local_rotations, rigid: no scale) is at
// `target` (world metres), with the foot's world orientation unchanged. A target beyond the
// leg's reach (or nearer the hip than |femur - tibia|) is reached as far as the leg goes along
// the line from the hip. `world` is not updated. Returns where the ankle is now (world metres):
// the target up to rounding when it is within reach. Allocates nothing.
glm::vec3 solve_leg_ik(const Skeleton& skeleton, const LegJoints& leg,
                       std::span<const glm::mat4> world, glm::vec3 target,
                       std::span<glm::quat> local_rotations);

}  // namespace crowdsynth
