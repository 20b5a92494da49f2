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

// Swing clearance (CharacterControl::plant's `clear`; the exports, walk_root_motion.h): a foot in
// the air is kept kSwingClearance above the ground, softly: soft_clearance(h) is h where it is
// kSwingClearanceBlend above kSwingClearance or more, kSwingClearance where it is as far below, a
// quadratic between (continuous in value and slope). Real walkers' toes pass 1-2 cm over the floor.
inline constexpr float kSwingClearance = 0.015f;       // metres
inline constexpr float kSwingClearanceBlend = 0.01f;   // metres
inline constexpr float kMaxToeLift = 0.44f;            // radians (25 degrees): the most a foot turns toe up
float soft_clearance(float h);

// The toe-up turn (radians, in [0, kMaxToeLift]) about `axis` through `ankle` that lifts `point`
// from its height above `floor` to `weight` of the way to soft_clearance of it (the highest it
// can get where that is out of reach); 0 where it is high enough. `axis`: the foot's lateral
// axis, unit and horizontal, oriented so that a positive turn lifts the toe
// (normalize(cross(forward, up))). Closed form; the GPU twin is toe_lift in shaders/anim_fk.comp.
float toe_lift(glm::vec3 ankle, glm::vec3 axis, glm::vec3 point, float floor, float weight);

// The points a swing clearance lifts: the ball (the ankle's child joint with rotation channels,
// "ltoes"/"rtoes") and the toe tip (the ball's End Site child); -1 for what the skeleton lacks
// (and both for a leg of -1s).
struct ToePoints {
  int ball = -1, tip = -1;
};
ToePoints toe_points(const Skeleton& skeleton, const LegJoints& leg);

// What a foot's ground contact and swing clearance hold, for one body type (anim/crowd_bodies.h).
struct FootGround {
  int points[2] = {-1, -1};    // the ball and toe tip joints (toe_points), -1 for none
  float floors[2] = {0, 0};    // their world y when the foot stands flat
  glm::vec2 heel{0.0f};        // BodyType::heel: (y, z) in the ankle's rest frame; its y 0: none
  glm::vec2 toe{0.0f};         // BodyType::toe: (y, z) in the ball's (points[0]) rest frame; y 0: none
  float ankle_floor = 0.0f;    // a planted ankle's world y
};

// Ground contact and swing clearance of a foot on the world matrices of a rigid pose. First the
// leg lifts the ankle (two-bone IK as plant_foot, the joints in `below` = joints_below(ankle)
// moving with it) by the larger of: the most that the sole's heel or toe (g.heel, g.toe: the
// ends of the mesh's sole, anim/retarget.h: fit_sole_points) is below the ground, y = 0 (a toe
// pushing off down into the floor or a heel landing into it: the humanoid's shoe front went up to
// 4 cm into it, the Knight's boot, 21 cm ankle to toe on legs 0.32x the humanoid's, 6.5 cm, planted or
// not), and `weight` of the way from the ankle's height above g.ankle_floor to soft_clearance of
// it (a heel skimming the floor). Then, for weight > 0, the ankle and the joints below it turn
// about the foot's lateral axis through the ankle by the largest toe_lift of g.points over
// g.floors. Nothing changes for a leg of -1s. Returns the turn (radians). The GPU twin is
// shaders/anim_fk.comp (clear_turn and reach_leg). Allocates nothing.
float clear_foot(const LegJoints& leg, std::span<const int> below, const FootGround& g, float weight,
                 std::span<glm::mat4> world);

}  // namespace crowdsynth
