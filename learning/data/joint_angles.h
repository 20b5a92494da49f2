#pragma once
// Canonical motion -> learned joint-angle DOFs, and back.
//
// DOF vector (kJointAngleDofCount = 58 entries):
//   0          root height, metres (pelvis y above the normalised floor, retarget.h)
//   1..3       pelvis rotation relative to the heading frame, rotation vector (radians)
//   4+3(j-1).. canonical joint j = 1..18 (CanonicalJoint order): local rotation relative to the
//              canonical rest pose (identity) as a rotation vector (log map), radians
// Rotation vectors are unwrapped over time (unwrap_rotation_vector), so a rotation that passes
// through pi continues smoothly beyond it.
//
// Heading: yaw of the pelvis facing (+Z of the pelvis frame projected on the floor), unwrapped and
// low-pass filtered with a centred moving average over ~1 s (about one gait cycle, which removes
// the pelvis's own yaw oscillation at the step frequency). The pelvis DOF is expressed in that
// frame, so walking along a curve does not accumulate a large yaw DOF. Yaw rate and forward speed
// are measured quantities, not learned DOFs.
#include <Eigen/Dense>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "data/retarget_to_canonical.h"

namespace crowdsynth::learn {

inline constexpr int kRootHeightDof = 0;
inline constexpr int kRootRotationDof = 1;  // 3 DOFs
inline constexpr int kJointAngleDofCount = 1 + 3 * kCanonicalJointCount;

// First of the 3 rotation-vector DOFs of canonical joint j (pelvis: the heading-relative root
// rotation). Requires 0 <= j < kCanonicalJointCount.
constexpr int joint_dof(int joint) {
  return 1 + 3 * joint;
}

// "root_height", "pelvis.rx", "pelvis.ry", "pelvis.rz", "lfemur.rx", ... (x/y/z components of the
// rotation vector in the parent frame; for the pelvis, in the heading frame).
std::string dof_name(int dof);

// Log map of a unit quaternion: the rotation vector (axis * angle, radians) with angle in [0, pi].
glm::dvec3 rotation_log(const glm::dquat& q);
// Exp map: the unit quaternion of rotation vector r (any length).
glm::dquat rotation_exp(const glm::dvec3& r);
// Among the rotation vectors equivalent to r (r_hat * (|r| + 2 pi k), k integer), the one closest
// to `previous`. For |r| < 1e-9 the direction is taken from `previous`.
glm::dvec3 unwrap_rotation_vector(const glm::dvec3& r, const glm::dvec3& previous);

// Yaw (radians, about +Y, counter-clockwise seen from above, 0 = facing +Z) of a rotation's +Z axis
// projected on the floor.
double facing_yaw(const glm::dquat& q);

// Centred moving average of `window_frames` (rounded up to odd) samples with odd reflection at
// both ends (keeps a linear trend unbiased at the edges). window_frames <= 1 copies the input.
std::vector<double> moving_average(std::span<const double> x, int window_frames);

struct JointAngleOptions {
  // Heading filter window (seconds). ~1 s = one gait cycle of normal walking (SOURCES.md: CMU-16
  // clips hold 2-4 cycles in 2.2-4.8 s; the cycles measured in gait_cycles are 0.9-1.2 s).
  double heading_window_s = 1.0;
};

struct JointAngleTrack {
  std::string source;
  int frame_count = 0;
  double frame_time = 0.0;
  Eigen::MatrixXd dofs;                   // kJointAngleDofCount x frame_count
  std::vector<double> heading;            // filtered heading yaw per frame, radians (unwrapped)
  std::vector<double> yaw_rate;           // d heading / dt, rad/s (central differences)
  std::vector<double> forward_speed;      // root horizontal velocity along the heading, m/s
  std::vector<glm::dvec3> root_position;  // copy of the motion's root positions, metres
};

// DOFs of every frame of a canonical motion. Throws std::invalid_argument for an empty motion or
// a non-positive frame time or heading window.
JointAngleTrack joint_angles(const CanonicalMotion& motion, const JointAngleOptions& options = {});

// Inverse of the DOF mapping for one frame: canonical local rotations (canonical_skeleton()
// order, identity for End Sites; `local_rotations` must hold joint_count() entries) and the root
// height (metres, returned). The pelvis rotation is heading(yaw) * exp(pelvis DOFs). `dofs` has
// kJointAngleDofCount entries (throws std::invalid_argument otherwise). Allocates nothing.
double pose_from_dofs(const Eigen::Ref<const Eigen::VectorXd>& dofs, double heading_yaw,
                      std::span<glm::dquat> local_rotations);

}  // namespace crowdsynth::learn
