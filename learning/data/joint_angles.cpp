#include "data/joint_angles.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace crowdsynth::learn {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

std::vector<double> unwrap_angles(std::vector<double> a) {
  for (size_t i = 1; i < a.size(); ++i) {
    double d = a[i] - a[i - 1];
    d -= kTwoPi * std::round(d / kTwoPi);
    a[i] = a[i - 1] + d;
  }
  return a;
}

}  // namespace

std::string dof_name(int dof) {
  if (dof == kRootHeightDof) return "root_height";
  if (dof < 1 || dof >= kJointAngleDofCount) return "dof" + std::to_string(dof);
  const int j = (dof - 1) / 3;
  static const char* kAxis[3] = {".rx", ".ry", ".rz"};
  return std::string(canonical_joint_names()[j]) + kAxis[(dof - 1) % 3];
}

glm::dvec3 rotation_log(const glm::dquat& q_in) {
  glm::dquat q = glm::normalize(q_in);
  if (q.w < 0.0) q = -q;
  const glm::dvec3 v(q.x, q.y, q.z);
  const double s = glm::length(v);
  if (s < 1e-12) return 2.0 * v;  // first order; exact at identity
  const double angle = 2.0 * std::atan2(s, q.w);
  return v * (angle / s);
}

glm::dquat rotation_exp(const glm::dvec3& r) {
  const double angle = glm::length(r);
  if (angle < 1e-12) return glm::normalize(glm::dquat(1.0, 0.5 * r.x, 0.5 * r.y, 0.5 * r.z));
  const double s = std::sin(0.5 * angle) / angle;
  return glm::dquat(std::cos(0.5 * angle), r.x * s, r.y * s, r.z * s);
}

glm::dvec3 unwrap_rotation_vector(const glm::dvec3& r, const glm::dvec3& previous) {
  const double len = glm::length(r);
  glm::dvec3 axis;
  if (len < 1e-9) {
    // Identity: equivalents are axis * 2 pi k for any axis; use the previous direction.
    const double lp = glm::length(previous);
    if (lp < 1e-9) return r;
    axis = previous / lp;
  } else {
    axis = r / len;
  }
  const double along = glm::dot(previous, axis);
  const double k0 = std::round((along - len) / kTwoPi);
  glm::dvec3 best = r;
  double best_d = glm::length(r - previous);
  for (double k = k0 - 1.0; k <= k0 + 1.0; k += 1.0) {
    const glm::dvec3 c = axis * (len + kTwoPi * k);
    const double d = glm::length(c - previous);
    if (d < best_d - 1e-12) {
      best = c;
      best_d = d;
    }
  }
  return best;
}

double facing_yaw(const glm::dquat& q) {
  const glm::dvec3 f = q * glm::dvec3(0.0, 0.0, 1.0);
  return std::atan2(f.x, f.z);
}

std::vector<double> moving_average(std::span<const double> x, int window_frames) {
  const int n = static_cast<int>(x.size());
  std::vector<double> out(x.begin(), x.end());
  if (window_frames <= 1 || n < 2) return out;
  const int h = window_frames / 2;  // window 2h+1
  auto clamp_index = [&](int i) { return std::clamp(i, 0, n - 1); };
  // Odd reflection about the end samples: x(-i) = 2 x(0) - x(i), x(n-1+i) = 2 x(n-1) - x(n-1-i).
  auto value = [&](int i) {
    if (i < 0) return 2.0 * x[0] - x[clamp_index(-i)];
    if (i >= n) return 2.0 * x[n - 1] - x[clamp_index(2 * (n - 1) - i)];
    return x[i];
  };
  for (int i = 0; i < n; ++i) {
    double s = 0.0;
    for (int k = -h; k <= h; ++k) s += value(i + k);
    out[i] = s / (2 * h + 1);
  }
  return out;
}

