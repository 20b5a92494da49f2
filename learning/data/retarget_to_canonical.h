#pragma once
// Retargeting a BVH clip of any mapped skeleton family onto the canonical skeleton
// (canonical_skeleton.h), "by local rotation relative to each skeleton's rest pose":
//
//   Q_c(t) = F * Q_s(t) * A_c        (world rotations; Q_s from forward kinematics of the source)
//
// where F is the yaw that turns the source's rest facing onto the canonical +Z, and A_c is a fixed
// rest alignment per canonical joint, computed once from the two rest poses so that in the rest
// pose the canonical bone direction equals the source bone direction (both in world space):
//   - pelvis: frame of (left hip - right hip, spine up); thorax: frame of (head - thorax,
//     left shoulder - right shoulder) (two-vector alignment, fixes twist);
//   - joints with one child (femur, tibia, foot, clavicle, humerus, radius): the shortest rotation
//     from the F-corrected canonical bone to the source bone, times F^-1 (so an identical rest pose
//     facing elsewhere gives A_c = F^-1 and Q_c = F Q_s F^-1);
//   - joints whose canonical child is an End Site (toes, head, hands): the same shortest arc from
//     the canonical End Site offset to the direction from the source joint to its first
//     descendant at a distinct rest position (End Site, or fingers behind a zero-length hand
//     joint); the parent's alignment when there is none.
//   - then the foot and toe joints (kFootJoints) are turned about their lateral axis by the
//     clip's median stance pitch of their bone (RetargetRig::stance_pitch), so a stance foot lies
//     along the canonical rest direction whatever the source's rest foot direction is.
// Because this works on world rotations, skipped source joints (spine chains, neck, hip joints)
// are accounted for. Canonical local rotations are L_c = Q_c(parent)^-1 Q_c.
//
// Root: the source's hip centre (midpoint of the joints mapped to lfemur and rfemur; the canonical
// pelvis lies midway between its hips), rotated by F and scaled by s = canonical leg length /
// source leg length (femur + tibia rest bone lengths, mean of both legs), with
// the floor normalised: y_c = s (y_s - g_s) + g_c, g_s = the clip's stance ankle height (see
// kStanceAnklePercentile in retarget.cpp), g_c = kCanonicalStanceAnkleHeight.
#include <array>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "anim/skeleton.h"
#include "data/canonical_skeleton.h"
#include "io/bvh.h"

namespace crowdsynth::learn {

// Stance ankle height of the canonical skeleton on its own data (metres above y = 0): the median
// over the 26 CMU-16 retargeted clips of the per-clip stance ankle height (retarget.cpp).
extern const double kCanonicalStanceAnkleHeight;

// Fixed per-clip retargeting data (see the file comment).
struct RetargetRig {
  std::array<int, kCanonicalJointCount> source_index{};      // into clip.joints
  std::array<glm::dquat, kCanonicalJointCount> alignment{};  // A_c
  glm::dquat facing{1, 0, 0, 0};                             // F (a yaw about +Y)
  double scale = 1.0;                                        // canonical / source leg length
  double source_stance_ankle_height = 0.0;                   // g_s, metres in the source
  // Per foot joint (kFootJoints order): the median pitch (radians, toe up > 0) its canonical bone
  // had at stance with the rest alignment alone; retarget_clip turns the alignment by it so the
  // stance foot lies along its canonical rest direction (flat). Zero from make_retarget_rig.
  std::array<double, 4> stance_pitch{};
};

// lfoot, ltoes, rfoot, rtoes: the joints whose stance pitch retarget_clip flattens.
extern const std::array<int, 4> kFootJoints;

// A clip on the canonical skeleton. Y up, the floor near y = 0.
struct CanonicalMotion {
  std::string source;  // clip name (messages, reports)
  int frame_count = 0;
  double frame_time = 0.0;  // seconds
  double scale = 1.0;       // RetargetRig::scale (canonical metres per source metre)
  double source_stance_ankle_height = 0.0;  // g_s of the clip, metres in the source (see above)
  std::array<double, 4> stance_pitch{};     // RetargetRig::stance_pitch of the clip, radians
  // frame_count x canonical_skeleton().joint_count(), frame-major; identity for End Sites.
  std::vector<glm::dquat> local_rotations;
  // frame_count world positions of the pelvis, metres on the canonical body.
  std::vector<glm::dvec3> root_position;

  std::span<const glm::dquat> frame_rotations(int frame) const {
    const size_t n = local_rotations.size() / static_cast<size_t>(frame_count);
    return {local_rotations.data() + static_cast<size_t>(frame) * n, n};
  }
};

// Double-precision forward kinematics: world rotations and positions of every joint of
// `skeleton` from local rotations and the root position (other joints use skeleton.offsets).
// All spans have skeleton.joint_count() entries (local_rotations may also be longer: only the
// first joint_count() are read); nothing is allocated. Agrees with crowdsynth::forward_kinematics.
void world_pose(const Skeleton& skeleton, std::span<const glm::dquat> local_rotations,
                const glm::dvec3& root_position, std::span<glm::dquat> world_rotations,
                std::span<glm::dvec3> world_positions);

// World pose of one frame of a canonical motion (spans of canonical_skeleton().joint_count()).
void canonical_world_pose(const CanonicalMotion& motion, int frame,
                          std::span<glm::dquat> world_rotations,
                          std::span<glm::dvec3> world_positions);

// Builds the rig for `clip` with `map`. Throws InputError naming the clip, the map (name and
// file) and the joint when: a mapped source joint is missing from the clip or is an End Site; the
// mapped joints do not keep the canonical hierarchy (a canonical child's source joint is not a
// descendant of its parent's source joint); a rest bone used for alignment has zero length; the
// rest leg length is not positive; or the clip has no frames.
RetargetRig make_retarget_rig(const BvhClip& clip, const JointMap& map);

// Retargets every frame of `clip` (throws as make_retarget_rig).
CanonicalMotion retarget_clip(const BvhClip& clip, const JointMap& map);

}  // namespace crowdsynth::learn
