#pragma once
// Two-bone inverse kinematics of a leg: the hip (femur) and knee (tibia) joints of a posed leg
// are turned so that the ankle reaches a target, the knee staying in the plane it bends in and
// the foot keeping its world orientation. Used to hold a planted foot where it landed while the
// root moves on a smoother path than the pose's own foot motion would give
// (walk_root_motion.h).
#include <span>
#include <vector>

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
// find_leg, or all -1 where the skeleton has no such leg (a plant on it then does nothing).
LegJoints leg_or_none(const Skeleton& skeleton, int side);

// Turns local_rotations[leg.hip], [leg.knee] and [leg.ankle] so that the ankle of the pose whose
// world matrices are `world` (forward_kinematics of local_rotations, rigid: no scale) is at
// `target` (world metres), with the foot's world orientation unchanged. A target beyond the
// leg's reach (or nearer the hip than |femur - tibia|) is reached as far as the leg goes along
// the line from the hip. `world` is not updated. Returns where the ankle is now (world metres):
// the target up to rounding when it is within reach. Allocates nothing.
glm::vec3 solve_leg_ik(const Skeleton& skeleton, const LegJoints& leg,
                       std::span<const glm::mat4> world, glm::vec3 target,
                       std::span<glm::quat> local_rotations);

// `joint` and every joint below it (its descendants), in skeleton order (parents first).
std::vector<int> joints_below(const Skeleton& skeleton, int joint);

// A planted foot (anim/crowd_animation.h: FootPlant) on the world matrices of a rigid pose
// (forward_kinematics, no scale): the ankle's ground point moves to lerp(ankle (x, z), target,
// weight), its height kept, by turning the hip and knee as solve_leg_ik does (knee in its bend
// plane, reach clamped 1e-4 inside its ends); the knee moves and turns with the leg, the ankle
// and every joint in `below` (joints_below(ankle)) move by the ankle's displacement and keep
// their orientation. Nothing changes for weight <= 0 or a leg of -1s. Returns the ankle's new world position.
// The GPU twin is shaders/anim_fk.comp (plant_leg). Allocates nothing.
glm::vec3 plant_foot(const LegJoints& leg, std::span<const int> below, glm::vec2 target, float weight,
                     std::span<glm::mat4> world);

}  // namespace crowdsynth