JointAngleTrack joint_angles(const CanonicalMotion& motion, const JointAngleOptions& options) {
  if (motion.frame_count <= 0) throw std::invalid_argument(motion.source + ": empty motion");
  if (!(motion.frame_time > 0.0)) throw std::invalid_argument(motion.source + ": frame time <= 0");
  if (!(options.heading_window_s > 0.0))
    throw std::invalid_argument("joint_angles: heading window must be > 0 s");
  const int n = motion.frame_count;
  const int pelvis = canonical_skeleton_index(kPelvis);

  JointAngleTrack t;
  t.source = motion.source;
  t.frame_count = n;
  t.frame_time = motion.frame_time;
  t.root_position = motion.root_position;
  t.dofs.resize(kJointAngleDofCount, n);

  std::vector<double> raw_yaw(n);
  for (int f = 0; f < n; ++f) raw_yaw[f] = facing_yaw(motion.frame_rotations(f)[pelvis]);
  raw_yaw = unwrap_angles(raw_yaw);
  const int window = static_cast<int>(std::lround(options.heading_window_s / motion.frame_time));
  t.heading = moving_average(raw_yaw, window);

  for (int f = 0; f < n; ++f) {
    const std::span<const glm::dquat> local = motion.frame_rotations(f);
    t.dofs(kRootHeightDof, f) = motion.root_position[f].y;
    for (int j = 0; j < kCanonicalJointCount; ++j) {
      glm::dquat q = local[canonical_skeleton_index(j)];
      if (j == kPelvis) q = glm::angleAxis(-t.heading[f], glm::dvec3(0, 1, 0)) * q;
      glm::dvec3 r = rotation_log(q);
      if (f > 0) {
        const int d = joint_dof(j);
        r = unwrap_rotation_vector(
            r, glm::dvec3(t.dofs(d, f - 1), t.dofs(d + 1, f - 1), t.dofs(d + 2, f - 1)));
      }
      t.dofs.block<3, 1>(joint_dof(j), f) = Eigen::Vector3d(r.x, r.y, r.z);
    }
  }

  t.yaw_rate.resize(n);
  t.forward_speed.resize(n);
  for (int f = 0; f < n; ++f) {
    const int a = std::max(f - 1, 0), b = std::min(f + 1, n - 1);
    const double dt = (b - a) * motion.frame_time;
    if (b == a) {
      t.yaw_rate[f] = 0.0;
      t.forward_speed[f] = 0.0;
      continue;
    }
    t.yaw_rate[f] = (t.heading[b] - t.heading[a]) / dt;
    const glm::dvec3 v = (motion.root_position[b] - motion.root_position[a]) / dt;
    t.forward_speed[f] = v.x * std::sin(t.heading[f]) + v.z * std::cos(t.heading[f]);
  }
  return t;
}

double pose_from_dofs(const Eigen::Ref<const Eigen::VectorXd>& dofs, double heading_yaw,
                      std::span<glm::dquat> local_rotations) {
  if (dofs.size() != kJointAngleDofCount)
    throw std::invalid_argument("pose_from_dofs: expected " + std::to_string(kJointAngleDofCount) +
                                " DOFs, got " + std::to_string(dofs.size()));
  const Skeleton& cs = canonical_skeleton();
  if (static_cast<int>(local_rotations.size()) < cs.joint_count())
    throw std::invalid_argument("pose_from_dofs: local_rotations too short");
  for (int i = 0; i < cs.joint_count(); ++i) local_rotations[i] = glm::dquat(1, 0, 0, 0);
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    const int d = joint_dof(j);
    glm::dquat q = rotation_exp(glm::dvec3(dofs[d], dofs[d + 1], dofs[d + 2]));
    if (j == kPelvis) q = glm::angleAxis(heading_yaw, glm::dvec3(0, 1, 0)) * q;
    local_rotations[canonical_skeleton_index(j)] = q;
  }
  return dofs[kRootHeightDof];
}

}  // namespace crowdsynth::learn
